#!/usr/bin/env bash
# Installs every Debian 12 package that drnsim's build, tests, plots and benchmarks need.
# Non-interactive and idempotent: packages already present are skipped by apt.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libembree-dev libbullet-dev liboctomap-dev libassimp-dev libsdformat-dev libeigen3-dev
  libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev libtbb-dev
  nlohmann-json3-dev libpng-dev zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  openmpi-bin libopenmpi-dev
  clang-format
  clang libclang-rt-14-dev llvm
  python3 python3-numpy python3-matplotlib
  pybind11-dev python3-dev python3-pytest
  chromium
)
# The replay viewer's front-end (src/viewer/web, docs/viewer.md) is bundled with Node. Use the
# machine's Node when it has one (apt must not fight a nodesource nodejs); else Debian's.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  PACKAGES+=(nodejs npm)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
else
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# three.js, esbuild and playwright-core for the viewer, pinned by package-lock.json; npm ci
# again only when the lock file changed since the last install.
web="$(cd "$(dirname "$0")/.." && pwd)/src/viewer/web"
if [[ ! -f "$web/node_modules/.package-lock.json" || "$web/package-lock.json" -nt "$web/node_modules/.package-lock.json" ]]; then
  echo "setup: npm ci in $web"
  (cd "$web" && npm ci --no-audit --no-fund)
else
  echo "setup: $web/node_modules up to date"
fi
