#!/bin/bash
# Boot the emulated ARM64 flight computer (qemu-system-aarch64 -M virt, TCG)
# and run the image's scripted session. No tty or stdin needed (CI).
#   usage: run-vm.sh IMAGE_DIR OUT_DIR [SESSION]      SESSION: smoke (default) | hil | systemd
# IMAGE_DIR/cmdline, when present (build-image.sh --systemd), replaces the
# busybox image's kernel arguments.
# env: BINS_VM_TIMEOUT_S (default 150), BINS_VM_APPEND (extra kernel args),
#      BINS_VM_NICE (default -20; 0 for none): QEMU's niceness where the caller
#      may raise priority (root, CI). The emulated CPU is what the bench's
#      cadence checks measure, so host work beside it (the suite's soak, or
#      builds) must not preempt it. The bench's p99 tick period against
#      its limit (40 ms + the in-guest floor's p99 + 5 ms): beside two
#      busy-loop cores nice 0 45.3 of 46.3 ms, nice -10 41.2 of 45.3; beside a
#      clang -j2 build nice -10 45.0 of 47.4, nice -20 43.4 of 46.9; in a
#      suite run at nice -10 49.2 of 50.1. Unprivileged: the caller's.
# Exits 0 only when the session printed BINS-VM-DONE fails=0 and no FAIL:
# line, within the timeout. Files the session exports land in OUT_DIR;
# OUT_DIR/console.log holds the timestamped console.
set -uo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
I=$(cd "${1:?image dir}" && pwd); O=${2:?out dir}; SESSION=${3:-smoke}
mkdir -p "$O"; O=$(cd "$O" && pwd)
TMO=${BINS_VM_TIMEOUT_S:-150}
MON=$O/monitor.sock; LOG=$O/console.log
rm -f "$MON" "$LOG"
INITRD=$I/initramfs.cpio.gz; [ -e "$INITRD" ] || INITRD=$I/initramfs.cpio
for f in "$I/Image" "$INITRD"; do [ -e "$f" ] || { echo "run-vm.sh: $f missing (build-image.sh first)"; exit 2; }; done
command -v qemu-system-aarch64 >/dev/null || { echo "run-vm.sh: qemu-system-aarch64 not installed (toolchain/setup.sh --all)"; exit 2; }

APPEND="console=ttyAMA0 rdinit=/init quiet loglevel=4"
if [ -e "$I/cmdline" ]; then APPEND=$(cat "$I/cmdline"); fi
NICE=${BINS_VM_NICE:--20}; PRIO=()
if [ "$NICE" != 0 ]; then
  want=$(( $(nice) + NICE )); want=$(( want < -20 ? -20 : want > 19 ? 19 : want ))
  if [ "$(nice -n "$NICE" nice 2>/dev/null)" = "$want" ]; then PRIO=(nice -n "$NICE")
  else echo "HOST: nice $NICE not permitted: QEMU at the caller's priority" | tee -a "$LOG"; fi
fi
[ ${#PRIO[@]} = 0 ] || echo "HOST: QEMU at nice $NICE" | tee -a "$LOG"
t0=$EPOCHREALTIME
# Two kvaser_pci (sja1000) controllers on one QEMU CAN bus: can0 <-> can1.
# -nic none: virt's default NIC wants a ROM we do not have.
"${PRIO[@]}" timeout --kill-after=5 "$TMO" qemu-system-aarch64 -M virt -cpu cortex-a57 -smp 1 -m 512M \
  -nographic -no-reboot -nic none -monitor "unix:$MON,server,nowait" \
  -object can-bus,id=canbus0 \
  -device kvaser_pci,canbus=canbus0 -device kvaser_pci,canbus=canbus0 \
  -kernel "$I/Image" -initrd "$INITRD" \
  -append "$APPEND bins.session=$SESSION ${BINS_VM_APPEND:-}" \
  </dev/null 2>&1 |
{
  file=""
  while IFS= read -r line; do
    line=${line%$'\r'}
    d=$(( ${EPOCHREALTIME/./} - ${t0/./} ))
    printf '[%3d.%03d] %s\n' $((d/1000000)) $((d%1000000/1000)) "$line" >> "$LOG"
    case $line in
      BINS-FILE-BEGIN\ *) file=${line#BINS-FILE-BEGIN }; : > "$O/$file.b64"; continue ;;
      BINS-FILE-END\ *) base64 -d "$O/$file.b64" > "$O/$file" 2>/dev/null || echo "HOST: bad export $file" >> "$LOG"
                        rm -f "$O/$file.b64"; file=""; continue ;;
    esac
    if [ -n "$file" ]; then echo "$line" >> "$O/$file.b64"; continue; fi
    printf '[%3d.%03d] %s\n' $((d/1000000)) $((d%1000000/1000)) "$line"
    if [ "$line" = BINS-VM-POWERDOWN ]; then
      /usr/bin/python3 "$HERE/monsend.py" "$MON" system_powerdown \
        && echo "HOST: system_powerdown sent" | tee -a "$LOG" || echo "HOST: FAIL: monitor" | tee -a "$LOG"
    fi
  done
}
rc=${PIPESTATUS[0]}
d=$(( ${EPOCHREALTIME/./} - ${t0/./} ))
printf 'HOST: qemu rc=%s vm_wall_s=%d.%03d\n' "$rc" $((d/1000000)) $((d%1000000/1000)) | tee -a "$LOG"
if [ "$rc" = 124 ] || [ "$rc" = 137 ]; then echo "HOST: FAIL: timeout after ${TMO}s" | tee -a "$LOG"; exit 1; fi
sed -n 's/^\[[ 0-9.]*\] BINS-METRIC //p' "$LOG" > "$O/metrics.txt"
nf=$(grep -c 'FAIL:' "$LOG")
if ! grep -q 'BINS-VM-DONE fails=0 ' "$LOG" || [ "$nf" != 0 ]; then
  echo "HOST: FAIL: session did not pass ($nf FAIL lines)"; grep 'FAIL:' "$LOG" | head -20; exit 1
fi
echo "HOST: PASS ($(grep -c '] OK:' "$LOG") checks)"
