#include "daemon/config.hpp"
#include "publish/vrchat_publisher.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/text_file.hpp"

namespace sparsebody {
namespace {

namespace fs = std::filesystem;

const std::string kExample = std::string(SPARSEBODY_SOURCE_DIR) + "/daemon/sparsebodyd.toml";
const std::string kFile = "/etc/sparsebody/sparsebodyd.toml";  // never read: parse only

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::string error_of(std::string_view text, const std::string& file = kFile) {
  auto r = parse_daemon_config(text, file);
  EXPECT_FALSE(r.ok()) << text;
  return r.ok() ? std::string() : r.error().message;
}

DaemonConfig parsed(std::string_view text, const std::string& file = kFile) {
  auto r = parse_daemon_config(text, file);
  EXPECT_TRUE(r.ok()) << r.error().message;
  return r.ok() ? r.value() : DaemonConfig{};
}

// The example's "#key = value" lines (no space after '#') are the commented-out examples.
std::string uncommented(const std::string& text) {
  std::string out;
  // "#key = ..." and "#[table]" (no space after the '#') are examples; "# ..." explains.
  for (const auto& line : lines_of(text)) {
    const bool example = line.size() > 1 && line[0] == '#' &&
                         ((line[1] >= 'a' && line[1] <= 'z') || line[1] == '[');
    out += (example ? line.substr(1) : line) + "\n";
  }
  return out;
}

TEST(DaemonConfig, ExampleRunsTheDemo) {
  auto r = load_daemon_config(kExample);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const DaemonConfig& c = r.value();
  EXPECT_EQ(c.file, kExample);
  EXPECT_EQ(c.model, "sparsebody");
  EXPECT_EQ(c.embedding_cadence, 0);
  EXPECT_EQ(c.log_level, "info");
  EXPECT_EQ(c.calibration_file, "");
  EXPECT_EQ(c.state_directory, "");
  EXPECT_EQ(c.status_socket, "");
  ASSERT_EQ(c.sources.size(), 1u);
  EXPECT_EQ(c.sources[0].kind, SourceConfig::Kind::demo);
  EXPECT_EQ(c.sources[0].pace, SourceConfig::Pace::real_time);
  EXPECT_TRUE(c.sources[0].loop);
  ASSERT_EQ(c.publishers.size(), 2u);
  EXPECT_EQ(c.publishers[0].kind, PublisherConfig::Kind::vmc);
  EXPECT_EQ(c.publishers[0].host, "127.0.0.1");
  EXPECT_EQ(c.publishers[0].port, 39539);
  EXPECT_EQ(c.publishers[1].kind, PublisherConfig::Kind::osc);
  EXPECT_EQ(c.publishers[1].host, "127.0.0.1");
  EXPECT_EQ(c.publishers[1].port, 9100);
}

// The README's main command (scripts/run-demo.sh) runs the daemon on scripts/run-demo.toml
// and tells the user to open the viewer at 127.0.0.1:39545: the config must serve it there.
TEST(DaemonConfig, TheDemoConfigServesTheViewerWhereTheReadmeSays) {
  const std::string scripts = std::string(SPARSEBODY_SOURCE_DIR) + "/scripts/";
  for (const char* file : {"run-demo.toml", "run-vrchat.toml"}) {
    auto r = load_daemon_config(scripts + file);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(r.value().viewer.enabled) << file;
    EXPECT_EQ(r.value().viewer.host, "127.0.0.1") << file;
    EXPECT_EQ(r.value().viewer.port, 39545) << file;
  }
  for (const std::string& doc : {scripts + "run-demo.sh", std::string(SPARSEBODY_SOURCE_DIR) + "/README.md"}) {
    auto text = read_text_file(doc);
    ASSERT_TRUE(text.ok()) << text.error().message;
    EXPECT_NE(text.value().find("http://127.0.0.1:39545/"), std::string::npos) << doc;
  }
}

TEST(DaemonConfig, ExampleCommentedOutExamplesAreValid) {
  auto text = read_text_file(kExample);
  ASSERT_TRUE(text.ok());
  // The example's device-log source replaces its demo source: drop the demo's table.
  std::string all = uncommented(text.value());
  const auto first = all.find("\n[[source]]\n");
  const auto second = all.find("\n[[source]]\n", first + 1);
  ASSERT_NE(second, std::string::npos);
  all.erase(first, second - first);
  const DaemonConfig c = parsed(all, kExample);
  const fs::path dir = fs::path(kExample).parent_path().lexically_normal();
  ASSERT_EQ(c.sources.size(), 5u);
  EXPECT_EQ(c.sources[0].kind, SourceConfig::Kind::device_log);
  EXPECT_EQ(c.sources[0].path, (dir / "recordings/session.csv").string());
  EXPECT_FALSE(c.sources[0].loop);
  EXPECT_EQ(c.sources[1].kind, SourceConfig::Kind::vmc);
  EXPECT_EQ(c.sources[1].port, 39540);
  ASSERT_EQ(c.sources[1].roles.size(), 3u);
  EXPECT_EQ(c.sources[1].roles[0].first, "LHR-HMD");
  EXPECT_EQ(c.sources[1].roles[0].second, DeviceRole::head);
  EXPECT_EQ(c.sources[1].roles[1].second, std::nullopt);
  EXPECT_EQ(c.sources[2].kind, SourceConfig::Kind::hydra);
  ASSERT_TRUE(c.sources[2].base_position);
  EXPECT_EQ((*c.sources[2].base_position)[1], 0.75);
  EXPECT_EQ(c.sources[3].kind, SourceConfig::Kind::capture);
  EXPECT_EQ(c.sources[3].driver, SourceConfig::Kind::polhemus);
  EXPECT_EQ(c.sources[4].kind, SourceConfig::Kind::vrchat);
  EXPECT_EQ(c.sources[4].port, 0);
  EXPECT_EQ(c.sources[4].http_port, 0);
  EXPECT_TRUE(c.sources[4].advertise);
  ASSERT_EQ(c.publishers.size(), 4u);
  EXPECT_EQ(c.publishers[2].kind, PublisherConfig::Kind::vrchat);
  EXPECT_EQ(c.publishers[2].port, 9000);
  EXPECT_EQ(c.publishers[2].trackers, default_vrchat_trackers());
  EXPECT_EQ(c.publishers[3].kind, PublisherConfig::Kind::bvh);
  EXPECT_EQ(c.publishers[3].path, (dir / "recordings/body.bvh").string());
  EXPECT_EQ(c.calibration_file, (dir / "calibration.toml").string());
  EXPECT_EQ(c.state_directory, "/var/lib/sparsebody");
}

TEST(DaemonConfig, ExampleDocumentsEveryKey) {
  auto text = read_text_file(kExample);
  ASSERT_TRUE(text.ok());
  for (const char* key :
       {"name", "embedding_cadence", "late_policy", "max_extrapolation_ms", "file", "state_directory", "status_socket", "log_level",
        "kind", "path", "pace", "loop", "seed", "seconds", "host", "port", "roles", "serial",
        "base_position", "base_rotation_degrees", "driver",
        "max_datagram_bytes", "optional_bones", "trackers", "head_position", "head_rotation", "enabled",
        "root"}) {
    const std::string lines = "\n" + text.value();
    const std::string k(key);
    EXPECT_NE(lines.find("\n# " + k + ":"), std::string::npos) << key << " is not explained";
    EXPECT_TRUE(lines.find("\n" + k + " = ") != std::string::npos ||
                lines.find("\n#" + k + " = ") != std::string::npos)
        << key << " has no example";
  }
}

TEST(DaemonConfig, Defaults) {
  const DaemonConfig c = parsed(R"(
[[source]]
kind = "demo"
[[publish]]
kind = "vmc"
[[publish]]
kind = "vrchat"
[[publish]]
kind = "osc"
[[publish]]
kind = "bvh"
path = "/tmp/out.bvh"
)");
  EXPECT_EQ(c.model, "sparsebody");
  EXPECT_EQ(c.embedding_cadence, 0);
  EXPECT_EQ(c.log_level, "info");
  EXPECT_EQ(c.calibration_file, "");
  EXPECT_EQ(c.state_directory, "");
  EXPECT_EQ(c.status_socket, "");
  ASSERT_EQ(c.sources.size(), 1u);
  const SourceConfig& s = c.sources[0];
  EXPECT_EQ(s.line, 2);
  EXPECT_EQ(s.pace, SourceConfig::Pace::real_time);
  EXPECT_TRUE(s.loop);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.demo_seconds, 10.0);
  EXPECT_EQ(s.path, "");
  ASSERT_EQ(c.publishers.size(), 4u);
  const auto& vmc = c.publishers[0];
  EXPECT_EQ(vmc.line, 4);
  EXPECT_EQ(vmc.host, "127.0.0.1");
  EXPECT_EQ(vmc.port, 39539);
  EXPECT_EQ(vmc.max_datagram_bytes, 1500u);
  EXPECT_TRUE(vmc.trackers.empty());
  const auto& vrc = c.publishers[1];
  EXPECT_EQ(vrc.port, 9000);
  EXPECT_EQ(vrc.trackers,
            (std::vector<Joint>{Joint::pelvis, Joint::left_ankle, Joint::right_ankle,
                                Joint::left_knee, Joint::right_knee, Joint::spine3,
                                Joint::left_elbow, Joint::right_elbow}));
  EXPECT_TRUE(vrc.head_position);
  EXPECT_FALSE(vrc.head_rotation);
  EXPECT_EQ(c.publishers[2].port, 9100);
  EXPECT_EQ(c.publishers[3].path, "/tmp/out.bvh");
  EXPECT_EQ(default_port(PublisherConfig::Kind::vmc), 39539);
  EXPECT_EQ(default_port(PublisherConfig::Kind::vrchat), 9000);
  EXPECT_EQ(default_port(PublisherConfig::Kind::osc), 9100);
}

TEST(DaemonConfig, EveryValueIsRead) {
  const DaemonConfig c = parsed(R"(
[model]
name = "lstm"
embedding_cadence = 60
[daemon]
log_level = "trace"
[[source]]
kind = "bvh"
path = "/data/take.bvh"
pace = "real-time"
loop = false
seed = 0
[[publish]]
kind = "vrchat"
host = "::1"
port = 1
trackers = ["right_wrist"]
head_position = false
head_rotation = true
[[publish]]
kind = "osc"
host = "receiver.local"
port = 65535
max_datagram_bytes = 65507
)");
  EXPECT_EQ(c.model, "lstm");
  EXPECT_EQ(c.embedding_cadence, 60);
  EXPECT_EQ(c.log_level, "trace");
  ASSERT_EQ(c.sources.size(), 1u);
  EXPECT_EQ(c.sources[0].kind, SourceConfig::Kind::bvh);
  EXPECT_EQ(c.sources[0].path, "/data/take.bvh");
  EXPECT_FALSE(c.sources[0].loop);
  EXPECT_EQ(c.sources[0].seed, 0u);
  const DaemonConfig demo = parsed("[[source]]\nkind = \"demo\"\nseconds = 2.5\nseed = 18446744\n");
  EXPECT_EQ(demo.sources[0].demo_seconds, 2.5);
  EXPECT_EQ(demo.sources[0].seed, 18446744u);
  const DaemonConfig log = parsed("[[source]]\nkind = \"device-log\"\npath = \"/data/log.csv\"\npace = \"real-time\"\n");
  EXPECT_EQ(log.sources[0].pace, SourceConfig::Pace::real_time);
  EXPECT_TRUE(log.sources[0].loop);
  const DaemonConfig fast = parsed("[[source]]\nkind = \"demo\"\npace = \"as-fast-as-possible\"\n");
  EXPECT_EQ(fast.sources[0].pace, SourceConfig::Pace::as_fast_as_possible);
  EXPECT_FALSE(fast.sources[0].loop) << "as fast as possible never loops";
  ASSERT_EQ(c.publishers.size(), 2u);
  EXPECT_EQ(c.publishers[0].host, "::1");
  EXPECT_EQ(c.publishers[0].port, 1);
  EXPECT_EQ(c.publishers[0].trackers, std::vector<Joint>{Joint::right_wrist});
  EXPECT_FALSE(c.publishers[0].head_position);
  EXPECT_TRUE(c.publishers[0].head_rotation);
  EXPECT_EQ(c.publishers[1].host, "receiver.local");
  EXPECT_EQ(c.publishers[1].port, 65535);
  EXPECT_EQ(c.publishers[1].max_datagram_bytes, 65507u);
}

// One line of a config, and the mistake the parser must report on it (if any).
struct ConfigLine {
  std::string toml;
  std::string key = {};     // "" : no mistake on this line
  std::string saying = {};  // a fragment the message must contain
};

TEST(DaemonConfig, EveryMistakeIsOneLineWithItsLineAndKey) {
  const std::vector<ConfigLine> config = {
      {"colour = 1", "colour", "unknown key; allowed at the top level: [model], [alignment], [calibration]"},
      {"[model]"},
      {"name = \"sparsbody\"", "model.name", "did you mean \"sparsebody\"?"},
      {"embedding_cadence = 61", "model.embedding_cadence", "61 is out of range; allowed: an integer in [0, 60]"},
      {"cadence = 3", "model.cadence", "unknown key; allowed in [model]: name, embedding_cadence"},
      {"[calibration]"},
      {"fil = \"c.toml\"", "calibration.fil", "unknown key; did you mean file?"},
      {"[daemon]"},
      {"log_level = \"verbose\"", "daemon.log_level",
       "\"verbose\" is not a log level; allowed: \"trace\", \"debug\", \"info\", \"warn\", \"error\""},
      {"state_dir = \"/x\"", "daemon.state_dir",
       "allowed in [daemon]: state_directory, status_socket, log_level"},
      {"status_socket = \"\"", "daemon.status_socket", "empty path"},
      {""},
      {"[[source]]", "source[1].kind", "missing; add kind = \"device-log\", \"bvh\", \"demo\", \"hydra\", \"polhemus\", \"vmc\", \"vrchat\" or \"capture\""},
      {"path = \"a.csv\""},
      {"[[source]]"},
      {"kind = \"webcam\"", "source[2].kind", "allowed: \"device-log\", \"bvh\", \"demo\""},
      {"[[source]]", "source[3].path", "missing; a device-log source needs the log file"},
      {"kind = \"device-log\""},
      {"seed = 4", "source[3].seed", "a device-log source takes no seed; remove it (seed is for bvh and demo sources)"},
      {"loop = 2", "source[3].loop", "expected a boolean, got an integer"},
      {"[[source]]"},
      {"kind = \"demo\""},
      {"path = \"x.bvh\"", "source[4].path", "a demo source takes no path"},
      {"seconds = 1", "source[4].seconds", "allowed: a number in [2, 600]"},
      {"seed = 1.5", "source[4].seed", "expected an integer, got a"},
      {"loop = \"yes\"", "source[4].loop", "expected a boolean, got a string"},
      {"lop = true", "source[4].lop", "did you mean loop? allowed for a demo source: kind, pace, loop, seed, seconds"},
      {"[[source]]"},
      {"kind = \"bvh\""},
      {"path = \"take.bvh\""},
      {"pace = \"real-time\""},
      {"speed = 2.0", "source[5].speed", "unknown key; "},
      {"seed = -1", "source[5].seed", "allowed: a non-negative integer"},
      {"[[publish]]"},
      {"kind = \"vmc\""},
      {"port = 70000", "publish[1].port", "70000 is out of range; allowed: an integer in [1, 65535]"},
      {"max_datagram_bytes = 100", "publish[1].max_datagram_bytes", "allowed: an integer in [512, 65507]"},
      {"[[publish]]"},
      {"kind = \"vmc\""},
      {"port = \"39539\"", "publish[2].port", "expected an integer, got a string"},
      {"[[publish]]", "publish[3].kind", "missing"},
      {"port = 9000"},
      {"[[publish]]"},
      {"kind = \"osc\""},
      {"[[publish]]", "publish[5]", "sends osc to 127.0.0.1:9100 like publish[4] (line "},
      {"kind = \"osc\""},
      {"port = 9100"},
      {"[[publish]]"},
      {"kind = \"vrchat\""},
      {"trackers = ["},
      {"  \"pelvis\","},
      {"  \"hips\",", "publish[6].trackers[2]", "unknown joint \"hips\"; allowed: pelvis, left_hip"},
      {"  \"pelvis\",", "publish[6].trackers[3]", "\"pelvis\" repeats trackers[1]"},
      {"]"},
      {"max_datagram_bytes = 1500", "publish[6].max_datagram_bytes",
       "a vrchat publisher takes no max_datagram_bytes; remove it (max_datagram_bytes is for vmc and osc publishers)"},
      {"[[publish]]"},
      {"kind = \"vrchat\""},
      {"port = 9001"},
      {"trackers = [\"pelvis\", \"spine1\", \"spine2\", \"spine3\", \"neck\", \"head\", "
       "\"left_knee\", \"right_knee\", \"left_ankle\"]",
       "publish[7].trackers", "9 joints; VRChat takes 1 to 8 trackers"},
      {"[[publish]]"},
      {"kind = \"bvh\""},
      {"host = \"127.0.0.1\"", "publish[8].host", "a bvh publisher takes no host"},
      {"path = \"take.bvh\"", "publish[8].path",
       "would overwrite the input of source[5] (line "},
      {"[[publish]]", "publish[9].path", "missing; a bvh recorder needs the file to write"},
      {"kind = \"bvh\""},
      {"[[publish]]"},
      {"kind = \"bvh\""},
      {"path = \"out/body.bvh\""},
      {"[[publish]]"},
      {"kind = \"bvh\""},
      {"path = \"./out/x/../body.bvh\"", "publish[11].path",
       "records to \"/etc/sparsebody/out/body.bvh\" like publish[10] (line "},
      {"[[publish]]"},
      {"kind = \"midi\"", "publish[12].kind", "allowed: \"vmc\", \"vrchat\", \"osc\", \"bvh\", \"json\", \"csv\""},
      {"port = 0", "publish[12].port", "allowed: an integer in [1, 65535]"},
      {"[[publish]]"},
      {"kind = \"vmc\""},
      {"hots = \"x\"", "publish[13].hots", "did you mean host? allowed for a vmc publisher: kind, host, port, max_datagram_bytes"},
      {"[[publish]]"},
      {"kind = \"osc\""},
      {"host = \"\"", "publish[14].host", "\"\" is not a host"},
  };
  std::string text;
  std::vector<const ConfigLine*> wrong;  // in line order, as the messages must come
  std::vector<int> wrong_line;
  for (std::size_t i = 0; i < config.size(); ++i) {
    text += config[i].toml + "\n";
    if (config[i].key.empty()) continue;
    wrong.push_back(&config[i]);
    wrong_line.push_back(static_cast<int>(i + 1));
  }
  const std::string message = error_of(text);
  const std::vector<std::string> got = lines_of(message);
  ASSERT_EQ(got.size(), wrong.size()) << message;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const std::string start = kFile + ":" + std::to_string(wrong_line[i]) + ": " + wrong[i]->key + ": ";
    EXPECT_TRUE(got[i].starts_with(start)) << got[i] << "\nwants: " << start;
    EXPECT_NE(got[i].find(wrong[i]->saying), std::string::npos)
        << got[i] << "\nwants: " << wrong[i]->saying;
  }
}

