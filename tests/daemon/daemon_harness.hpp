// Test support for sparsebodyd end to end: the real binary started on a config, its status
// over the socket (`sparsebody status --json`), liblo's oscdump as a receiver, demo logs.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/text_file.hpp"
#include "drivers/device_log/device_log.hpp"
#include "drivers/simulated/device_simulator.hpp"
#include "mocap/demo_motion.hpp"
#include "tests/support/process.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/udp_receiver.hpp"

namespace sparsebody::daemon_test {

using namespace std::chrono_literals;
using testing::Process;

inline const std::string kDaemon = SPARSEBODYD;
inline const std::string kCli = SPARSEBODY_CLI;

inline std::uint16_t free_udp_port() {
  testing::UdpReceiver r;
  return r.port();
}

inline std::string read(const std::filesystem::path& p) {
  auto t = read_text_file(p.string());
  return t ? t.value() : "";
}

inline void write(const std::filesystem::path& p, const std::string& text) {
  ASSERT_TRUE(write_text_file(p.string(), text));
}

// A device log of the demo motion, as a headset and controllers would record it.
inline std::string demo_log(const std::filesystem::path& dir, double seconds) {
  const auto path = (dir / "devices.csv").string();
  SimulatorSettings s = default_simulator_settings();
  EXPECT_TRUE(write_device_log(path, simulate_devices(make_demo_motion(seconds, 60.0), s)));
  return path;
}

struct DumpLine {
  std::string address;
  std::string types;
  std::vector<std::string> args;
};

// oscdump's lines: "[timetag] /address types arg arg ...", strings in double quotes.
inline std::vector<DumpLine> parse_oscdump(const std::string& text) {
  std::vector<DumpLine> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string w;
    DumpLine d;
    while (words >> w && w.front() != '/') {
    }
    if (w.empty() || w.front() != '/') continue;
    d.address = w;
    words >> d.types;
    while (words >> w) {
      if (w.size() >= 2 && w.front() == '"' && w.back() == '"') w = w.substr(1, w.size() - 2);
      d.args.push_back(w);
    }
    out.push_back(d);
  }
  return out;
}

class Dump {
 public:
  Dump(const std::filesystem::path& dir, const std::string& name)
      : port_(free_udp_port()),
        out_(dir / (name + ".txt")),
        process_({"oscdump", "-L", std::to_string(port_)}, out_.string(),
                 (dir / (name + ".err")).string()) {
    std::this_thread::sleep_for(100ms);  // bound before anything is sent
  }
  std::uint16_t port() const { return port_; }
  std::vector<DumpLine> lines() { return parse_oscdump(read(out_)); }

 private:
  std::uint16_t port_;
  std::filesystem::path out_;
  Process process_;
};

// The daemon's status as `sparsebody status --json` prints it (null if it did not answer).
inline nlohmann::json status_of(const std::string& socket) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto out = dir / ("status_" + std::to_string(::getpid()) + ".json");
  Process p({kCli, "status", "--json", "--socket", socket}, out.string(), out.string() + ".err");
  if (p.wait(5s) != 0) return nullptr;
  return nlohmann::json::parse(read(out), nullptr, false);
}

struct Daemon {
  Daemon(const testing::TempDir& dir, const std::string& config,
         std::vector<std::pair<std::string, std::string>> env = {})
      : config_path(dir.path() / "sparsebodyd.toml"),
        log(dir.path() / "daemon.log"),
        socket((dir.path() / "status.sock").string()) {
    write(config_path, config);
    env.push_back({"STATE_DIRECTORY", (dir.path() / "state").string()});
    process = std::make_unique<Process>(
        std::vector<std::string>{kDaemon, "--config", config_path.string()},
        (dir.path() / "daemon.out").string(), log.string(), env);
  }
  bool serving() {
    return testing::eventually([&] { return status_of(socket).is_object() || !process->running(); },
                               10s) &&
           process->running();
  }
  std::filesystem::path config_path, log;
  std::string socket;
  std::unique_ptr<Process> process;
};

// SIGTERM: exit status 0 within 1 s (what the issue asks of the daemon, with room).
inline void expect_sigterm_stops_within_a_second(Daemon& d) {
  const auto t0 = std::chrono::steady_clock::now();
  d.process->signal(SIGTERM);
  const auto rc = d.process->wait(5s);
  const auto took = std::chrono::steady_clock::now() - t0;
  ASSERT_TRUE(rc.has_value()) << "still running 5 s after SIGTERM";
  EXPECT_EQ(*rc, 0) << read(d.log);
  EXPECT_LT(took, 1s) << "SIGTERM took " << std::chrono::duration<double>(took).count() << " s";
}

// Its own status socket, and the web viewer on any free port: tests run side by side.
inline std::string daemon_section(const testing::TempDir& dir) {
  return "[daemon]\nstatus_socket = \"" + (dir.path() / "status.sock").string() + "\"\n" +
         "[viewer]\nport = 0\n";
}

}  // namespace sparsebody::daemon_test
