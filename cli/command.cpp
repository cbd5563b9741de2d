#include "cli/command.hpp"

#include <iostream>

namespace sparsebody::cli {

int fail(std::string_view command, const Error& error) {
  std::cerr << "sparsebody " << command << ": error: " << error.message << "\n";
  return 1;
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
    const auto u = unit_from_name(units);
    if (!u) return Error{"--units '" + units + "' is not one of m, cm, mm, in, cmu"};
    o.retarget.unit = *u;
  }
  if (!scheme.empty()) o.retarget.scheme = scheme;
  return o;
}

}  // namespace sparsebody::cli
