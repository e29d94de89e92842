#!/bin/busybox sh
# /init of the emulated flight computer: busybox, the project's staged tree,
# can-utils, gpiod tools. Runs the scripted session chosen on the kernel
# command line (bins.session=smoke|hil) and prints one OK:/FAIL: line per
# check and a final BINS-VM-DONE line; the host (run-vm.sh) judges by those.
/bin/busybox --install -s /bin
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
# Debian's busybox sh runs its own applets ahead of PATH: force iproute2's ip.
ip() { /usr/sbin/ip "$@"; }
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
mount -t debugfs none /sys/kernel/debug
mount -t tmpfs tmp /tmp
uptime_s() { cut -d' ' -f1 /proc/uptime; }
echo "BINS-VM-BOOT uptime=$(uptime_s)"
t0=$(uptime_s)
fail=0
step() { echo "== $* (t=$(uptime_s))"; }
chk() { if "$@"; then echo "OK: $*"; else echo "FAIL: $*"; fail=$((fail+1)); fi; }
# Report a figure to the host: BINS-METRIC name value
metric() { echo "BINS-METRIC $1 $2"; }
# Send a file to the host over the console (base64 between markers).
export_file() { echo "BINS-FILE-BEGIN $1"; base64 "$2"; echo "BINS-FILE-END $1"; }
# Ask the host for a lift-off discrete pulse (QEMU system_powerdown -> PL061 line 3).
request_powerkey() { echo "BINS-VM-POWERDOWN"; }
# Level of an output line as the chip holds it (debugfs), from outside the
# process holding it: prints "hi" or "lo" (empty when not requested).
gpio_level() {  # chip offset
  awk -v chip="$1" -v off="$2" '
    $1 == chip":" { inside = 1; split($3, r, "-"); base = r[1]; next }
    /^gpiochip/ { inside = 0 }
    inside && $1 == "gpio-" base + off { for (i = 2; i <= NF; i++) if ($i == "hi" || $i == "lo") print $i }
  ' /sys/kernel/debug/gpio
}
gpio_consumer() {  # chip offset -> consumer name as gpioinfo shows it
  gpioinfo "$1" | awk -v off="$2" '$1 == "line" && $2 == off":" { print $4 }' | tr -d '"'
}

session=$(sed -n 's/.*bins\.session=\([a-z]*\).*/\1/p' /proc/cmdline)
. /etc/bins/vm/session-base.sh
if [ "$session" = hil ]; then . /etc/bins/vm/session-hil.sh; fi
echo "BINS-VM-DONE fails=$fail session=${session:-smoke} session_s=$(echo "$(uptime_s) $t0" | awk '{print $1-$2}') uptime=$(uptime_s)"
poweroff -f
