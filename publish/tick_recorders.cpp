#include "publish/tick_recorders.hpp"

#include <fmt/format.h>

#include <cmath>
#include <initializer_list>
#include <iterator>

#include "publish/file_recorder.hpp"

namespace sparsebody {

namespace {

std::string_view state_name(DeviceState s) {
  switch (s) {
    case DeviceState::interpolated:
      return "interpolated";
    case DeviceState::extrapolated:
      return "extrapolated";
    case DeviceState::lost:
      return "lost";
  }
  return "lost";
}

// Shortest text that reads back as the same double; a value JSON cannot hold becomes null
// (the schema refuses it, so a test notices rather than a reader choking on NaN).
void number(double v, std::string& out) {
  if (std::isfinite(v))
    fmt::format_to(std::back_inserter(out), "{}", v);
  else
    out += "null";
}

// A JSON array of numbers: [x, y, z] or a quaternion's [w, x, y, z].
void json_array(std::initializer_list<double> values, std::string& out) {
  char sep = '[';
  for (const double v : values) {
    out += sep;
    number(v, out);
    sep = ',';
  }
  out += ']';
}

void json_vec(const Vec3& v, std::string& out) {
  json_array({v.x(), v.y(), v.z()}, out);
}

void json_quat(const Quat& q, std::string& out) {
  json_array({q.w(), q.x(), q.y(), q.z()}, out);
}

class JsonLinesFormat final : public TickFormat {
 public:
  void header(const RecordedTick&, std::string&) override {}

  void append(const RecordedTick& t, std::string& out) override {
    fmt::format_to(std::back_inserter(out),
                   R"({{"version":{},"t_ns":{},"tick":{},"stream":{},"valid":{},"joints":{{)",
                   kTickJsonVersion, t.t_ns, t.index, t.stream, t.valid);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      if (j > 0) out += ',';
      fmt::format_to(std::back_inserter(out), R"("{}":{{"position":)", kJointNames[j]);
      json_vec(t.world[j].position, out);
      out += R"(,"rotation":)";
      json_quat(t.world[j].orientation, out);
      out += R"(,"local_rotation":)";
      json_quat(t.frame.local_rotations[j], out);
      out += '}';
    }
    out += R"(},"devices":{)";
    for (std::size_t d = 0; d < kDeviceCount; ++d) {
      if (d > 0) out += ',';
      fmt::format_to(std::back_inserter(out), R"("{}":{{"position":)", kDeviceNames[d]);
      json_vec(t.devices.poses[d].position, out);
      out += R"(,"rotation":)";
      json_quat(t.devices.poses[d].orientation, out);
      fmt::format_to(std::back_inserter(out), R"(,"state":"{}"}})", state_name(t.devices.state[d]));
    }
    out += "}}\n";
  }
};

void csv_pose(const Pose& p, std::string& out) {
  const Vec3& v = p.position;
  const Quat& q = p.orientation;
  for (const double x : {v.x(), v.y(), v.z(), q.w(), q.x(), q.y(), q.z()}) {
    out += ',';
    if (std::isfinite(x)) fmt::format_to(std::back_inserter(out), "{}", x);
  }
}

class CsvFormat final : public TickFormat {
 public:
  void header(const RecordedTick&, std::string& out) override {
    out += "t_ns,tick,stream,valid";
    const auto pose_columns = [&out](std::string_view name) {
      for (const char* c : {"px", "py", "pz", "qw", "qx", "qy", "qz"})
        fmt::format_to(std::back_inserter(out), ",{}_{}", name, c);
    };
    for (std::string_view joint : kJointNames) pose_columns(joint);
    // "device_": the headset and the head joint are both called head.
    for (std::string_view device : kDeviceNames) {
      const std::string name = "device_" + std::string(device);
      pose_columns(name);
      fmt::format_to(std::back_inserter(out), ",{}_state", name);
    }
    out += '\n';
  }

  void append(const RecordedTick& t, std::string& out) override {
    fmt::format_to(std::back_inserter(out), "{},{},{},{}", t.t_ns, t.index, t.stream,
                   t.valid ? 1 : 0);
    for (const Pose& p : t.world) csv_pose(p, out);
    for (std::size_t d = 0; d < kDeviceCount; ++d) {
      csv_pose(t.devices.poses[d], out);
      fmt::format_to(std::back_inserter(out), ",{}", state_name(t.devices.state[d]));
    }
    out += '\n';
  }
};

}  // namespace

Result<std::unique_ptr<Publisher>> create_json_lines_recorder(const TickRecorderOptions& o) {
  return create_file_recorder({"json", o.path, o.overwrite}, std::make_unique<JsonLinesFormat>());
}

Result<std::unique_ptr<Publisher>> create_csv_recorder(const TickRecorderOptions& o) {
  return create_file_recorder({"csv", o.path, o.overwrite}, std::make_unique<CsvFormat>());
}

}  // namespace sparsebody
