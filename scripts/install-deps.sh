#!/usr/bin/env bash
# Installs every Debian package sparsebody needs (build, tests, training).
# Idempotent: packages already present are skipped by apt. Run as root on Debian 12.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  clang-format clang-tidy cppcheck valgrind
  libeigen3-dev libhidapi-dev libusb-1.0-0-dev libboost-dev
  libspdlog-dev libfmt-dev liblo-dev liblo-tools libpcap-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libsystemd-dev systemd
  libavahi-client-dev avahi-daemon avahi-utils dbus
  python3-torch python3-numpy python3-matplotlib python3-tqdm libopenblas0-pthread
  python3-jsonschema
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: run this script as root (or with sudo) to install them" >&2
  exit 1
fi

export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${#missing[@]} packages"
