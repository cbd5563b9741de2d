#include <fmt/format.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/command.hpp"
#include "core/text_file.hpp"
#include "drivers/device_log/device_log_source.hpp"
#include "tracker/offline_replay.hpp"

namespace sparsebody::cli {
namespace {

struct FeaturesOptions {
  std::string log;
  std::string out;
  double rate = kModelRateHz;
  std::string format = "csv";
};

int run_features(const FeaturesOptions& o) {
  if (o.format != "csv")
    return fail("features", Error{"--format '" + o.format + "' is not supported; use csv"});
  auto source = create_device_log_source(o.log, Playback{});
  if (!source) return fail("features", source.error());
  TrackerOptions options;
  options.rate_hz = o.rate;
  auto tracker = BodyTracker::create(nullptr, options);
  if (!tracker) return fail("features", tracker.error());

  fmt::memory_buffer buf;
  const auto& names = feature_column_names();
  for (std::size_t k = 0; k < kFeatureCount; ++k)
    fmt::format_to(std::back_inserter(buf), "{}{}", k ? "," : "", names[k]);
  buf.push_back('\n');
  const auto replayed =
      replay_offline(tracker.value(), *source.value(), [&](const TrackerTick& tick) {
        for (std::size_t k = 0; k < kFeatureCount; ++k)  // shortest exact float text
          fmt::format_to(std::back_inserter(buf), "{}{}", k ? "," : "", tick.features[k]);
        buf.push_back('\n');
      });
  if (!replayed) return fail("features", replayed.error());
  const OfflineSummary& run = replayed.value();
  if (run.ticks == 0)
    return fail("features",
                Error{o.log + ": no tick is covered by all three devices (head, "
                              "left_hand, right_hand); check that the log has all three"});
  if (o.out.empty()) {
    std::fwrite(buf.data(), 1, buf.size(), stdout);
  } else {
    const Status st = write_text_file(o.out, fmt::to_string(buf));
    if (!st) return fail("features", st.error());
  }
  const InputStats& s = run.stats;
  std::uint64_t rejected = 0;
  for (const auto& d : s.device) rejected += d.rejected();
  if (rejected > 0 || s.clock_jumps > 0)
    std::cerr << "sparsebody features: warning: " << o.log << ": " << s.summary() << "\n";
  return 0;
}

}  // namespace

void register_features(CLI::App& app, ExitStatus& status) {
  auto o = std::make_shared<FeaturesOptions>();
  CLI::App* cmd = app.add_subcommand(
      "features", "Align a device log to the model's ticks and print the 54 features per tick");
  cmd->add_option("--log", o->log, "Device log (CSV: t_ns,device,px,py,pz,qw,qx,qy,qz)")
      ->required();
  cmd->add_option("--rate", o->rate, "Tick rate")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--format", o->format, "Output format (csv)")->capture_default_str();
  cmd->add_option("--out", o->out, "Write here instead of standard output");
  cmd->callback([o, &status] { status.code = run_features(*o); });
}

}  // namespace sparsebody::cli
