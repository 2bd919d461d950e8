#!/usr/bin/env bash
# Installs the Debian packages camnet needs that are not installed yet.
#   install_deps.sh          what the release and debug builds need
#   install_deps.sh asan     that, plus the sanitizer and fuzzing toolchain (`make test
#                            PRESET=asan` and `make fuzz` pass it): clang, its runtime libraries
#                            with ASan, UBSan and libFuzzer (libclang-rt-dev, Debian 12:
#                            libclang-rt-14-dev) and llvm (llvm-symbolizer, for stack traces)
# Idempotent: one line and nothing installed when everything is present.
set -euo pipefail

PACKAGES=(
  cmake ninja-build g++ pkg-config
  libceres-dev libeigen3-dev libopencv-dev libsuitesparse-dev libapriltag-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libgtest-dev libgmock-dev
  libbenchmark-dev python3-matplotlib python3-yaml
)
for extra in "$@"; do
  case "$extra" in
    asan) PACKAGES+=(clang libclang-rt-dev llvm) ;;
    *)
      echo "deps: unknown extra '$extra' (expected: asan)" >&2
      exit 2
      ;;
  esac
done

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
