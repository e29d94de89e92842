#!/bin/bash
# Fetch the emulated flight computer's arm64 parts from the Debian archive
# (apt-get download only; nothing is installed) and extract only what the
# image needs, into a cache directory. Idempotent: a stamp holding the exact
# package versions skips everything when nothing changed.
#   usage: fetch.sh CACHE_DIR
# Needs: apt lists with the arm64 architecture (toolchain/setup.sh --cross).
set -euo pipefail
C=${1:?usage: fetch.sh CACHE_DIR}
mkdir -p "$C"; C=$(cd "$C" && pwd)

# The kernel: whatever linux-image-arm64 currently points at.
KPKG=$(apt-cache depends linux-image-arm64:arm64 2>/dev/null | sed -n 's/.*Depends: \(linux-image-[0-9][^:]*\).*/\1/p' | head -1)
[ -n "$KPKG" ] || { echo "fetch.sh: cannot resolve linux-image-arm64:arm64 (apt lists without arm64? run toolchain/setup.sh --cross)" >&2; exit 1; }
KV=${KPKG#linux-image-}
PKGS=(libc6 libgcc-s1 libstdc++6 libgpiod2 gpiod can-utils iproute2
      libbpf1 libbsd0 libmd0 libcap2 libelf1 zlib1g libmnl0 busybox-static "$KPKG")
# Exact candidate versions: the stamp changes when the archive moves on.
want=$(apt-cache policy "${PKGS[@]/%/:arm64}" | awk '/^[^ ].*:arm64:$/ {p=$1; sub(/:arm64:$/, "", p)} /^  Candidate:/ {print p "=" $2}')
[ "$(wc -l <<<"$want")" = ${#PKGS[@]} ] || { echo "fetch.sh: some packages are not in the apt lists:"; echo "$want"; exit 1; }
if grep -q '=(none)$\|=$' <<<"$want"; then echo "fetch.sh: not in the apt lists:"; grep '=(none)$\|=$' <<<"$want"; exit 1; fi
if [ -f "$C/stamp" ] && [ "$(cat "$C/stamp")" = "$want" ] && [ -e "$C/kernel/Image" ]; then
  echo "fetch.sh: cache up to date ($C, kernel $KV)"; exit 0
fi

mkdir -p "$C/debs"; cd "$C/debs"
need=()
while IFS== read -r p v; do
  f=$(ls "${p}_"*"_arm64.deb" 2>/dev/null | grep -F "_${v//:/%3a}_" || true)
  [ -n "$f" ] || need+=("$p:arm64=$v")
done <<<"$want"
if [ ${#need[@]} -gt 0 ]; then
  echo "fetch.sh: apt-get download ${#need[@]} package(s)"
  apt-get download -q "${need[@]}" 2>&1 | grep -v -e '^Get:' -e 'unsandboxed' || true
fi
for p in "${PKGS[@]}"; do ls "${p}_"*_arm64.deb >/dev/null 2>&1 || { echo "fetch.sh: download of $p failed" >&2; exit 1; }; done

cd "$C"; rm -rf stage kernel; mkdir -p stage kernel
for d in debs/*.deb; do
  case $d in
    debs/linux-image-*)
      # Only the Image and the CAN modules (the package is ~350 MB unpacked).
      dpkg-deb --fsys-tarfile "$d" | tar -x -C kernel --wildcards "./boot/vmlinuz-$KV" \
        './lib/modules/*/kernel/net/can/*' './lib/modules/*/kernel/drivers/net/can/*'
      mv "kernel/boot/vmlinuz-$KV" kernel/Image; rmdir kernel/boot
      mv kernel/lib/modules/* kernel/modules; rm -rf kernel/lib ;;
    *) dpkg-deb -x "$d" stage ;;
  esac
done
echo "$KV" > kernel/version
echo "$want" > stamp
echo "fetch.sh: cache ready ($C, kernel $KV, $(du -sh debs | cut -f1) of .debs)"
