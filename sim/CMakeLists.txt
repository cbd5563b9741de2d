find_package(fmt REQUIRED)

sparsebody_library(sparsebody_sim STATIC
  bvh_document.cpp bvh_reader.cpp bvh_writer.cpp length_units.cpp naming_schemes.cpp
  retarget.cpp resample.cpp device_simulator.cpp device_log.cpp demo_motion.cpp
  motion_loader.cpp text_file.cpp)
target_link_libraries(sparsebody_sim PUBLIC sparsebody_core PRIVATE fmt::fmt)
