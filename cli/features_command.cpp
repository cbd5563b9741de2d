#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/command.hpp"
#include "drivers/device_log/device_log_source.hpp"
#include "core/text_file.hpp"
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

  // Streamed: a long log at a high rate has more feature text than memory (a 1.2 MB log at
  // 1000 Hz is gigabytes), so it goes out in pieces of about 1 MB. A file is written under
  // a temporary name and renamed at the end, so that a failed run leaves none; a device
  // (/dev/null) or a pipe is written directly (core/text_file.hpp replacement_file).
  const std::optional<std::string> target = o.out.empty() ? std::nullopt : replacement_file(o.out);
  const bool renamed = target.has_value();
  const std::string partial = renamed ? *target + ".partial" : o.out;
  std::FILE* out = o.out.empty() ? stdout : std::fopen(partial.c_str(), "wb");
  if (!out) return fail("features", Error{partial + ": cannot open for writing: " + std::strerror(errno)});
  bool write_failed = false;
  int write_errno = 0;
  const auto failed = [&] {
    if (!write_failed) write_errno = errno != 0 ? errno : EIO;
    write_failed = true;
  };
  fmt::memory_buffer buf;
  const auto drain = [&] {
    errno = 0;
    if (!write_failed && std::fwrite(buf.data(), 1, buf.size(), out) != buf.size()) failed();
    buf.clear();
  };
  const auto& names = feature_column_names();
  for (std::size_t k = 0; k < kFeatureCount; ++k)
    fmt::format_to(std::back_inserter(buf), "{}{}", k ? "," : "", names[k]);
  buf.push_back('\n');
  const auto replayed =
      replay_offline(tracker.value(), *source.value(), [&](const TrackerTick& tick) {
        for (std::size_t k = 0; k < kFeatureCount; ++k)  // shortest exact float text
          fmt::format_to(std::back_inserter(buf), "{}{}", k ? "," : "", tick.features[k]);
        buf.push_back('\n');
        if (buf.size() > (1u << 20)) drain();
      });
  drain();
  errno = 0;
  if (std::fflush(out) != 0) failed();
  errno = 0;
  if (!o.out.empty() && std::fclose(out) != 0) failed();
  const auto discard = [&] {
    if (renamed) std::remove(partial.c_str());
  };
  if (!replayed) {
    discard();
    return fail("features", replayed.error());
  }
  const OfflineSummary& run = replayed.value();
  if (run.ticks == 0) {
    discard();
    return fail("features",
                Error{o.log + ": no tick is covered by all three devices (head, "
                              "left_hand, right_hand); check that the log has all three"});
  }
  if (write_failed) {
    discard();
    return fail("features", Error{(o.out.empty() ? std::string("standard output") : partial) +
                                  ": write failed: " + std::strerror(write_errno) + " (disk full?)"});
  }
  if (renamed)
    if (Status replaced = rename_replacement(partial, *target, o.out); !replaced)
      return fail("features", replaced.error());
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
      ->check(finite_range(1.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--format", o->format, "Output format (csv)")->capture_default_str();
  cmd->add_option("--out", o->out, "Write here instead of standard output");
  cmd->callback([o, &status] { status.code = run_features(*o); });
}

}  // namespace sparsebody::cli
