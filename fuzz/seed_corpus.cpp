// Writes each fuzzer's seed corpus: valid inputs of every format, made the way the tests
// make their fixtures (nothing from ../shared), into OUT/<fuzzer>/. libFuzzer mutates
// from these; a corpus that starts from valid files reaches the parsers' deep states.
//   fuzz_seed_corpus OUT SOURCE_DIR
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "drivers/device_log/device_log.hpp"
#include "drivers/simulated/device_simulator.hpp"
#include "mocap/bvh_writer.hpp"
#include "mocap/demo_motion.hpp"
#include "publish/osc_writer.hpp"
#include "tests/drivers/polhemus/polhemus_wire_builders.hpp"
#include "tests/mocap/source_bvh_fixture.hpp"
#include "tests/support/hydra_reports.hpp"
#include "tests/support/liberty_capture.hpp"

namespace fs = std::filesystem;
using namespace sparsebody;

namespace {

fs::path g_out;

void put(const std::string& fuzzer, const std::string& name, const std::string& bytes) {
  fs::create_directories(g_out / fuzzer);
  std::ofstream(g_out / fuzzer / name, std::ios::binary) << bytes;
}

template <class Bytes>
std::string text_of(const Bytes& b) {
  return std::string(reinterpret_cast<const char*>(b.data()), b.size());
}

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string osc(std::string_view address, std::string_view tags, const std::vector<float>& floats,
                std::string_view text = {}) {
  std::array<std::byte, 512> buffer{};
  OscMessageWriter w(buffer, address, tags);
  if (!text.empty()) w.s(text);
  for (const float f : floats) w.f(f);
  return text_of(w.bytes());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: fuzz_seed_corpus OUT SOURCE_DIR\n";
    return 2;
  }
  g_out = argv[1];
  const fs::path src = argv[2];
  const Motion walk = make_demo_motion(1.0, 30.0);

  put("bvh_fuzzer", "canonical.bvh", format_bvh(walk));
  put("bvh_fuzzer", "cmu.bvh", testing::make_source_bvh(walk, testing::cmu_spec(), 3));
  put("bvh_fuzzer", "bandai_namco.bvh", testing::make_source_bvh(walk, testing::bandai_namco_spec()));
  put("bvh_fuzzer", "lafan1.bvh", testing::make_source_bvh(walk, testing::lafan1_spec()));

  SimulatorSettings sim = default_simulator_settings();
  const auto samples = simulate_devices(walk, sim);
  put("device_log_fuzzer", "walk.csv", format_device_log(samples));
  put("device_log_fuzzer", "short.csv",
      format_device_log(std::span(samples).first(std::min<std::size_t>(samples.size(), 12))));

  for (const char* f : {"parity_lstm.safetensors", "parity_sparsebody.safetensors", "parity_avatarposer.safetensors"})
    put("safetensors_fuzzer", f, file_text(src / "model/testdata" / f));

  put("config_fuzzer", "sparsebodyd.toml", file_text(src / "daemon/sparsebodyd.toml"));
  put("config_fuzzer", "run-demo.toml", file_text(src / "scripts/run-demo.toml"));
  put("config_fuzzer", "run-vrchat.toml", file_text(src / "scripts/run-vrchat.toml"));

  put("osc_fuzzer", "vmc_hmd", osc("/VMC/Ext/Hmd/Pos", "sfffffff", {0, 1.6f, 0, 0, 0, 0, 1}, "HMD0"));
  put("osc_fuzzer", "vmc_con_local", osc("/VMC/Ext/Con/Pos/Local", "sfffffff", {0.3f, 1.1f, 0.2f, 0, 0, 0, 1}, "LHR-1"));
  put("osc_fuzzer", "vrchat_head", osc("/tracking/vrsystem/head/pose", "ffffff", {0, 1.6f, 0, 0, 90, 0}));
  put("osc_fuzzer", "vrchat_wrist", osc("/tracking/vrsystem/leftwrist/pose", "ffffff", {-0.3f, 1.1f, 0.2f, 10, 0, 0}));

  testing::WandIn left, right;
  left.position_mm = Vec3(-200, -100, -300);
  right.position_mm = Vec3(200, -100, -300);
  std::string hydra;
  for (std::uint8_t seq = 0; seq < 4; ++seq) {
    hydra += static_cast<char>(52);
    hydra += text_of(testing::hydra_report(seq, left, right));
  }
  put("hydra_fuzzer", "four_reports", hydra);

  testing::WirePose wire;
  wire.z_cm = 50;
  wire.qw = 1;
  std::string polhemus;
  for (std::uint32_t frame = 0; frame < 3; ++frame)
    for (std::uint8_t station = 1; station <= 3; ++station) {
      const auto record = testing::liberty_record(station, frame, wire);
      polhemus += static_cast<char>(record.size() - 1);
      polhemus += text_of(record);
    }
  put("polhemus_fuzzer", "liberty_records", polhemus);
  const auto viper = testing::viper_pno_frame(7, {testing::ViperSensor{}});
  put("polhemus_fuzzer", "viper_frame", std::string(1, static_cast<char>(viper.size() - 1)) + text_of(viper));

  const fs::path capture = g_out / "liberty.pcapng";
  fs::create_directories(g_out);
  if (!testing::write_liberty_capture(capture.string(), simulate_devices(make_demo_motion(0.2, 30.0), sim))) {
    std::cerr << "fuzz_seed_corpus: cannot write " << capture << "\n";
    return 1;
  }
  put("usbmon_fuzzer", "liberty.pcapng", file_text(capture));
  fs::remove(capture);

  put("http_fuzzer", "page", "GET / HTTP/1.1\r\nHost: 127.0.0.1:39545\r\n\r\n");
  put("http_fuzzer", "three", "GET /vendor/three/build/three.module.js HTTP/1.1\r\nHost: localhost\r\n\r\n");
  put("http_fuzzer", "upgrade",
      "GET /stream HTTP/1.1\r\nHost: 127.0.0.1:39545\r\nOrigin: http://127.0.0.1:39545\r\n"
      "Upgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Version: 13\r\n"
      "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n\r\n");
  put("http_fuzzer", "host_info", "GET /?HOST_INFO HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  put("http_fuzzer", "node", "HEAD /tracking/vrsystem?TYPE HTTP/1.1\r\nHost: [::1]:9001\r\n\r\n");
  put("http_fuzzer", "calibrate", R"({"type":"calibrate"})");
  std::cout << "fuzz_seed_corpus: wrote the seeds under " << g_out << "\n";
  return 0;
}
