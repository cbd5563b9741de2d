#include "drivers/device_log/device_log.hpp"

#include <fmt/format.h>

#include <array>
#include <charconv>
#include <cmath>

#include "core/text_file.hpp"

namespace sparsebody {

std::string format_device_log(std::span<const DeviceSample> samples) {
  fmt::memory_buffer buf;
  fmt::format_to(std::back_inserter(buf), "{}\n", kDeviceLogHeader);
  for (const DeviceSample& s : samples) {
    const Vec3& p = s.pose.position;
    const Quat& q = s.pose.orientation;
    fmt::format_to(std::back_inserter(buf), "{},{},{},{},{},{},{},{},{}\n", s.t_ns, name(s.device),
                   p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z());
  }
  return fmt::to_string(buf);
}

Status write_device_log(const std::string& path, std::span<const DeviceSample> samples) {
  return write_text_file(path, format_device_log(samples));
}

namespace {

std::string_view strip_cr(std::string_view s) {
  if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
  return s;
}

}  // namespace

Result<std::vector<DeviceSample>> parse_device_log(std::string_view text, std::string_view source) {
  const std::string src(source);
  std::vector<DeviceSample> out;
  std::size_t pos = 0;
  int line_no = 0;
  bool have_header = false;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
    const std::string_view line = strip_cr(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    const auto fail = [&](const std::string& what) {
      return Error{src + ":" + std::to_string(line_no) + ": " + what};
    };
    if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
    if (!have_header) {
      if (line != kDeviceLogHeader)
        return fail("expected the header '" + std::string(kDeviceLogHeader) + "', found '" +
                    std::string(line.substr(0, 80)) + "'");
      have_header = true;
      continue;
    }
    std::array<std::string_view, 9> f;
    std::size_t n = 0;
    std::size_t s = 0;
    while (true) {
      const std::size_t comma = line.find(',', s);
      if (n < f.size())
        f[n] = line.substr(s, comma == std::string_view::npos ? line.npos : comma - s);
      ++n;
      if (comma == std::string_view::npos) break;
      s = comma + 1;
    }
    if (n != f.size())
      return fail("expected 9 comma-separated fields (" + std::string(kDeviceLogHeader) +
                  "), found " + std::to_string(n));
    DeviceSample sample;
    const auto [tp, tec] = std::from_chars(f[0].data(), f[0].data() + f[0].size(), sample.t_ns);
    if (tec != std::errc() || tp != f[0].data() + f[0].size())
      return fail("t_ns '" + std::string(f[0]) + "' is not an integer number of nanoseconds");
    const auto role = device_from_name(f[1]);
    if (!role)
      return fail("unknown device '" + std::string(f[1]) +
                  "'; expected head, left_hand or right_hand");
    sample.device = *role;
    std::array<double, 7> v{};
    static constexpr std::array<std::string_view, 7> kNames = {"px", "py", "pz", "qw",
                                                               "qx", "qy", "qz"};
    for (std::size_t i = 0; i < v.size(); ++i) {
      std::string_view t = f[i + 2];
      if (!t.empty() && t.front() == '+') t.remove_prefix(1);
      const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v[i]);
      if (ec != std::errc() || p != t.data() + t.size())
        return fail(std::string(kNames[i]) + " '" + std::string(f[i + 2]) + "' is not a number");
      if (!std::isfinite(v[i]))
        return fail(std::string(kNames[i]) + " is not finite ('" + std::string(f[i + 2]) + "')");
      if (i < 3 && std::abs(v[i]) > kMaxPositionM)
        return fail(std::string(kNames[i]) + " " + std::string(f[i + 2]) + " is beyond " +
                    std::to_string(static_cast<int>(kMaxPositionM)) + " m of the origin; positions are metres");
    }
    sample.pose.position = Vec3(v[0], v[1], v[2]);
    sample.pose.orientation = Quat(v[3], v[4], v[5], v[6]);
    if (sample.pose.orientation.norm() < 1e-6)
      return fail("quaternion (qw, qx, qy, qz) is zero; it must be a unit rotation");
    out.push_back(sample);
  }
  if (!have_header)
    return Error{src + ": the file is empty; expected the header '" +
                 std::string(kDeviceLogHeader) + "'"};
  return out;
}

Result<std::vector<DeviceSample>> read_device_log(const std::string& path) {
  auto text = read_text_file(path);
  if (!text) return text.error();
  return parse_device_log(text.value(), path);
}

}  // namespace sparsebody
