#include "cli/command.hpp"

#include <charconv>
#include <cmath>
#include <iostream>
#include <sstream>

namespace sparsebody::cli {

CLI::Validator finite_range(double lo, double hi) {
  std::ostringstream range;
  range << "[" << lo << ", " << hi << "]";
  const std::string allowed = range.str();
  return CLI::Validator(
      [lo, hi, allowed](std::string& text) -> std::string {
        // The whole text, in the C locale's notation ("0x10" and " 5" are not numbers here).
        std::string_view t = text;
        if (t.starts_with('+')) t.remove_prefix(1);
        double v = 0;
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (t.empty() || ec != std::errc() || end != t.data() + t.size()) return "'" + text + "' is not a number";
        if (!std::isfinite(v) || v < lo || v > hi) return "'" + text + "' is not a finite number in " + allowed;
        return {};
      },
      "NUMBER in " + allowed);
}

int fail(std::string_view command, const Error& error) {
  std::cerr << "sparsebody " << command << ": error: " << error.message << "\n";
  return 1;
}

Result<LengthUnit> parse_unit_option(std::string_view option, const std::string& value) {
  const auto u = unit_from_name(value);
  if (!u) return Error{std::string(option) + " '" + value + "' is not one of m, cm, mm, in, cmu"};
  return *u;
}

void BvhInputOptions::add_to(CLI::App& cmd) {
  cmd.add_option("--units", units,
                 "Length unit of the BVH file: m, cm, mm, in, or cmu (CMU's inches/0.45); "
                 "default: detected from the skeleton's size");
  cmd.add_option("--scheme", scheme,
                 "Joint naming scheme of the BVH file (see 'sparsebody skeletons'); "
                 "default: detected from the joint names");
}

Result<MotionLoadOptions> BvhInputOptions::to_load_options() const {
  MotionLoadOptions o;
  if (!units.empty()) {
    const auto u = parse_unit_option("--units", units);
    if (!u) return u.error();
    o.retarget.unit = u.value();
  }
  if (!scheme.empty()) o.retarget.scheme = scheme;
  return o;
}

}  // namespace sparsebody::cli
