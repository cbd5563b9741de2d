#include "viewer/view_messages.hpp"

#include <fmt/format.h>

#include <cmath>
#include <iterator>

#include "core/skeleton.hpp"
#include "sparsebody/version.hpp"

namespace sparsebody {

namespace {

using nlohmann::json;

// Text from devices and files may hold bytes that are not UTF-8: replaced, not thrown on.
std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

// 0.1 mm is below what anyone sees; a value that is not finite is JSON's null.
void append_number(std::string& out, double v) {
  if (std::isfinite(v))
    fmt::format_to(std::back_inserter(out), "{:.4f}", v);
  else
    out += "null";
}

void append_number(std::string& out, float v) { append_number(out, static_cast<double>(v)); }

void append_points(std::string& out, const std::array<std::array<float, 3>, kJointCount>& points) {
  out += '[';
  for (std::size_t j = 0; j < points.size(); ++j)
    for (std::size_t k = 0; k < 3; ++k) {
      if (j + k > 0) out += ',';
      append_number(out, points[j][k]);
    }
  out += ']';
}

std::string_view state_name(DeviceState s) {
  switch (s) {
    case DeviceState::interpolated: return "interpolated";
    case DeviceState::extrapolated: return "extrapolated";
    case DeviceState::lost: return "lost";
  }
  return "lost";
}

}  // namespace

std::string view_hello_json(const ViewHello& h) {
  json j;
  j["type"] = "hello";
  j["version"] = SPARSEBODY_VERSION_STRING;
  j["mode"] = h.mode;
  j["title"] = h.title;
  j["rate_hz"] = h.rate_hz;
  j["joints"] = json::array();
  for (const auto name : kJointNames) j["joints"].push_back(std::string(name));
  j["parents"] = kJointParents;
  j["devices"] = {"headset", "left_controller", "right_controller"};
  j["has_truth"] = h.has_truth;
  j["can_calibrate"] = h.can_calibrate;
  return dump(j);
}

std::string view_tick_json(const ViewTick& t) {
  std::string out;
  out.reserve(t.has_truth ? 2400 : 1400);
  fmt::format_to(std::back_inserter(out), R"({{"type":"tick","index":{},"t":{:.4f},"valid":{},"joints":)",
                 t.index, t.t_s, t.valid);
  append_points(out, t.joints);
  if (t.has_truth) {
    out += R"(,"truth":)";
    append_points(out, t.truth);
  }
  out += R"(,"devices":[)";
  for (std::size_t d = 0; d < t.devices.size(); ++d) {
    const ViewDevice& v = t.devices[d];
    if (d > 0) out += ',';
    out += R"({"p":[)";
    for (std::size_t k = 0; k < 3; ++k) {
      if (k > 0) out += ',';
      append_number(out, v.position[k]);
    }
    out += R"(],"q":[)";
    for (std::size_t k = 0; k < 4; ++k) {
      if (k > 0) out += ',';
      append_number(out, v.orientation[k]);
    }
    fmt::format_to(std::back_inserter(out), R"(],"state":"{}"}})", state_name(v.state));
  }
  out += R"(],"latency_ms":)";
  append_number(out, t.latency_ms);
  out += R"(,"compute_ms":)";
  append_number(out, t.compute_ms);
  out += '}';
  return out;
}

std::string view_status_json(const json& status, std::string_view text, const BrowserCounts& c) {
  json j;
  j["type"] = "status";
  j["status"] = status;
  j["text"] = std::string(text);
  j["viewer"] = {{"browsers", c.browsers}, {"sent", c.sent}, {"dropped", c.dropped}};
  return dump(j);
}

std::string view_calibration_json(bool ok, std::string_view message) {
  return dump(json{{"type", "calibration"}, {"ok", ok}, {"message", std::string(message)}});
}

std::string parse_view_request(std::string_view text) {
  const json j = json::parse(text, nullptr, false);
  if (!j.is_object()) return {};
  const auto type = j.find("type");
  if (type == j.end() || !type->is_string()) return {};
  const std::string t = type->get<std::string>();
  return t == "calibrate" ? t : std::string();
}

}  // namespace sparsebody