TEST(DaemonConfig, Viewer) {
  const std::string source = "[[source]]\nkind = \"demo\"\n";
  const DaemonConfig defaults = parsed(source);
  EXPECT_TRUE(defaults.viewer.enabled);
  EXPECT_EQ(defaults.viewer.host, "127.0.0.1");
  EXPECT_EQ(defaults.viewer.port, kDefaultViewerPort);
  EXPECT_EQ(defaults.viewer.root, "");
  const DaemonConfig c = parsed(source + "[viewer]\nenabled = false\nhost = \"::1\"\nport = 0\nroot = \"web\"\n");
  EXPECT_FALSE(c.viewer.enabled);
  EXPECT_EQ(c.viewer.host, "::1");
  EXPECT_EQ(c.viewer.port, 0);
  EXPECT_EQ(c.viewer.root, "/etc/sparsebody/web");
  EXPECT_EQ(error_of(source + "[viewer]\nhost = \"pc.local\"\n"),
            kFile + ":4: viewer.host: \"pc.local\" is not an IP address; give \"127.0.0.1\" (this "
                    "machine only) or \"0.0.0.0\" (the LAN too, see docs/security.md)");
  EXPECT_NE(error_of(source + "[viewer]\nport = 70000\n").find(":4: viewer.port: 70000 is out of range"),
            std::string::npos);
  EXPECT_NE(error_of(source + "[viewer]\nopen = true\n").find(":4: viewer.open: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("viewer = 1\n" + source).find(":1: viewer: expected a table"), std::string::npos);
}

TEST(DaemonConfig, NoSource) {
  EXPECT_EQ(error_of(""), kFile + ":1: source: no [[source]] table; the daemon needs one, "
                                  "e.g. [[source]] with kind = \"demo\"");
  EXPECT_EQ(error_of("\nsource = []\n[model]\nname = \"ik\"\n"),
            kFile + ":2: source: no [[source]] table; the daemon needs one, "
                    "e.g. [[source]] with kind = \"demo\"");
}

TEST(DaemonConfig, LiveDeviceSources) {
  const DaemonConfig c = parsed(
      "[[source]]\nkind = \"hydra\"\nroles = { left = \"head\", right = \"none\" }\n"
      "base_position = [0, 1, 0.4]\nbase_rotation_degrees = [0, 90, 0]\nserial = \"A1\"\n"
      "[[source]]\nkind = \"polhemus\"\nroles = { 2 = \"left_hand\", 3 = \"right_hand\" }\n"
      "[[source]]\nkind = \"vmc\"\nhost = \"0.0.0.0\"\nport = 39541\n"
      "[[source]]\nkind = \"capture\"\ndriver = \"hydra\"\npath = \"a.pcap\"\npace = \"as-fast-as-possible\"\n");
  ASSERT_EQ(c.sources.size(), 4u);
  const SourceConfig& h = c.sources[0];
  EXPECT_EQ(h.kind, SourceConfig::Kind::hydra);
  ASSERT_EQ(h.roles.size(), 2u);
  EXPECT_EQ(h.roles[0], (std::pair<std::string, std::optional<DeviceRole>>{"left", DeviceRole::head}));
  EXPECT_EQ(h.roles[1], (std::pair<std::string, std::optional<DeviceRole>>{"right", std::nullopt}));
  EXPECT_EQ(h.base_rotation_degrees[1], 90.0);
  EXPECT_EQ(h.serial, "A1");
  EXPECT_FALSE(h.loop);
  EXPECT_EQ(c.sources[1].roles.size(), 2u);
  EXPECT_EQ(c.sources[2].host, "0.0.0.0");
  EXPECT_EQ(c.sources[2].port, 39541);
  EXPECT_EQ(c.sources[3].path, "/etc/sparsebody/a.pcap");
  EXPECT_EQ(c.sources[3].driver, SourceConfig::Kind::hydra);
}

TEST(DaemonConfig, LiveDeviceSourceMistakes) {
  const std::string e = error_of(
      "[[source]]\nkind = \"hydra\"\nroles = { middle = \"head\", left = \"hed\" }\n"  // 3 (keys sorted)
      "pace = \"real-time\"\nport = 5\n"                                                 // 4, 5
      "[[source]]\nkind = \"polhemus\"\nroles = { 17 = \"head\", 1 = \"head\", 2 = \"head\" }\n"  // 8
      "base_position = [0, 1]\nbase_rotation_degrees = [0, 1e9, 0]\n"                      // 9, 10
      "[[source]]\nkind = \"capture\"\npath = \"a.pcap\"\n"                             // 11: no driver
      "[[source]]\nkind = \"vmc\"\nroles = \"head\"\n");                                // 16
  const auto lines = lines_of(e);
  const std::vector<std::string> expected = {
      ":3: source[1].roles.left: \"hed\" is not a role; allowed: \"head\", \"left_hand\", \"right_hand\", \"none\"",
      ":3: source[1].roles.middle: \"middle\" is not a channel: a Hydra has the wands \"left\" and \"right\"",
      ":4: source[1].pace: a hydra source takes no pace; remove it (pace is for device-log, bvh, demo and capture sources)",
      ":5: source[1].port: a hydra source takes no port; remove it (port is for vmc and vrchat sources)",
      ":8: source[2].roles.17: \"17\" is not a channel: a Polhemus station is a number from 1 to 16",
      ":8: source[2].roles.2: the head is already \"1\"'s; give each role one channel",
      ":9: source[2].base_position: expected an array of three numbers, got an array; allowed: three numbers in [-100, 100]",
      ":10: source[2].base_rotation_degrees[2]: 1e+09 is out of range; allowed: three numbers in [-360, 360]",
      ":11: source[3].driver: missing; say whose traffic the capture holds: driver = \"hydra\" or \"polhemus\"",
      ":16: source[4].roles: expected a table of channel = role, got a string; allowed: e.g. roles = { left = \"left_hand\", right = \"head\" }",
  };
  ASSERT_EQ(lines.size(), expected.size()) << e;
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(lines[i], kFile + expected[i]);
}

TEST(DaemonConfig, RoleAssignmentsOnTheCommandLine) {
  auto ok = parse_role_assignments(SourceConfig::Kind::polhemus, {"1=head", "4=none"});
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_EQ(ok.value().size(), 2u);
  EXPECT_FALSE(parse_role_assignments(SourceConfig::Kind::hydra, {"left"}));
  EXPECT_FALSE(parse_role_assignments(SourceConfig::Kind::hydra, {"up=head"}));
  EXPECT_FALSE(parse_role_assignments(SourceConfig::Kind::hydra, {"left=foot"}));
  EXPECT_FALSE(parse_role_assignments(SourceConfig::Kind::hydra, {"left=head", "right=head"}));
  EXPECT_FALSE(parse_role_assignments(SourceConfig::Kind::hydra, {"left=head", "left=none"}));
}

TEST(DaemonConfig, WrongShapesOfTables) {
  EXPECT_EQ(error_of("[source]\nkind = \"demo\"\n"),
            kFile + ":1: source: expected an array of tables, got a table; write [[source]], "
                    "with two brackets, once per source");
  EXPECT_EQ(error_of("model = \"lstm\"\n[[source]]\nkind = \"demo\"\n"),
            kFile + ":1: model: expected a table, got a string; write [model] on its own line");
  EXPECT_EQ(error_of("source = [1, {kind = \"demo\"}]\n"),
            kFile + ":1: source[1]: expected a table, got an integer");
  EXPECT_EQ(error_of("[[source]]\nkind = 3\n"),
            kFile + ":2: source[1].kind: expected a string, got an integer; allowed: "
                    "\"device-log\", \"bvh\", \"demo\", \"hydra\", \"polhemus\", \"vmc\", \"vrchat\", \"capture\"");
  EXPECT_EQ(error_of("[[source]]\nkind = \"demo\"\n[[publish]]\nkind = \"vrchat\"\ntrackers = \"pelvis\"\n"),
            kFile + ":5: publish[1].trackers: expected an array of joint names, got a string; "
                    "allowed: e.g. [\"pelvis\", \"left_ankle\", \"right_ankle\"]");
  EXPECT_EQ(error_of("[[source]]\nkind = \"demo\"\n[[publish]]\nkind = \"vrchat\"\ntrackers = []\n"),
            kFile + ":5: publish[1].trackers: 0 joints; VRChat takes 1 to 8 trackers (remove the "
                    "key for SlimeVR's 8)");
  EXPECT_EQ(error_of("[[source]]\nkind = \"demo\"\n[[publish]]\nkind = \"vrchat\"\ntrackers = [\"head\", 1]\n"),
            kFile + ":5: publish[1].trackers[2]: expected a joint name (a string), got an integer");
}

TEST(DaemonConfig, ANetworkPublisherNeedsARealTimeSource) {
  EXPECT_EQ(error_of("[[source]]\nkind = \"demo\"\npace = \"as-fast-as-possible\"\n"
                     "[[publish]]\nkind = \"vmc\"\n[[publish]]\nkind = \"bvh\"\npath = \"b.bvh\"\n"),
            kFile + ":4: publish[1]: a vmc receiver cannot keep up with source[1] (line 1) played as "
                    "fast as possible; set its pace = \"real-time\", or record it with kind = \"bvh\"");
}

TEST(DaemonConfig, VmcOptionalBones) {
  const std::string base = "[[source]]\nkind = \"demo\"\n";
  EXPECT_TRUE(parsed(base + "[[publish]]\nkind = \"vmc\"\n").publishers[0].optional_bones);
  EXPECT_FALSE(parsed(base + "[[publish]]\nkind = \"vmc\"\noptional_bones = false\n").publishers[0].optional_bones);
  EXPECT_NE(error_of(base + "[[publish]]\nkind = \"osc\"\noptional_bones = false\n")
                .find(":5: publish[1].optional_bones: an osc publisher takes no optional_bones"),
            std::string::npos);
}

TEST(DaemonConfig, Alignment) {
  const std::string base = "[[source]]\nkind = \"demo\"\n";
  const DaemonConfig d = parsed(base);
  EXPECT_EQ(d.late_policy, LatePolicy::wait);
  EXPECT_EQ(d.max_extrapolation_ms, 20.0);
  const DaemonConfig c = parsed(base + "[alignment]\nlate_policy = \"extrapolate\"\nmax_extrapolation_ms = 50\n");
  EXPECT_EQ(c.late_policy, LatePolicy::extrapolate);
  EXPECT_EQ(c.max_extrapolation_ms, 50.0);
  EXPECT_EQ(error_of(base + "[alignment]\nlate_policy = \"guess\"\nmax_extrapolation_ms = 101\n"),
            kFile + ":4: alignment.late_policy: \"guess\" is not a late-device policy; allowed: \"wait\", \"extrapolate\"\n" +
            kFile + ":5: alignment.max_extrapolation_ms: 101 is out of range; allowed: a number in [0, 100]");
}

TEST(DaemonConfig, NonFiniteNumbers) {
  EXPECT_EQ(error_of("[[source]]\nkind = \"demo\"\nseconds = inf\n"),
            kFile + ":3: source[1].seconds: inf is not a finite number; allowed: a number in [2, 600]");
  EXPECT_EQ(error_of("[[source]]\nkind = \"demo\"\nseconds = -nan\n"),
            kFile + ":3: source[1].seconds: nan is not a finite number; allowed: a number in [2, 600]");
}

TEST(DaemonConfig, LoopingAsFastAsPossibleIsRefused) {
  EXPECT_EQ(error_of("[[source]]\nkind = \"demo\"\npace = \"as-fast-as-possible\"\nloop = true\n"),
            kFile + ":4: source[1].loop: true would replay forever at full speed with pace = "
                    "\"as-fast-as-possible\"; remove it, or set pace = \"real-time\"");
  const auto c = parsed("[[source]]\nkind = \"demo\"\npace = \"as-fast-as-possible\"\nloop = false\n");
  ASSERT_EQ(c.sources.size(), 1u);
  EXPECT_FALSE(c.sources[0].loop);
}

TEST(DaemonConfig, DuplicateNetworkTargetsNeedTheSameKindHostAndPort) {
  const std::string base = "[[source]]\nkind = \"demo\"\n";
  // Different kinds, ports or hosts are fine.
  const auto c = parsed(base +
                        "[[publish]]\nkind = \"vmc\"\n"
                        "[[publish]]\nkind = \"vmc\"\nport = 39540\n"
                        "[[publish]]\nkind = \"vmc\"\nhost = \"192.168.1.20\"\n"
                        "[[publish]]\nkind = \"osc\"\nport = 39539\n");
  EXPECT_EQ(c.publishers.size(), 4u);
  EXPECT_EQ(error_of(base + "[[publish]]\nkind = \"vmc\"\n[[publish]]\nkind = \"vmc\"\nport = 39539\n"),
            kFile + ":5: publish[2]: sends vmc to 127.0.0.1:39539 like publish[1] (line 3); "
                    "change host or port, or remove one");
}

TEST(DaemonConfig, RecordersNeedTheirOwnFiles) {
  EXPECT_EQ(error_of("[[source]]\nkind = \"bvh\"\npath = \"/takes/walk.bvh\"\n"
                     "[[publish]]\nkind = \"bvh\"\npath = \"out.bvh\"\n"
                     "[[publish]]\nkind = \"bvh\"\npath = \"/etc/sparsebody/./out.bvh\"\n"
                     "[[publish]]\nkind = \"bvh\"\npath = \"../../takes/walk.bvh\"\n"),
            kFile + ":9: publish[2].path: records to \"/etc/sparsebody/out.bvh\" like publish[1] "
                    "(line 4); give each recorder its own file\n" +
                kFile + ":12: publish[3].path: would overwrite the input of source[1] (line 1), "
                        "\"/takes/walk.bvh\"; record to another file");
}

TEST(DaemonConfig, RelativePathsResolveAgainstTheConfigFolder) {
  const DaemonConfig c = parsed(R"(
[model]
name = "../models/mine.safetensors"
[calibration]
file = "calibration.toml"
[daemon]
state_directory = "state/"
status_socket = "/run//sparsebody/./status.sock"
[[source]]
kind = "device-log"
path = "../logs/a.csv"
[[publish]]
kind = "bvh"
path = "out/body.bvh"
)",
                                "/home/ada/conf/sparsebodyd.toml");
  EXPECT_EQ(c.model, "/home/ada/models/mine.safetensors");
  EXPECT_EQ(c.calibration_file, "/home/ada/conf/calibration.toml");
  EXPECT_EQ(c.state_directory, "/home/ada/conf/state/");
  EXPECT_EQ(c.status_socket, "/run/sparsebody/status.sock");
  ASSERT_EQ(c.sources.size(), 1u);
  EXPECT_EQ(c.sources[0].path, "/home/ada/logs/a.csv");
  const DaemonConfig b = parsed("[[source]]\nkind = \"bvh\"\npath = \"/data/../takes/walk.bvh\"\n",
                                "/home/ada/conf/sparsebodyd.toml");
  EXPECT_EQ(b.sources[0].path, "/takes/walk.bvh");
  ASSERT_EQ(c.publishers.size(), 1u);
  EXPECT_EQ(c.publishers[0].path, "/home/ada/conf/out/body.bvh");

  // A relative config file name: its folder is the working directory.
  const DaemonConfig d = parsed("[model]\nname = \"m.safetensors\"\n[[source]]\nkind = \"demo\"\n", "d.toml");
  EXPECT_EQ(d.model, (fs::current_path() / "m.safetensors").lexically_normal().string());
  EXPECT_EQ(d.file, "d.toml");
}

TEST(DaemonConfig, PathMistakes) {
  const std::string base = "[[source]]\nkind = \"demo\"\n";
  EXPECT_EQ(error_of(base + "[calibration]\nfile = \"~/c.toml\"\n"),
            kFile + ":4: calibration.file: \"~/c.toml\": '~' is not expanded; write the full path");
  EXPECT_EQ(error_of(base + "[model]\nname = \"\"\n"),
            kFile + ":4: model.name: empty; give a shipped model name or a path, or remove the key "
                    "for sparsebody");
  EXPECT_EQ(error_of("[[source]]\nkind = \"bvh\"\npath = \"\"\n"),
            kFile + ":3: source[1].path: empty path; give a file path, or remove the key for the default");
  const std::string long_socket = "/run/" + std::string(120, 's') + ".sock";
  EXPECT_NE(error_of(base + "[daemon]\nstatus_socket = \"" + long_socket + "\"\n")
                .find(":4: daemon.status_socket: resolves to "),
            std::string::npos);
  EXPECT_EQ(parsed(base + "[model]\nname = \"ik\"\n").model, "ik");
}

TEST(DaemonConfig, OddKeysAndValuesStayOnOneLine) {
  EXPECT_EQ(error_of("[[source]]\nkind = \"demo\"\n\"two\\nlines\" = 1\n"),
            kFile + ":3: source[1].\"two\\nlines\": unknown key; allowed for a demo source: kind, "
                    "pace, loop, seed, seconds");
  EXPECT_EQ(error_of("[[source]]\nkind = \"\"\"de\nmo\"\"\"\n"),
            kFile + ":2: source[1].kind: \"de\\nmo\" is not a source kind; did you mean \"demo\"? allowed: \"device-log\", "
                    "\"bvh\", \"demo\", \"hydra\", \"polhemus\", \"vmc\", \"vrchat\", \"capture\"");
}

TEST(DaemonConfig, SyntaxErrorIsOneLine) {
  const std::string message = error_of("[[source]]\nkind = \"demo\"\nloop = tru\n");
  EXPECT_EQ(lines_of(message).size(), 1u) << message;
  EXPECT_TRUE(message.starts_with(kFile + ":3:")) << message;
  EXPECT_NE(message.find(": TOML syntax: "), std::string::npos) << message;
  // Duplicate keys are TOML errors too.
  EXPECT_TRUE(error_of("[[source]]\nkind = \"demo\"\nkind = \"bvh\"\n").starts_with(kFile + ":3:"));
}

TEST(DaemonConfig, GarbageNeverThrows) {
  for (const std::string& text :
       {std::string("\x00\xff\xfe", 3), std::string(300, '['), std::string("a = [") + std::string(5000, '['),
        std::string("x = 99999999999999999999"), std::string("[[source]]\nkind = \"demo\"\nseed = 1979-05-27")}) {
    EXPECT_NO_THROW({
      auto r = parse_daemon_config(text, kFile);
      EXPECT_FALSE(r.ok());
    });
  }
}

TEST(DaemonConfig, UnreadableFile) {
  const std::string missing = ::testing::TempDir() + "no-such-dir/sparsebodyd.toml";
  auto r = load_daemon_config(missing);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, missing + ": cannot open for reading: No such file or directory");
  auto d = load_daemon_config(::testing::TempDir());
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().message, ::testing::TempDir() + ": cannot open for reading: Is a directory; give a file");
}

