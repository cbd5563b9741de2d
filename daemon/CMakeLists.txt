# sparsebodyd: its config (TOML), the session that wires sources, tracker and publishers,
# the status socket, systemd integration, and the binary. The command-line tool links the
# library for `replay --publish`, `status` and `calibrate --live`.
#
# toml++ is linked as Debian's compiled library (libtomlplusplus3, via its CMake package,
# which defines TOML_HEADER_ONLY=0): one copy of the parser for the whole program instead of
# one per translation unit (slow builds), and no mix of header-only and compiled modes
# across targets, which would break the one-definition rule.
find_package(tomlplusplus REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

sparsebody_library(sparsebody_daemon STATIC
  config.cpp device_sources.cpp paths.cpp session.cpp status_json.cpp status_server.cpp publisher_monitor.cpp
  logging.cpp service.cpp)
target_link_libraries(sparsebody_daemon
  PUBLIC sparsebody_publish sparsebody_viewer sparsebody_drv_simulated sparsebody_drv_device_log sparsebody_mocap
    sparsebody_drv_hydra sparsebody_drv_polhemus sparsebody_drv_vmc_input sparsebody_drv_vrchat
    nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus Boost::headers spdlog::spdlog fmt::fmt PkgConfig::SYSTEMD)

include(GNUInstallDirs)
add_executable(sparsebodyd main.cpp)
target_link_libraries(sparsebodyd PRIVATE sparsebody_daemon CLI11::CLI11 sparsebody_version
  sparsebody_warnings)
target_compile_definitions(sparsebodyd PRIVATE
  SPARSEBODY_DEFAULT_CONFIG="${CMAKE_INSTALL_FULL_SYSCONFDIR}/sparsebody/sparsebodyd.toml")

# cmake --install: the daemon, its unit (paths filled in for this prefix), the example
# config as the service's config, the udev rules and the group they name.
# Relative to the install prefix (so that DESTDIR and --prefix move them); the unit's own
# paths are the configured prefix's. Packagers: -DCMAKE_INSTALL_PREFIX=/usr
# -DCMAKE_INSTALL_SYSCONFDIR=/etc.
set(SPARSEBODY_SYSTEMD_UNIT_DIR "lib/systemd/system" CACHE STRING "Where the systemd unit is installed")
set(SPARSEBODY_UDEV_RULES_DIR "lib/udev/rules.d" CACHE STRING "Where the udev rules are installed")
set(SPARSEBODY_SYSUSERS_DIR "lib/sysusers.d" CACHE STRING "Where the sysusers.d file is installed")
set(SPARSEBODY_BINDIR "${CMAKE_INSTALL_FULL_BINDIR}")
set(SPARSEBODY_CONFIG_FILE "${CMAKE_INSTALL_FULL_SYSCONFDIR}/sparsebody/sparsebodyd.toml")
configure_file(systemd/sparsebodyd.service.in sparsebodyd.service @ONLY)
install(TARGETS sparsebodyd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sparsebodyd.service DESTINATION ${SPARSEBODY_SYSTEMD_UNIT_DIR})
# The example is always installed as documentation; as the service's config (the unit's
# path, under DESTDIR when staging) only where none exists yet, so that reinstalling never
# overwrites a user's settings.
install(FILES sparsebodyd.toml DESTINATION ${CMAKE_INSTALL_DOCDIR})
# `cmake --install --prefix P` for another prefix than the configured one (a staging
# folder) puts it under P/etc, not in the configured prefix's etc.
install(CODE "
  set(etc \"${CMAKE_INSTALL_FULL_SYSCONFDIR}\")
  if(NOT \"\${CMAKE_INSTALL_PREFIX}\" STREQUAL \"${CMAKE_INSTALL_PREFIX}\")
    set(etc \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_SYSCONFDIR}\")
  endif()
  set(config \"\$ENV{DESTDIR}\${etc}/sparsebody/sparsebodyd.toml\")
  if(EXISTS \"\${config}\")
    message(STATUS \"Keeping: \${config}\")
  else()
    file(INSTALL \"${CMAKE_CURRENT_SOURCE_DIR}/sparsebodyd.toml\"
         DESTINATION \"\${etc}/sparsebody\")
  endif()")
install(FILES ${PROJECT_SOURCE_DIR}/udev/70-sparsebody.rules DESTINATION ${SPARSEBODY_UDEV_RULES_DIR})
install(FILES systemd/sparsebody.sysusers DESTINATION ${SPARSEBODY_SYSUSERS_DIR}
  RENAME sparsebody.conf)
