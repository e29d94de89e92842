#!/usr/bin/env bash
# The test command: set up everything (Debian 12, root; idempotent), build the
# host tree and run the whole ctest suite (unit, vcan in User-Mode Linux, hil
# in the emulated ARM64 flight computer, cross builds under qemu-user, ...).
# Usage: bash toolchain/run-tests.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash toolchain/setup.sh --all
cmake --preset host >/dev/null
cmake --build --preset host -j"$(nproc)"
ctest --preset host
