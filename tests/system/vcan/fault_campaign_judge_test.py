#!/usr/bin/python3
"""Unit tests of the fault campaign's platform allowances (fault_campaign.py)
on synthetic evidence: a sensor on a 40 ms grid with an 8-bit sequence in
byte 6, the firmware's ticks 10 ms after each sample, and the stall probe of
platform_stalls_test.py. A tick starved by a guest stall (its sample late, in
sequence) is the platform's; one starved by an injected silence, or with no
stall beside it, is not. An interface row's samples lost are those missing on
the bus."""
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fault_campaign as fc  # noqa: E402
import platform_stalls as ps  # noqa: E402
from platform_stalls_test import T0, probe_text  # noqa: E402

P = 0.04


def frame(seq):
    return bytes([0, 0, 0, 0, 0, 0, seq % 256, 0])


def sensor(n, stall=None, skip=()):
    """Gyro frames (t, data): sample k due at T0 + k P, sequence k. A guest
    stall (a, b) holds every sample due in it until b (then a burst, in
    order); samples in `skip` are never sent (an injected silence)."""
    out = []
    for k in range(n):
        if k in skip: continue
        t = T0 + k * P
        if stall and stall[0] <= t <= stall[1]:
            t = stall[1] + 0.001 * (1 + sum(1 for f in out if f[0] > stall[1]))
        out.append((t, frame(k)))
    return out


def ticks_of(n, stall=None):
    """Ticks due 10 ms after each sample slot. In a guest stall (a, b) the
    firmware (above the sensor) publishes the first one due in it just
    before b, before the held samples; the others are skipped (slips)."""
    out, held = [], False
    for k in range(n):
        t = T0 + k * P + 0.010
        if stall and stall[0] <= t <= stall[1]:
            if not held: out.append({'t': stall[1] - 0.001})
            held = True
            continue
        out.append({'t': t})
    return out


def stalled(a, b, t_end):
    return ps.Probe(probe_text([(a, b)], t_end))


S = (T0 + 10 * P - 0.005, T0 + 10 * P + 0.115)   # a 120 ms guest stall from sample 10's slot


class LateSample(unittest.TestCase):
    def test_tick_starved_by_a_guest_stall_with_its_sample_late_in_sequence_is_the_platforms(self):
        ticks = ticks_of(40, S)
        self.assertTrue(fc.late_sample(ticks, sensor(40, S), 10, stalled(*S, T0 + 40 * P)))
        self.assertEqual(ticks[10]['t'], S[1] - 0.001)  # the tick the stall starved

    def test_no_stall_beside_it_is_not(self):
        no_probe = ps.Probe(probe_text([], T0 + 40 * P))
        self.assertFalse(fc.late_sample(ticks_of(40, S), sensor(40, S), 10, no_probe))

    def test_a_stall_during_an_injected_silence_is_not(self):
        # Samples 10-14 never sent: the next frame skips sequence numbers.
        self.assertFalse(fc.late_sample(ticks_of(40, S), sensor(40, S, skip=range(10, 15)), 10,
                                        stalled(*S, T0 + 40 * P)))

    def test_a_tick_with_its_sample_is_not(self):
        self.assertFalse(fc.late_sample(ticks_of(40), sensor(40), 10, stalled(*S, T0 + 40 * P)))

    def test_sequence_wrap_is_in_sequence(self):
        w = (T0 + 256 * P - 0.005, T0 + 256 * P + 0.115)
        self.assertTrue(fc.late_sample(ticks_of(270, w), sensor(270, w), 256, stalled(*w, T0 + 270 * P)))


class MissingOnBus(unittest.TestCase):
    def test_the_longest_gap_in_samples(self):
        gyro = sensor(100, skip=range(40, 55))
        self.assertEqual(fc.missing_on_bus(gyro, T0, T0 + 100 * P, P), 15)

    def test_none_missing(self):
        self.assertEqual(fc.missing_on_bus(sensor(100), T0, T0 + 100 * P, P), 0)

    def test_only_inside_the_window(self):
        gyro = sensor(100, skip=range(10, 30))
        self.assertEqual(fc.missing_on_bus(gyro, T0 + 40 * P, T0 + 100 * P, P), 0)


if __name__ == '__main__':
    unittest.main()
