find_package(fmt REQUIRED)

# Motion capture in: BVH, units, naming schemes, retargeting onto the canonical skeleton,
# resampling; and the procedural demo motion.
sparsebody_library(sparsebody_mocap STATIC
  bvh_document.cpp bvh_reader.cpp bvh_writer.cpp length_units.cpp naming_schemes.cpp
  retarget.cpp resample.cpp demo_motion.cpp motion_loader.cpp)
target_link_libraries(sparsebody_mocap PUBLIC sparsebody_core PRIVATE fmt::fmt)
