# Platform checks of the emulated flight computer (sourced by /init):
# CAN drivers and a frame each way can0 <-> can1, vcan, PL061 GPIO output
# held + read back, the lift-off discrete (line 3) from the host, and the
# platform's own 25 Hz clock_nanosleep lateness (the timing floor).
step "CAN modules"
for m in can-dev can can-raw vcan sja1000 kvaser_pci; do chk insmod /lib/modules/$m.ko; done

step "vcan0"
chk ip link add dev vcan0 type vcan
chk ip link set vcan0 up

step "kvaser_pci can0 <-> can1 on one QEMU can-bus, 500 kbit/s"
chk test -e /sys/class/net/can0 -a -e /sys/class/net/can1
for i in can0 can1; do chk ip link set $i type can bitrate 500000; chk ip link set $i up; done
can_xfer() {  # from to id#data pattern
  candump -n 1 -T 3000 "$2" > /tmp/xfer.log & p=$!
  sleep 0.3; cansend "$1" "$3"; wait $p
  grep -q "$4" /tmp/xfer.log
}
chk can_xfer can0 can1 1AB#0102030405060708 '01 02 03 04 05 06 07 08'
chk can_xfer can1 can0 0CD#A1B2C3 'A1 B2 C3'
ip -details link show can0 | grep -o 'bitrate [0-9]*' | head -1

step "PL061 GPIO (libgpiod)"
chk sh -c 'gpiodetect | grep -q "gpiochip0 \[9030000.pl061\] (8 lines)"'
gpio_hold_check() {  # offset value
  gpioset --mode=signal gpiochip0 "$1=$2" & p=$!
  n=0; until [ "$(gpio_consumer gpiochip0 "$1")" = gpioset ] || [ $n -ge 50 ]; do sleep 0.1; n=$((n+1)); done
  l=$(gpio_level gpiochip0 "$1"); c=$(gpio_consumer gpiochip0 "$1")
  kill $p; wait $p 2>/dev/null
  echo "line $1 set $2: level=$l consumer=$c"
  want=lo; [ "$2" = 1 ] && want=hi
  [ "$c" = gpioset ] && [ "$l" = $want ]
}
chk gpio_hold_check 5 1
chk gpio_hold_check 5 0
chk gpio_hold_check 0 1

step "lift-off discrete: PL061 line 3 edge from the host (system_powerdown)"
powerkey_check() {
  timeout 20 gpiomon --num-events=2 gpiochip0 3 > /tmp/pk.log & p=$!
  # only ask once gpiomon holds the line, or the edge is lost
  n=0; until [ "$(gpio_consumer gpiochip0 3)" = gpiomon ] || [ $n -ge 100 ]; do sleep 0.1; n=$((n+1)); done
  request_powerkey; wait $p; cat /tmp/pk.log
  grep -q RISING /tmp/pk.log && grep -q FALLING /tmp/pk.log
}
chk powerkey_check

step "platform timing floor: 25 Hz clock_nanosleep lateness"
bins-bench jitter -n ${BINS_VM_JITTER_N:-250} | tee /tmp/jitter.txt
chk grep -q '^JITTER SCHED_OTHER' /tmp/jitter.txt
metric platform_jitter "$(cat /tmp/jitter.txt)"
