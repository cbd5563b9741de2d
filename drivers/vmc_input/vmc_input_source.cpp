#include "drivers/vmc_input/vmc_input_source.hpp"

#include <algorithm>
#include <array>

#include "core/fixed_text.hpp"
#include "core/osc_reader.hpp"
#include "drivers/live/osc_input_counts.hpp"
#include "drivers/live/udp_listener.hpp"
#include "drivers/vmc_input/vmc_messages.hpp"

namespace sparsebody {
namespace {

namespace asio = boost::asio;
using asio::ip::udp;

constexpr TimeNs kDetailEveryNs = 100'000'000;
constexpr std::size_t kMaxSenders = 4;

constexpr UdpListenerWords kWords{
    "VMC input",
    "another program already listens there (a VMC Performer such as Virtual Motion Capture or "
    "VSeeFace, or a second sparsebodyd): close it, or choose another port here and in the sender"};

// The devices and their roles, the counters: everything that outlives one link. Reader
// thread only once the source runs.
struct VmcState {
  explicit VmcState(const VmcInputOptions& o) : options(o), roles(o.roles) {}

  VmcInputOptions options;
  std::string local_text;  // the address bound
  RoleAssignment roles;

  std::array<udp::endpoint, kMaxSenders> senders{};
  std::size_t sender_count = 0;
  std::uint64_t other_senders = 0;  // past kMaxSenders
  udp::endpoint last_sender;

  std::uint64_t datagrams = 0;
  OscInputCounts<VmcRefusal> counts;

  FixedText<> detail;
  std::uint64_t described_changes = UINT64_MAX;
  TimeNs described_at = 0;

  std::uint64_t changes() const noexcept {
    return datagrams + counts.total() + roles.generation() + sender_count;
  }
};

class VmcReader final : public DatagramReader {
 public:
  explicit VmcReader(const VmcInputOptions& o) : state_(std::make_shared<VmcState>(o)) {}
  VmcState& state() { return *state_; }

  // The text for health().detail, redone when something changed (at most every 100 ms,
  // except when a device or a sender is new).
  void describe(SampleSink& sink, bool now) noexcept override {
    VmcState& s = *state_;
    const std::uint64_t changes = s.changes();
    if (!now && changes == s.described_changes) return;
    const TimeNs t = monotonic_now();
    const bool structural = s.roles.generation() != generation_ || s.sender_count != senders_;
    if (!now && !structural && t - s.described_at < kDetailEveryNs) return;
    s.described_changes = changes;
    s.described_at = t;
    generation_ = s.roles.generation();
    senders_ = s.sender_count;

    FixedText<>& d = s.detail;
    d.clear();
    if (s.datagrams == 0) {
      d << "listening on " << s.local_text << ", nothing received yet";
      sink.set_detail(d.view());
      return;
    }
    // Most useful first: health().detail keeps 159 characters.
    const auto devices = s.roles.devices();
    if (devices.empty()) {
      d << "no devices yet";
    } else {
      d << std::uint64_t{devices.size() - s.roles.unassigned()} << " of " << std::uint64_t{devices.size()}
        << (s.roles.overflow() > 0 ? "+ devices" : " devices");
    }
    const char* sep = ": ";
    for (const VmcDevice& v : devices) {
      if (!v.role) continue;
      d << sep << to_string(v.kind) << " " << v.serial() << " " << name(*v.role);
      sep = ", ";
    }
    if (const std::string_view w = s.roles.waiting_for(); !w.empty()) d << "; " << w;
    s.counts.describe(d, "; ");
    d << "; from ";
    append_endpoint(d, s.last_sender);
    if (s.sender_count + s.other_senders > 1)
      d << " (" << std::uint64_t{s.sender_count + s.other_senders} << " senders)";
    d << "; ignored " << s.counts.ignored;
    sep = "; unassigned: ";
    for (const VmcDevice& v : devices) {
      if (v.role) continue;
      d << sep << to_string(v.kind) << " " << v.serial();
      sep = ", ";
    }
    sink.set_detail(d.view());
  }

  void on_datagram(SampleSink& sink, std::span<const std::byte> datagram, const udp::endpoint& from,
                   TimeNs t) noexcept override {
    VmcState& s = *state_;
    ++s.datagrams;
    note_sender(from);
    sink.raw(0, {reinterpret_cast<const std::uint8_t*>(datagram.data()), datagram.size()}, t);
    bool bad = false;
    const OscStatus status = read_osc_packet(datagram, [&](const OscMessage& m) { on_message(sink, m, t, bad); });
    if (!status.ok()) {
      s.counts.malformed_packet(status.error);
      bad = true;
    }
    sink.count_report(!bad);
  }

  void on_message(SampleSink& sink, const OscMessage& m, TimeNs t, bool& bad) noexcept {
    VmcState& s = *state_;
    VmcDevicePose p;
    const VmcDecodeResult r = decode_vmc_message(m, p);
    switch (r.what) {
      case VmcDecode::ignored: ++s.counts.ignored; return;
      case VmcDecode::unknown:
        ++s.counts.unknown;
        bad = true;
        return;
      case VmcDecode::refused:
        s.counts.refuse(r.why);
        bad = true;
        return;
      case VmcDecode::pose: break;
    }
    const VmcPoseForm form = s.options.form;
    if ((form == VmcPoseForm::pos && p.local) || (form == VmcPoseForm::local && !p.local)) {
      ++s.counts.ignored;
      return;
    }
    VmcDevice* device = s.roles.find_or_add(p.kind, p.serial);
    if (device == nullptr) {
      ++s.counts.ignored;  // past kVmcMaxDevices
      return;
    }
    if (form == VmcPoseForm::prefer_local) {
      if (p.local) {
        device->sends_local = true;
      } else if (device->sends_local) {
        ++s.counts.ignored;
        return;
      }
    }
    const std::optional<DeviceRole> role = s.roles.observe(*device, p.pose);
    if (!role) return;  // an unassigned device: listed in the detail
    sink.push(DeviceSample{t, *role, p.pose});
  }

  void note_sender(const udp::endpoint& from) noexcept {
    VmcState& s = *state_;
    s.last_sender = from;
    for (std::size_t k = 0; k < s.sender_count; ++k)
      if (s.senders[k] == from) return;
    if (s.sender_count < s.senders.size()) {
      s.senders[s.sender_count++] = from;
    } else if (s.other_senders < 1000) {
      ++s.other_senders;  // an estimate past kMaxSenders: the table no longer says who is new
    }
  }

 private:
  std::shared_ptr<VmcState> state_;
  std::uint32_t generation_ = UINT32_MAX;
  std::size_t senders_ = SIZE_MAX;
};

}  // namespace

Result<std::unique_ptr<DeviceSource>> create_vmc_input_source(const VmcInputOptions& options,
                                                              const LiveSourceOptions& live) {
  if (Status valid = validate_roles(options.roles); !valid) return valid.error();
  auto reader = std::make_shared<VmcReader>(options);
  Result<UdpListener> listener = open_udp_listener(options.host, options.port, kWords, reader);
  if (!listener) return listener.error();
  reader->state().local_text = listener.value().local_text;

  SourceInfo info;
  info.kind = "vmc-input";
  info.name = "VMC input on " + listener.value().local_text;
  if (options.roles.empty()) {
    info.roles.fill(true);
  } else {
    for (const SerialRole& r : options.roles) info.roles[index(r.role)] = true;
  }
  return create_live_source(std::move(info), options.base, std::move(listener.value().open), live);
}

}  // namespace sparsebody
