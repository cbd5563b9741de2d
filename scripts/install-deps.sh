#!/usr/bin/env bash
# Installs every Debian package sparsebody needs (build, tests, training), then the web
# viewer's npm packages (three.js, and puppeteer-core for its browser test) into
# viewer/web/node_modules, exactly as package-lock.json pins them.
# Idempotent: packages already present are skipped. Run as root on Debian 12.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  clang-format clang-tidy cppcheck valgrind clang libclang-rt-14-dev
  libeigen3-dev libhidapi-dev libusb-1.0-0-dev libboost-dev
  libspdlog-dev libfmt-dev liblo-dev liblo-tools libpcap-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libsystemd-dev systemd
  libavahi-client-dev avahi-daemon avahi-utils dbus
  python3-torch python3-numpy python3-matplotlib python3-tqdm libopenblas0-pthread
  python3-jsonschema
  chromium
)
# Node.js and npm: the machine's own where it has them, else Debian's.
command -v npm > /dev/null || packages+=(nodejs npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
elif [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: run this script as root (or with sudo) to install them" >&2
  exit 1
else
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
  echo "install-deps: installed ${#missing[@]} packages"
fi

# The viewer's npm packages, once per package-lock.json (a stamp holds its hash). The
# registry is the network's one weak link: a dropped connection is retried, npm's own
# retries first, then the whole install up to 5 times with a growing pause.
web="$(cd "$(dirname "$0")/.." && pwd)/viewer/web"
stamp="$web/node_modules/.sparsebody-lock-sha256"
want="$(sha256sum "$web/package-lock.json" | cut -d' ' -f1)"
if [ "$(cat "$stamp" 2> /dev/null)" != "$want" ]; then
  for attempt in 1 2 3 4 5; do
    if (cd "$web" && npm ci --no-audit --no-fund --fetch-retries=5 \
          --fetch-retry-mintimeout=2000 --fetch-retry-maxtimeout=30000); then
      echo "$want" > "$stamp"
      break
    fi
    if [ "$attempt" -eq 5 ]; then
      echo "install-deps: npm ci in viewer/web failed 5 times; the web viewer needs three.js from" \
        "the npm registry: check the network and run this script again" >&2
      exit 1
    fi
    echo "install-deps: npm ci failed (attempt $attempt of 5); retrying in $((attempt * 10)) s" >&2
    sleep $((attempt * 10))
  done
  echo "install-deps: installed the viewer's npm packages (viewer/web/node_modules)"
fi
