#include "daemon/logging.hpp"

#include <sys/stat.h>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/sinks/systemd_sink.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace sparsebody {

namespace {

// systemd.exec(5): $JOURNAL_STREAM is "DEVICE:INODE" of the stream systemd connected; it
// is inherited by children, so only a stderr that is that very stream goes to the journal.
bool stderr_is_the_journal() {
  const char* v = std::getenv("JOURNAL_STREAM");
  if (!v) return false;
  unsigned long long dev = 0, ino = 0;
  if (std::sscanf(v, "%llu:%llu", &dev, &ino) != 2) return false;
  struct stat st {};
  if (fstat(2, &st) != 0) return false;
  return static_cast<unsigned long long>(st.st_dev) == dev &&
         static_cast<unsigned long long>(st.st_ino) == ino;
}

}  // namespace

Status set_up_logging(const std::string& level) {
  const auto l = spdlog::level::from_str(level);
  if (l == spdlog::level::off && level != "off")
    return Error{"unknown log level '" + level + "'; give trace, debug, info, warn or error"};
  // One logger for the process's life: spdlog's default logger must not be replaced while
  // other threads may log (a reload only changes the level).
  static std::once_flag once;
  std::call_once(once, [] {
    std::shared_ptr<spdlog::logger> logger;
    if (stderr_is_the_journal()) {
      logger = std::make_shared<spdlog::logger>(
          "sparsebodyd", std::make_shared<spdlog::sinks::systemd_sink_mt>("sparsebodyd"));
      logger->set_pattern("%v");  // the journal keeps the time and the priority
    } else {
      logger = std::make_shared<spdlog::logger>(
          "sparsebodyd", std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
      logger->set_pattern("%Y-%m-%d %H:%M:%S.%e %^%l%$ %v");
    }
    logger->flush_on(spdlog::level::info);
    spdlog::set_default_logger(logger);
  });
  spdlog::set_level(l);
  return Ok{};
}

}  // namespace sparsebody