TEST(DaemonConfig, ConfigSpellings) {
  EXPECT_EQ(to_string(SourceConfig::Kind::device_log), "device-log");
  EXPECT_EQ(to_string(SourceConfig::Kind::bvh), "bvh");
  EXPECT_EQ(to_string(SourceConfig::Kind::demo), "demo");
  EXPECT_EQ(to_string(SourceConfig::Pace::real_time), "real-time");
  EXPECT_EQ(to_string(SourceConfig::Pace::as_fast_as_possible), "as-fast-as-possible");
  EXPECT_EQ(to_string(PublisherConfig::Kind::vmc), "vmc");
  EXPECT_EQ(to_string(PublisherConfig::Kind::vrchat), "vrchat");
  EXPECT_EQ(to_string(PublisherConfig::Kind::osc), "osc");
  EXPECT_EQ(to_string(PublisherConfig::Kind::bvh), "bvh");
  EXPECT_EQ(to_string(PublisherConfig::Kind::json), "json");
  EXPECT_EQ(to_string(PublisherConfig::Kind::csv), "csv");
}

TEST(DaemonConfig, VrchatSource) {
  const DaemonConfig c = parsed(
      "[[source]]\nkind = \"vrchat\"\nhost = \"0.0.0.0\"\nport = 9010\nhttp_port = 9011\n"
      "advertise = false\n[[publish]]\nkind = \"vrchat\"\nhost = \"192.168.1.30\"\n");
  ASSERT_EQ(c.sources.size(), 1u);
  EXPECT_EQ(c.sources[0].kind, SourceConfig::Kind::vrchat);
  EXPECT_EQ(c.sources[0].host, "0.0.0.0");
  EXPECT_EQ(c.sources[0].port, 9010);
  EXPECT_EQ(c.sources[0].http_port, 9011);
  EXPECT_FALSE(c.sources[0].advertise);
  EXPECT_EQ(parsed("[[source]]\nkind = \"vrchat\"\n").sources[0].port, 0);  // any free port
  EXPECT_NE(error_of("[[source]]\nkind = \"vrchat\"\nroles = { a = \"head\" }\n")
                .find("a vrchat source takes no roles"),
            std::string::npos);
  EXPECT_NE(error_of("[[source]]\nkind = \"vmc\"\nhttp_port = 1\n").find("http_port"),
            std::string::npos);
}

