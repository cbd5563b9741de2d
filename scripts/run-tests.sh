#!/usr/bin/env bash
# Sets everything up and runs every test: the development build (GCC), then the same suite
# under AddressSanitizer + UndefinedBehaviorSanitizer (clang), less the Python training
# tests, with each fuzz target run for 10 s on its corpus (docs/fuzzing.md). The training
# tests run in the development pass only: under the sanitizers the smoke run (Python, and
# the CLI's dataset export, eval and replay) takes about 3.5 minutes, which would put CI
# over its 30-minute budget on these 2-core machines.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
# The VRChat source's mDNS test needs an avahi-daemon (on the system D-Bus). A machine
# that runs systemd has both; a bare container or CI machine gets them started here, if
# this runs as root. Without them that test is skipped, saying why.
if [ "$(id -u)" -eq 0 ] && ! avahi-daemon --check 2> /dev/null; then
  mkdir -p /run/dbus
  [ -S /run/dbus/system_bus_socket ] || dbus-daemon --system --fork || true
  avahi-daemon --daemonize --no-chroot || echo "run-tests: could not start avahi-daemon" >&2
fi
# With a daemon running, the mDNS tests must not skip.
if avahi-daemon --check 2> /dev/null; then export SPARSEBODY_REQUIRE_AVAHI=1; fi
# Where chromium is installed (install-deps installs it), the web viewer's browser test must
# run, not skip.
if [ -x /usr/bin/chromium ]; then export SPARSEBODY_REQUIRE_BROWSER=1; fi
jobs="$(nproc)"
# Line tables only (-g1, as the asan preset has): enough for every backtrace and sanitizer
# report to name file and line, and quicker to build on these 2-core machines than full
# debug info, which only a debugger's view of variables needs (one of the daemon's files:
# 15 % less compile time here, 42 % under the sanitizers).
cmake --preset dev -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG"
cmake --build --preset dev -j"$jobs"
ctest --preset dev
cmake --preset asan
cmake --build --preset asan -j"$jobs"
ctest --preset asan -E '^training_'
