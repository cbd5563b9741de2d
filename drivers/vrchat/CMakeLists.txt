# VRChat as a device source: its head and wrist tracking output received over OSC (UDP,
# core's OSC reader), asked for through an OSCQuery service (HTTP: Boost.Beast) announced
# over mDNS (avahi's client library, to the system's avahi-daemon).
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(AVAHI REQUIRED IMPORTED_TARGET avahi-client)
sparsebody_library(sparsebody_drv_vrchat STATIC
  vrchat_messages.cpp oscquery_service.cpp mdns_announcer.cpp vrchat_source.cpp)
target_link_libraries(sparsebody_drv_vrchat PUBLIC sparsebody_drv_live
  PRIVATE Boost::headers nlohmann_json::nlohmann_json PkgConfig::AVAHI)
