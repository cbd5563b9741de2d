// The BVH reader (mocap/bvh_reader.hpp) on arbitrary bytes, as `sim`, `eval` and the
// daemon's bvh source read files. Whatever parses is retargeted as the commands do, and
// what retargets must survive our writer: written and read back, the same motion.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "core/forward_kinematics.hpp"
#include "mocap/bvh_reader.hpp"
#include "mocap/bvh_writer.hpp"
#include "mocap/retarget.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sparsebody;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto doc = parse_bvh(text, "fuzz.bvh");
  if (!doc) return 0;
  auto canonical = retarget_to_canonical(doc.value());
  if (!canonical || canonical.value().motion.frames.empty()) return 0;
  const Motion& motion = canonical.value().motion;
  // Property: parse -> write -> parse gives the same motion (to the writer's precision).
  auto again_doc = parse_bvh(format_bvh(motion, LengthUnit::metres), "fuzz-again.bvh");
  if (!again_doc) std::abort();  // our own output must always parse
  // Read back as what it is (our scheme, metres): the unit is otherwise guessed from the
  // skeleton's size, and a fuzzed skeleton's size can mislead the guess.
  RetargetOptions as_written;
  as_written.unit = LengthUnit::metres;
  as_written.scheme = "sparsebody";
  auto again = retarget_to_canonical(again_doc.value(), as_written);
  if (!again || again.value().motion.frames.size() != motion.frames.size()) std::abort();
  const JointPoses a = forward_kinematics(motion.skeleton, motion.frames.front());
  const JointPoses b = forward_kinematics(again.value().motion.skeleton, again.value().motion.frames.front());
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const double d = (a[j].position - b[j].position).norm();
    const double scale = 1.0 + a[j].position.norm();
    if (std::isfinite(d) && d > 1e-3 * scale) {
      std::fprintf(stderr, "bvh_fuzzer: joint %zu moved %g m when written and read back (at %g m)\n", j, d,
                   a[j].position.norm());
      std::abort();
    }
  }
  return 0;
}
