# Outputs: each tick's body to the network (VMC, VRChat OSC trackers, plain OSC: OSC
# encoded here, sent with Boost.Asio) or to a file (BVH, JSON Lines, CSV).
sparsebody_library(sparsebody_publish STATIC
  osc_writer.cpp udp_sender.cpp udp_publisher.cpp humanoid_rest.cpp
  vmc_publisher.cpp vrchat_publisher.cpp osc_publisher.cpp file_recorder.cpp bvh_recorder.cpp
  tick_recorders.cpp)
find_package(Boost 1.74 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
target_link_libraries(sparsebody_publish PUBLIC sparsebody_tracker sparsebody_mocap
  PRIVATE Boost::headers fmt::fmt Threads::Threads)
