#!/bin/bash
# Build the emulated flight computer's initramfs from the project's aarch64
# build (cmake --install staging tree), the fetched arm64 tools and busybox.
#   usage: build-image.sh AARCH64_BUILD_DIR CACHE_DIR OUT_DIR
# Produces OUT_DIR/initramfs.cpio.gz (and OUT_DIR/sizes.txt).
set -euo pipefail
B=$(cd "${1:?build dir}" && pwd); C=$(cd "${2:?cache dir}" && pwd); O=${3:?out dir}
HERE=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$O"; O=$(cd "$O" && pwd)
S=$C/stage KV=$(cat "$C/kernel/version") K=$C/kernel/modules/kernel
R=$O/rootfs P=$O/stage
t0=$(date +%s.%N)

rm -rf "$P" "$R"
DESTDIR=$P cmake --install "$B" >/dev/null
mkdir -p $R/{bin,sbin,usr/bin,usr/sbin,lib/aarch64-linux-gnu,lib/modules,proc,sys,dev,tmp,run,etc,var/run,root}
cp "$S/bin/busybox" "$R/bin/busybox"
for b in gpiodetect gpioinfo gpioset gpioget gpiomon gpiofind candump cansend cangen cansniffer; do
  cp "$S/usr/bin/$b" "$R/usr/bin/"
done
cp "$S/bin/ip" "$R/usr/sbin/ip"   # iproute2: busybox ip cannot do 'type can bitrate'
# The project's staged tree (programs, config, DBC, unit) as the image's root.
cp -a "$P/usr/." "$R/usr/"
if [ -d "$P/etc" ]; then cp -a "$P/etc/." "$R/etc/"; fi
cp "$HERE/init.sh" "$R/init"; chmod +x "$R/init"
mkdir -p "$R/etc/bins/vm"; cp "$HERE"/session-*.sh "$R/etc/bins/vm/"
if [ -d "$HERE/etc" ]; then cp -a "$HERE/etc/." "$R/etc/bins/vm/"; fi
echo "root:x:0:0:root:/root:/bin/sh" > "$R/etc/passwd"
echo "bins:x:999:999:bins:/nonexistent:/bin/false" >> "$R/etc/passwd"
printf 'root:x:0:\nbins:x:999:\ngpio:x:998:bins\n' > "$R/etc/group"

# Shared libraries: resolve DT_NEEDED recursively against the fetched arm64 libs.
is_elf() { [ -f "$1" ] && [ "$(head -c4 "$1" | od -An -c | tr -d ' ')" = '177ELF' ]; }
declare -A seen
needed() { aarch64-linux-gnu-readelf -d "$1" 2>/dev/null | sed -n 's/.*Shared library: \[\(.*\)\]/\1/p'; }
add_libs() {
  local f=$1 l p
  for l in $(needed "$f"); do
    [[ -n ${seen[$l]:-} ]] && continue; seen[$l]=1
    for p in "$S/lib/aarch64-linux-gnu" "$S/usr/lib/aarch64-linux-gnu"; do
      if [[ -e $p/$l ]]; then cp -L "$p/$l" "$R/lib/aarch64-linux-gnu/$l"; add_libs "$p/$l"; break; fi
    done
    [[ -e $R/lib/aarch64-linux-gnu/$l ]] || { echo "build-image.sh: missing $l (needed by $f)" >&2; exit 1; }
  done
}
for f in "$R"/usr/bin/* "$R/usr/sbin/ip"; do
  if is_elf "$f"; then add_libs "$f"; fi
done
cp -L "$S/lib/aarch64-linux-gnu/ld-linux-aarch64.so.1" "$R/lib/ld-linux-aarch64.so.1"
for m in drivers/net/can/dev/can-dev net/can/can net/can/can-raw drivers/net/can/vcan \
         drivers/net/can/sja1000/sja1000 drivers/net/can/sja1000/kvaser_pci; do
  cp "$K/$m.ko" "$R/lib/modules/"
done
for f in "$R"/usr/bin/* "$R/usr/sbin/ip" "$R"/lib/aarch64-linux-gnu/*; do
  if is_elf "$f"; then aarch64-linux-gnu-strip "$f"; fi
done
(cd "$R" && find . | cpio -o -H newc --quiet) | gzip -4 > "$O/initramfs.cpio.gz"
cp "$C/kernel/Image" "$O/Image"

{
  echo "kernel $KV"
  if [ -e "$P/usr/bin/bins-fw" ]; then echo "bins-fw_stripped_bytes $(stat -c %s "$R/usr/bin/bins-fw")"; fi
  echo "rootfs_bytes $(du -sb "$R" | cut -f1)"
  echo "initramfs_bytes $(stat -c %s "$O/initramfs.cpio.gz")"
  echo "image_build_s $(echo "$(date +%s.%N) $t0" | awk '{printf "%.1f", $1-$2}')"
} | tee "$O/sizes.txt"
