// sparsebody record: a live device's raw reports, as the driver reads them, into a usbmon
// capture (pcap, link type 220) that Wireshark, `sparsebody decode` and a capture source
// read back. The device is opened and set up exactly as the daemon would.
#include <fmt/format.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <thread>

#include "cli/command.hpp"
#include "daemon/config.hpp"
#include "drivers/hydra/hydra_report.hpp"
#include "drivers/hydra/hydra_source.hpp"
#include "drivers/polhemus/polhemus_source.hpp"
#include "drivers/usbmon/usbmon_writer.hpp"

namespace sparsebody::cli {
namespace {

std::atomic<bool> g_interrupted{false};

struct RecordOptions {
  std::string driver;
  std::string out;
  double seconds = 0.0;  // 0: until Ctrl-C
  std::string serial;
};

// The bus and address recordings claim: the reports are the device's own, where it sat on
// the bus is not (a replay never needs it).
constexpr std::uint16_t kBus = 1;
constexpr std::uint8_t kAddress = 1;

int run_record(const RecordOptions& o) {
  auto writer = UsbmonWriter::create(o.out);
  if (!writer) return fail("record", writer.error());
  const bool hydra = o.driver == "hydra";
  // A Hydra's recording starts with its descriptor, so that a reader finds it by VID/PID;
  // a Polhemus unit's PID depends on the model, and its records are found by their shape.
  if (hydra)
    writer.value().write_enumeration(kBus, kAddress, UsbIds{kHydraVendorId, kHydraProductId},
                                     std::chrono::duration_cast<std::chrono::nanoseconds>(
                                         std::chrono::system_clock::now().time_since_epoch())
                                         .count());
  // Captures carry wall-clock times (as usbmon's do); the reports arrive stamped on the
  // monotonic clock.
  const TimeNs to_wall_clock =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count() -
      monotonic_now();
  // The tap runs on the reader thread and writes the file there: a recording, unlike the
  // daemon, may block its reader on the disk. Only the reader writes until the source is
  // destroyed, and close() runs after that.
  std::atomic<std::uint64_t> transfers{0};
  LiveSourceOptions live;
  live.tap = [&](std::uint8_t endpoint, std::span<const std::uint8_t> data, TimeNs t) {
    const UsbStreamKey key{kBus, kAddress, endpoint,
                           hydra ? UsbTransferType::interrupt : UsbTransferType::bulk};
    writer.value().write_in(key, data, t + to_wall_clock);
    transfers.fetch_add(1, std::memory_order_relaxed);
  };
  std::unique_ptr<DeviceSource> source;
  if (hydra) {
    HydraOptions h;
    if (!o.serial.empty()) h.serial = o.serial;
    source = create_hydra_source(h, {}, live);
  } else {
    PolhemusOptions p;
    if (!o.serial.empty()) p.serial = o.serial;
    p.live = live;
    source = create_polhemus_source(p);
  }
  ::signal(SIGINT, [](int) { g_interrupted.store(true); });
  ::signal(SIGTERM, [](int) { g_interrupted.store(true); });
  std::cout << "sparsebody record: " << source->info().name << " -> " << o.out
            << (o.seconds > 0 ? fmt::format(" for {} s", o.seconds) : std::string(" until Ctrl-C")) << "\n";
  const TimeNs until = o.seconds > 0 ? monotonic_now() + seconds_to_ns(o.seconds) : INT64_MAX;
  std::array<DeviceSample, 256> drain;
  std::string last_detail;
  while (!g_interrupted.load() && monotonic_now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    while (source->read(monotonic_now(), drain) > 0) {
    }
    const SourceHealth h = source->health();
    const std::string detail(h.detail.data());
    if (detail != last_detail) std::cout << "  " << detail << "\n";
    last_detail = detail;
  }
  const SourceHealth h = source->health();
  source.reset();  // stops the reader: nothing writes any more
  const Status closed = writer.value().close();
  if (!closed) return fail("record", closed.error());
  std::cout << fmt::format("  {} transfers recorded, {} reports, {} refused, link {}\n", transfers.load(), h.reports,
                           h.decode_errors, to_string(h.link));
  if (transfers.load() == 0)
    return fail("record", Error{"nothing was recorded: " + last_detail});
  return 0;
}

}  // namespace

void register_record(CLI::App& app, ExitStatus& status) {
  auto o = std::make_shared<RecordOptions>();
  CLI::App* cmd = app.add_subcommand(
      "record", "Record a live device's raw reports into a usbmon capture (pcap) for decode and replay");
  cmd->add_option("--driver", o->driver, "Which device")->required()->check(CLI::IsMember({"hydra", "polhemus"}));
  cmd->add_option("--out", o->out, "Output capture (pcap, link type 220)")->required();
  cmd->add_option("--seconds", o->seconds, "How long (default: until Ctrl-C)")->check(finite_range(0.0, 86400.0));
  cmd->add_option("--serial", o->serial, "Which device, when several are plugged in");
  cmd->callback([o, &status] { status.code = run_record(*o); });
}

}  // namespace sparsebody::cli
