# What every live device shares: the reader thread, the hand-off queue, health and
# reconnecting (live_source), udev's device arrivals that cut the reconnect short
# (device_arrivals, libsystemd's sd-device), the base-to-world mapping (base_frame), and
# the UDP port a network source listens on (udp_listener, Boost.Asio).
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
sparsebody_library(sparsebody_drv_live STATIC live_source.cpp device_arrivals.cpp
  udp_listener.cpp)
target_link_libraries(sparsebody_drv_live PUBLIC sparsebody_drivers Threads::Threads Boost::headers
  PRIVATE PkgConfig::SYSTEMD)
