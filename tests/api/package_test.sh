#!/usr/bin/env bash
# The package as a user gets it: `cmake --install --prefix` into a temporary folder, then
# examples/replay-check built against it twice (find_package(sparsebody CONFIG), and
# pkg-config with a plain compiler call), each public header compiled alone as C++17, and
# the example run on a demo recording made by the installed tool, finding the installed
# weights by name.
#   package_test.sh BUILD_DIR SOURCE_DIR CXX "CXXFLAGS" "LDFLAGS"
set -euo pipefail
build="$1" source="$2" cxx="$3" cxxflags="$4" ldflags="$5"
stage="$(mktemp -d)"
trap 'rm -rf "$stage"' EXIT
prefix="$stage/prefix"
cmake --install "$build" --prefix "$prefix" > "$stage/install.log"
libdir="$(sed -n 's/^CMAKE_INSTALL_LIBDIR:PATH=//p' "$build/CMakeCache.txt")"
[ -n "$libdir" ] || libdir=lib
for f in include/sparsebody/sparsebody.hpp include/sparsebody/version.hpp \
         "$libdir/cmake/sparsebody/sparsebodyConfig.cmake" \
         "$libdir/cmake/sparsebody/sparsebodyConfigVersion.cmake" \
         "$libdir/pkgconfig/sparsebody.pc" share/sparsebody/weights/sparsebody.safetensors; do
  [ -e "$prefix/$f" ] || { echo "not installed: $f"; exit 1; }
done
# Only the API's headers are public: nothing of the stages is installed.
extra="$(cd "$prefix/include" && find . -type f | grep -v '^./sparsebody/[a-z_]*\.hpp$' || true)"
[ -z "$extra" ] || { echo "headers installed beyond sparsebody/*.hpp:"; echo "$extra"; exit 1; }
# Everything the staging folder got stays in it (nothing written to the configured prefix).
grep -v "$prefix" "$stage/install.log" | grep -E '^-- (Installing|Up-to-date)' \
  && { echo "installed outside the staging prefix"; exit 1; }

# Each public header compiles on its own, as C++17, with nothing but the installed tree.
for h in "$prefix"/include/sparsebody/*.hpp; do
  echo "#include <sparsebody/$(basename "$h")>" > "$stage/one.cpp"
  "$cxx" -std=c++17 -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror -fsyntax-only \
    -I"$prefix/include" "$stage/one.cpp" \
    || { echo "$(basename "$h") does not compile alone"; exit 1; }
done

export CXXFLAGS="$cxxflags" LDFLAGS="$ldflags"
cmake -S "$source/examples/replay-check" -B "$stage/example" -G Ninja \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$prefix" > "$stage/example.log" \
  || { cat "$stage/example.log"; exit 1; }
cmake --build "$stage/example" > "$stage/example-build.log" \
  || { cat "$stage/example-build.log"; exit 1; }
# pkg-config, no CMake: the flags it gives build the same program.
export PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig"
[ "$(pkg-config --modversion sparsebody)" = "$(cat "$source/VERSION")" ] \
  || { echo "pkg-config's version is not VERSION's"; exit 1; }
# shellcheck disable=SC2046
"$cxx" -std=c++17 $cxxflags "$source/examples/replay-check/replay_check.cpp" -o "$stage/by-pkg-config" \
  $(pkg-config --cflags --libs sparsebody) -Wl,-rpath,"$prefix/$libdir" $ldflags

# A version the package does not satisfy is refused.
mkdir -p "$stage/newer"
cat > "$stage/newer/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.16)
project(newer LANGUAGES CXX)
find_package(sparsebody 99.0 CONFIG REQUIRED)
CMAKE
if cmake -S "$stage/newer" -B "$stage/newer/build" -DCMAKE_PREFIX_PATH="$prefix" > "$stage/newer.log" 2>&1; then
  echo "find_package(sparsebody 99.0) was satisfied"; exit 1
fi

# One version everywhere: VERSION, both tools, pkg-config (above), the library (the example
# prints it); the shipped weights record the version that exported them.
version="$(cat "$source/VERSION")"
[ "$("$prefix/bin/sparsebody" --version)" = "sparsebody $version" ] || { echo "sparsebody --version is not $version"; exit 1; }
[ "$("$prefix/bin/sparsebodyd" --version)" = "sparsebodyd $version" ] || { echo "sparsebodyd --version is not $version"; exit 1; }
# (Output captured first: grep -q exits at its first match, and the writer's SIGPIPE would
# fail the pipeline under pipefail.)
info="$(env -u SPARSEBODY_MODEL_DIR "$prefix/bin/sparsebody" model-info --model sparsebody)"
grep -Eq "exported by sparsebody [0-9]+\.[0-9]+\.[0-9]+" <<< "$info" \
  || { echo "the installed weights do not record the version that exported them: $info"; exit 1; }

"$prefix/bin/sparsebody" demo --seconds 8 --out-dir "$stage/demo" > /dev/null
log="$stage/demo/walk_and_reach_devices.csv"
out="$(env -u SPARSEBODY_MODEL_DIR "$stage/example/replay_check" "$log")"
echo "$out"
case "$out" in *"sparsebody $version, model sparsebody"*": pass") ;; *) echo "unexpected: $out"; exit 1 ;; esac
env -u SPARSEBODY_MODEL_DIR "$stage/by-pkg-config" "$log" > /dev/null
# It runs on the staged library, and that library found the staged weights by name.
libs="$(ldd "$stage/example/replay_check")"
grep -q "$prefix/$libdir/libsparsebody.so" <<< "$libs" \
  || { echo "the example does not load the installed library:"; echo "$libs"; exit 1; }
env -u SPARSEBODY_MODEL_DIR "$stage/example/replay_check" "$log" "$prefix/share/sparsebody/weights/lstm.safetensors" > /dev/null
# It fails when the check fails: a log whose devices are all on the floor.
awk -F, 'NR == 1 || $2 != "head" { print; next } { $4 = 0.3; print }' OFS=, "$log" > "$stage/low.csv"
if env -u SPARSEBODY_MODEL_DIR "$stage/example/replay_check" "$stage/low.csv" > "$stage/low.log" 2>&1; then
  echo "replay_check passed a recording with the headset 30 cm above the floor:"; cat "$stage/low.log"; exit 1
fi
echo "package test: ok"