// JSON Lines and CSV recorders are recorders: a path each, never one another's, no port.
TEST(DaemonConfig, TickRecorders) {
  const DaemonConfig c = parsed(
      "[[source]]\nkind = \"demo\"\n"
      "[[publish]]\nkind = \"json\"\npath = \"/rec/ticks.jsonl\"\n"
      "[[publish]]\nkind = \"csv\"\npath = \"/rec/ticks.csv\"\n");
  ASSERT_EQ(c.publishers.size(), 2u);
  EXPECT_EQ(c.publishers[0].kind, PublisherConfig::Kind::json);
  EXPECT_EQ(c.publishers[0].path, "/rec/ticks.jsonl");
  EXPECT_EQ(c.publishers[1].kind, PublisherConfig::Kind::csv);
  EXPECT_TRUE(records_to_file(PublisherConfig::Kind::csv));
  EXPECT_FALSE(records_to_file(PublisherConfig::Kind::vrchat));
  EXPECT_NE(error_of("[[publish]]\nkind = \"json\"\n").find(
                "missing; a json recorder needs the file to write"),
            std::string::npos);
  EXPECT_NE(error_of("[[publish]]\nkind = \"bvh\"\npath = \"/rec/a\"\n"
                     "[[publish]]\nkind = \"csv\"\npath = \"/rec/a\"\n")
                .find("records to \"/rec/a\" like publish[1]"),
            std::string::npos);
  EXPECT_NE(error_of("[[publish]]\nkind = \"csv\"\npath = \"/rec/a\"\nport = 9000\n")
                .find("a csv publisher takes no port"),
            std::string::npos);
}

}  // namespace
}  // namespace sparsebody
