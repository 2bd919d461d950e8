#!/usr/bin/env bash
# Installs the Debian packages camnet needs that are not installed yet.
# Idempotent: prints nothing to install when everything is present.
set -euo pipefail

PACKAGES=(
  cmake ninja-build g++ pkg-config
  libceres-dev libeigen3-dev libopencv-dev libsuitesparse-dev libapriltag-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libgtest-dev libgmock-dev
  libbenchmark-dev python3-matplotlib python3-yaml
)

missing=()
for pkg in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#PACKAGES[@]} Debian packages present"
  exit 0
fi

echo "deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if ! command -v sudo >/dev/null; then
    echo "deps: not root and no sudo; install as root: apt-get install ${missing[*]}" >&2
    exit 1
  fi
  SUDO="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
if ! $SUDO apt-get update -qq; then
  echo "deps: 'apt-get update' failed (offline?). Install by hand: ${missing[*]}" >&2
  exit 1
fi
if ! $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"; then
  echo "deps: 'apt-get install' failed (offline or package missing): ${missing[*]}" >&2
  exit 1
fi
echo "deps: installed ${#missing[@]} package(s)"
