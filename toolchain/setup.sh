#!/usr/bin/env bash
# Installs everything the build and the test suite need on a fresh Debian 12
# machine (run as root). Idempotent: packages already present are skipped,
# and apt-get update runs only when something is missing.
#
#   toolchain/setup.sh            host build, sim, tests, plots
#   toolchain/setup.sh --cross    + aarch64/armhf cross compilers, multiarch
#                                   -dev packages and qemu-user
#   toolchain/setup.sh --all      everything CI needs (host + cross + UML/VM)
set -euo pipefail

want_cross=0; want_vm=0
for a in "$@"; do
  case "$a" in
    --cross) want_cross=1 ;;
    --all)   want_cross=1; want_vm=1 ;;
    *) echo "setup.sh: unknown option '$a'" >&2; exit 2 ;;
  esac
done

host_pkgs=(
  cmake make ninja-build pkg-config g++ git
  libeigen3-dev libgtest-dev libgmock-dev googletest libbenchmark-dev
  libcli11-dev libtomlplusplus-dev libgpiod-dev gpiod
  gnuplot-nox valgrind python3 python3-sgp4 python3-skyfield python3-numpy
  python3-can python3-canmatrix
  clang libclang-rt-14-dev clang-format clang-tidy
  can-utils iproute2 kmod procps rt-tests user-mode-linux bc
)
cross_pkgs=(
  g++-aarch64-linux-gnu g++-arm-linux-gnueabihf qemu-user
  libgpiod-dev:arm64 libgtest-dev:arm64 libgmock-dev:arm64
  libgpiod-dev:armhf libgtest-dev:armhf libgmock-dev:armhf
)
# qemu-system-arm: qemu-system-aarch64 (emulated flight computer, toolchain/vm);
# systemd: systemd-analyze verify of the bins-fw unit (tests/system/cross), and the
# systemd image's offline `systemctl --root enable` / `systemd-sysusers --root`
# (toolchain/vm/build-image.sh --systemd, which also uses depmod from kmod and
# qemu-aarch64 from qemu-user).
vm_pkgs=( qemu-system-arm cpio busybox-static python3 systemd )

pkgs=("${host_pkgs[@]}")
if [ "$want_cross" = 1 ]; then pkgs+=("${cross_pkgs[@]}"); fi
if [ "$want_vm" = 1 ]; then pkgs+=("${vm_pkgs[@]}"); fi

SUDO=; [ "$(id -u)" = 0 ] || SUDO=sudo

if [ "$want_cross" = 1 ]; then
  # Read whole, then matched: under pipefail, grep -q leaving early can fail
  # the producer with SIGPIPE and report a present architecture as missing.
  foreign=$(dpkg --print-foreign-architectures)
  for arch in arm64 armhf; do
    if ! grep -qx "$arch" <<<"$foreign"; then
      $SUDO dpkg --add-architecture "$arch"; need_update=1
    fi
  done
fi

missing=()
for p in "${pkgs[@]}"; do
  if [[ "$(dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null)" != *"install ok installed"* ]]; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ] && [ "${need_update:-0}" = 0 ]; then
  echo "setup.sh: all ${#pkgs[@]} packages present"
  exit 0
fi
echo "setup.sh: installing ${#missing[@]} package(s): ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup.sh: done"
