#include "drivers/vrchat/vrchat_source.hpp"

#include <array>

#include "core/fixed_text.hpp"
#include "core/osc_reader.hpp"
#include "drivers/live/osc_input_counts.hpp"
#include "drivers/live/udp_listener.hpp"
#include "drivers/vrchat/mdns_announcer.hpp"
#include "drivers/vrchat/oscquery_service.hpp"
#include "drivers/vrchat/vrchat_messages.hpp"

namespace sparsebody {
namespace {

using boost::asio::ip::udp;

constexpr TimeNs kDetailEveryNs = 100'000'000;
constexpr TimeNs kSilentAfterNs = 1'000'000'000;  // then the detail says VRChat went quiet

constexpr UdpListenerWords kWords{
    "VRChat's tracking data",
    "another program already listens there (a second sparsebodyd, another OSC app): close it, "
    "or set port = 0 for any free port (VRChat finds it through OSCQuery)"};

std::vector<OscQueryMethod> vrchat_methods() {
  return {
      {std::string(kVrchatHeadPose), "ffffff", "headset: position (m), Unity Euler angles (deg)"},
      {std::string(kVrchatLeftWristPose), "ffffff", "left controller"},
      {std::string(kVrchatRightWristPose), "ffffff", "right controller"}};
}

// The OSCQuery service and its announcement, the counters: everything that outlives one
// link. The counters are the reader thread's once the source runs.
struct VrchatState {
  std::unique_ptr<OscQueryService> oscquery;
  std::unique_ptr<MdnsAnnouncer> mdns;

  udp::endpoint last_sender;
  TimeNs last_datagram = 0;
  std::uint64_t datagrams = 0, poses = 0;
  OscInputCounts<VrchatRefusal> counts;

  FixedText<> detail;
  std::uint64_t described_changes = UINT64_MAX;
  TimeNs described_at = 0;

  std::uint64_t changes(TimeNs now) const noexcept {
    const bool silent = datagrams > 0 && now - last_datagram > kSilentAfterNs;
    // Silent: the detail's seconds count up.
    return datagrams + counts.total() + (oscquery ? oscquery->stats().host_info : 0) +
           (silent ? static_cast<std::uint64_t>((now - last_datagram) / 1'000'000'000) << 40 : 0) +
           (mdns && mdns->announced() ? 1ULL << 62 : 0);
  }
};

class VrchatReader final : public DatagramReader {
 public:
  VrchatReader() : state_(std::make_unique<VrchatState>()) {}
  VrchatState& state() { return *state_; }

  // The text for health().detail, redone when something changed (at most every 100 ms).
  void describe(SampleSink& sink, bool now) noexcept override {
    VrchatState& s = *state_;
    const TimeNs t = monotonic_now();
    const std::uint64_t changes = s.changes(t);
    if (!now && changes == s.described_changes) return;
    if (!now && t - s.described_at < kDetailEveryNs) return;
    s.described_changes = changes;
    s.described_at = t;

    // Most useful first: health().detail keeps 159 characters.
    FixedText<>& d = s.detail;
    d.clear();
    const std::uint64_t asked = s.oscquery ? s.oscquery->stats().host_info : 0;
    if (s.datagrams == 0) {
      d << (asked > 0
                ? "VRChat found us, no poses yet (in VRChat: Tracking & IK, allow sending head "
                  "and wrist data)"
                : "waiting for VRChat (enable OSC in its action menu)");
    } else if (t - s.last_datagram > kSilentAfterNs) {
      d << "VRChat silent for " << static_cast<std::uint64_t>((t - s.last_datagram) / 1'000'000'000)
        << " s (left the game, OSC off?)";
    } else {
      d << "receiving from ";
      append_endpoint(d, s.last_sender);
    }
    s.counts.describe(d, "; ");
    if (s.mdns) {
      d << "; mDNS ";
      s.mdns->describe(d);
    }
    sink.set_detail(d.view());
  }

  void on_datagram(SampleSink& sink, std::span<const std::byte> datagram, const udp::endpoint& from,
                   TimeNs t) noexcept override {
    VrchatState& s = *state_;
    ++s.datagrams;
    s.last_sender = from;
    s.last_datagram = t;
    sink.raw(0, {reinterpret_cast<const std::uint8_t*>(datagram.data()), datagram.size()}, t);
    bool bad = false;
    const OscStatus status = read_osc_packet(datagram, [&](const OscMessage& m) {
      DeviceRole role = DeviceRole::head;
      Pose pose;
      const VrchatDecodeResult r = decode_vrchat_message(m, role, pose);
      switch (r.what) {
        case VrchatDecode::pose:
          ++s.poses;
          sink.push(DeviceSample{t, role, pose});
          return;
        case VrchatDecode::ignored:
          ++s.counts.ignored;
          return;
        case VrchatDecode::unknown:
          ++s.counts.unknown;
          break;
        case VrchatDecode::refused:
          s.counts.refuse(r.why);
          break;
      }
      bad = true;
    });
    if (!status.ok()) {
      s.counts.malformed_packet(status.error);
      bad = true;
    }
    sink.count_report(!bad);
  }

 private:
  std::unique_ptr<VrchatState> state_;
};

}  // namespace

Result<std::unique_ptr<DeviceSource>> create_vrchat_source(const VrchatSourceOptions& options,
                                                           const LiveSourceOptions& live) {
  auto reader = std::make_shared<VrchatReader>();
  Result<UdpListener> listener = open_udp_listener(options.host, options.osc_port, kWords, reader);
  if (!listener) return listener.error();
  const udp::endpoint& local = listener.value().local;
  VrchatState& state = reader->state();

  OscQueryOptions q;
  q.host = options.host;
  q.port = options.http_port;
  q.name = options.name;
  // A specific address is where VRChat must send; 0.0.0.0: whichever address it asked on.
  if (!local.address().is_unspecified()) q.osc_ip = local.address().to_string();
  q.osc_port = local.port();
  q.methods = vrchat_methods();
  auto service = OscQueryService::start(q);
  if (!service) return service.error();
  state.oscquery = std::move(service.value());
  // Listening on loopback only: announced at 127.0.0.1, or a VRChat on this machine that
  // resolves the machine's LAN address would be refused.
  if (options.advertise)
    state.mdns = MdnsAnnouncer::start(
        options.name, {{"_oscjson._tcp", state.oscquery->port()}, {"_osc._udp", local.port()}},
        local.address().is_loopback() ? "127.0.0.1" : "");

  SourceInfo info;
  info.kind = "vrchat";
  info.name = "VRChat on OSC " + listener.value().local_text + ", OSCQuery http://" +
              local.address().to_string() + ":" + std::to_string(state.oscquery->port());
  info.roles.fill(true);
  return create_live_source(std::move(info), options.base, std::move(listener.value().open), live);
}

}  // namespace sparsebody
