# A downstream project: finds the installed sparsebody package and builds a check that
# replays a device log through the tracker, as a game's or an avatar tool's CI would.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/sparsebody/is/installed
#   cmake --build build && build/replay_check recording.csv
cmake_minimum_required(VERSION 3.16)
project(replay_check LANGUAGES CXX)

find_package(sparsebody 0.1 CONFIG REQUIRED)

add_executable(replay_check replay_check.cpp)
# The public headers are C++17: a project on C++17 builds against them.
set_target_properties(replay_check PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
  CXX_EXTENSIONS OFF)
target_link_libraries(replay_check PRIVATE sparsebody::sparsebody)
