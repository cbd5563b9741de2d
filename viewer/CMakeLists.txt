# The web viewer (docs/viewer.md): the page in web/ (plain JavaScript, three.js from npm
# in web/node_modules) and its server, Boost.Beast (header-only in Debian's Boost): HTTP for
# the page's files and a WebSocket stream of the ticks. It sits beside publish/: the daemon
# adds its publisher to a session, `sparsebody view` feeds it from a file.
find_package(Boost 1.74 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
include(GNUInstallDirs)
sparsebody_library(sparsebody_viewer STATIC
  view_tick.cpp view_publisher.cpp view_messages.cpp web_root.cpp view_access.cpp browser_socket.cpp
  view_server.cpp)
file(RELATIVE_PATH SPARSEBODY_BIN_TO_VIEWER "/prefix/${CMAKE_INSTALL_BINDIR}"
  "/prefix/${CMAKE_INSTALL_DATADIR}/sparsebody/viewer")
set_source_files_properties(web_root.cpp PROPERTIES COMPILE_DEFINITIONS
  "SPARSEBODY_SOURCE_VIEWER_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/web\";SPARSEBODY_BIN_TO_VIEWER=\"${SPARSEBODY_BIN_TO_VIEWER}\"")
target_link_libraries(sparsebody_viewer
  PUBLIC sparsebody_publish sparsebody_tracker nlohmann_json::nlohmann_json
  PRIVATE Boost::headers fmt::fmt sparsebody_version)

# cmake --install: the page and the parts of three.js it loads.
install(DIRECTORY web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sparsebody/viewer
  FILES_MATCHING PATTERN "*.html" PATTERN "*.js" PATTERN "*.css"
  PATTERN "node_modules" EXCLUDE)
install(DIRECTORY web/node_modules/three/build
  DESTINATION ${CMAKE_INSTALL_DATADIR}/sparsebody/viewer/node_modules/three OPTIONAL)
install(DIRECTORY web/node_modules/three/examples/jsm/controls
  DESTINATION ${CMAKE_INSTALL_DATADIR}/sparsebody/viewer/node_modules/three/examples/jsm OPTIONAL)
install(FILES web/node_modules/three/LICENSE
  DESTINATION ${CMAKE_INSTALL_DATADIR}/sparsebody/viewer/node_modules/three OPTIONAL)
