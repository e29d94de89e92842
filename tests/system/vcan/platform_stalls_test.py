#!/usr/bin/python3
"""Unit tests of the slip/overrun judge (platform_stalls.py) on synthetic
runs: an executive on a 40 ms grid (deadlines skipped after a slip, as
executive.cpp does) publishing 2 ms after each wake-up, and a 5 ms stall
probe that wakes late by as much as a guest stall covers its deadline.
The judge must pass a platform stall of any size and fail a delay of the
firmware's own, however busy the platform is otherwise."""
import os
import random
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import platform_stalls as ps  # noqa: E402

P = 0.04
T0 = 1_800_000_000.0
PUB = 0.002        # wake-up -> BinsStatus on the bus


def probe_text(stalls, t_end, interval=0.005, prio=51, noise=()):
    """cyclictest -i 5000 --spike=1000 output for guest stalls [(from, to)]
    (plus extra late wake-ups `noise` [(t, lateness)])."""
    spikes, d = [], T0
    for a, b in sorted(stalls):
        while d < a: d += interval
        if d <= b:
            spikes.append((b, b - d))
            while d <= b: d += interval          # missed deadlines are skipped
    spikes = sorted(spikes + list(noise))
    lines = ['T: 0 (  195) P:%d I:%d C:   %d Min:     96 Act:  300 Avg:  700 Max: %8d' %
             (prio, interval * 1e6, (t_end - T0) / interval, max((l for _, l in spikes), default=0) * 1e6)]
    lines += ['T: 0 Spike: %8d: TS: %12d' % (round(l * 1e6), round(w * 1e6)) for w, l in spikes]
    lines.append('spikes = %d' % len(spikes))
    return '\n'.join(lines) + '\n'


def fly(n=100, stalls=(), own=None, long_cycles=None, unlogged=()):
    """Ticks as the log shows them. A tick wakes at its deadline, or when a
    guest stall covering it ends, plus its own delay own[k] (s); a cycle in
    long_cycles[k] (s) runs that long before publishing; ticks in `unlogged`
    publish nothing (interface down)."""
    own, long_cycles = own or {}, long_cycles or {}
    ticks, deadline, free_at, slips, overruns = [], T0 + P, T0, 0, 0
    for k in range(n):
        wake = max(deadline, free_at)
        for a, b in stalls:
            if a <= wake <= b: wake = b
        wake += own.get(k, 0.0)
        late = wake - deadline
        missed = int(late // P) if late >= P else 0
        slips += missed
        cycle = long_cycles.get(k, PUB)
        t = wake + cycle
        if k not in unlogged:
            ticks.append({'t': t, 'status': {'StatusCounter': (k + 1) % 16},
                          'counters': {'Slips': slips, 'Overruns': overruns}})
        if cycle > P: overruns += 1
        free_at = t
        deadline += (1 + missed) * P
    return ticks


def verdicts(ticks, stalls, name='Slips', **kw):
    return ps.judge(ticks, ps.Probe(probe_text(stalls, ticks[-1]['t'] + 1, **kw)), name)


class SlipJudge(unittest.TestCase):
    def test_a_guest_stall_of_any_size_explains_the_slip_it_causes(self):
        for stall_ms in (45.0, 95.3, 190.0, 400.0):
            d = T0 + 31 * P
            stalls = [(d - 0.003, d - 0.003 + stall_ms / 1e3)]
            ev = verdicts(fly(stalls=stalls), stalls)
            self.assertTrue(ev, stall_ms)
            self.assertTrue(all(e.ok for e in ev), [str(e) for e in ev])

    def test_the_issue_case_995_ms_wake_up_beside_a_953_ms_stall(self):
        # bins-fw woke 99.8 ms late; the platform stalled 95.3 ms of it, the
        # firmware's wake path under load took the rest.
        d = T0 + 51 * P
        stalls = [(d - 0.0002, d + 0.0951)]
        ticks = fly(stalls=stalls, own={50: 0.0043})
        ev = verdicts(ticks, stalls)
        self.assertEqual(sum(e.n for e in ev), 2)
        self.assertTrue(all(e.ok for e in ev), [str(e) for e in ev])

    def test_a_firmware_delay_with_no_stall_beside_it_is_flagged(self):
        for delay_ms in (41.0, 60.0, 100.0):
            ev = verdicts(fly(own={40: delay_ms / 1e3}), [])
            self.assertEqual(len(ev), 1)
            self.assertFalse(ev[0].ok, str(ev[0]))
            self.assertGreater(ev[0].own_s, delay_ms / 1e3 - 0.003)

    def test_a_slip_longer_than_the_stall_beside_it_is_flagged(self):
        d = T0 + 41 * P
        stalls = [(d - 0.001, d + 0.020)]
        ev = verdicts(fly(stalls=stalls, own={40: 0.060}), stalls)
        self.assertEqual(len(ev), 1)
        self.assertFalse(ev[0].ok, str(ev[0]))
        self.assertAlmostEqual(ev[0].own_s, 0.060, delta=0.006)

    def test_a_firmware_delay_on_a_busy_platform_is_still_flagged(self):
        # Short stalls everywhere (a host slicing the guest): the judge credits
        # only the stalls inside the late window.
        rng = random.Random(5)
        stalls, t = [], T0
        while t < T0 + 6:
            t += rng.uniform(0.005, 0.030)
            stalls.append((t, t + rng.uniform(0.001, 0.008)))
        ticks = fly(n=150, stalls=stalls, own={60: 0.060, 120: 0.080})
        ev = verdicts(ticks, stalls)
        mine = [e for e in ev if not e.ok]
        self.assertEqual(len(mine), 2, [str(e) for e in ev])

    def test_a_slip_the_firmware_alone_would_not_have_had_is_the_platforms(self):
        # 25 ms of its own plus a 25 ms stall: without the stall no slip.
        d = T0 + 41 * P
        stalls = [(d - 0.001, d + 0.025)]
        ev = verdicts(fly(stalls=stalls, own={40: 0.025}), stalls)
        self.assertEqual(len(ev), 1)
        self.assertTrue(ev[0].ok, str(ev[0]))
        # 45 ms of its own beside a 10 ms stall: a slip of its own.
        stalls = [(d - 0.001, d + 0.010)]
        ev = verdicts(fly(stalls=stalls, own={40: 0.045}), stalls)
        self.assertEqual(len(ev), 1)
        self.assertFalse(ev[0].ok, str(ev[0]))

    def test_a_guest_running_in_slivers_is_a_stall(self):
        # The host gives the guest 0.3 ms every 9 ms for 300 ms (too little
        # for the firmware's wake path under UML): the probe catches a sliver
        # late, sleeps through the next ones, and is late again.
        d = T0 + 31 * P
        stalls = [(d - 0.002 + 0.009 * i, d - 0.002 + 0.009 * i + 0.0087) for i in range(34)]
        ticks = fly(stalls=[(d - 0.002, stalls[-1][1])])
        ev = verdicts(ticks, stalls)
        self.assertTrue(ev)
        self.assertTrue(all(e.ok for e in ev), [str(e) for e in ev])

    def test_a_slip_after_a_late_tick_is_judged_from_the_grid(self):
        # The tick before woke 30 ms late (a stall): the grid, not that tick's
        # publish time, says when this one was due.
        d = T0 + 21 * P
        stalls = [(d - 0.001, d + 0.030)]
        ev = verdicts(fly(stalls=stalls, own={21: 0.055}), stalls)
        self.assertEqual(len(ev), 1)
        self.assertFalse(ev[0].ok, str(ev[0]))

    def test_consecutive_slips_of_one_long_stall_are_both_explained(self):
        d = T0 + 11 * P
        stalls = [(d - 0.002, d + 0.190), (d + 0.230, d + 0.300)]
        ticks = fly(stalls=stalls)
        ev = verdicts(ticks, stalls)
        self.assertGreaterEqual(len(ev), 2)
        self.assertTrue(all(e.ok for e in ev), [str(e) for e in ev])

    def test_a_slip_before_the_first_logged_tick_is_judged_too(self):
        # The loop's first deadline missed behind a start-up stall: the first
        # tick in the log already counts the slip.
        stalls = [(T0 + P - 0.001, T0 + P + 0.070)]
        ticks = fly(stalls=stalls)
        self.assertEqual(ticks[0]['counters']['Slips'], 1)
        ev = verdicts(ticks, stalls)
        self.assertEqual(sum(e.n for e in ev), 1)
        self.assertTrue(all(e.ok for e in ev), [str(e) for e in ev])
        # The same slip with no stall beside it: the firmware's.
        ev = verdicts(fly(own={0: 0.070}), [])
        self.assertEqual(sum(e.n for e in ev), 1)
        self.assertFalse(ev[0].ok, str(ev[0]))

    def test_ticks_missing_from_the_log(self):
        d = T0 + 31 * P
        stalls = [(d - 0.001, d + 0.050)]
        gone = set(range(25, 45))
        ev = verdicts(fly(stalls=stalls, unlogged=gone), stalls)
        self.assertEqual(len(ev), 1)
        self.assertTrue(ev[0].ok and 'missing' in ev[0].how, str(ev[0]))
        ev = verdicts(fly(own={30: 0.050}, unlogged=gone), [])
        self.assertEqual(len(ev), 1)
        self.assertFalse(ev[0].ok, str(ev[0]))


class OverrunJudge(unittest.TestCase):
    def test_an_overrun_inside_a_stall_is_explained(self):
        d = T0 + 31 * P
        stalls = [(d + 0.001, d + 0.046)]
        ticks = fly(stalls=stalls, long_cycles={30: 0.047})
        ev = verdicts(ticks, stalls, 'Overruns')
        self.assertEqual(len(ev), 1)
        self.assertTrue(ev[0].ok, str(ev[0]))

    def test_a_long_cycle_of_the_firmware_is_flagged(self):
        ev = verdicts(fly(long_cycles={30: 0.045}), [], 'Overruns')
        self.assertEqual(len(ev), 1)
        self.assertFalse(ev[0].ok, str(ev[0]))


class Premise(unittest.TestCase):
    def test_the_probe_must_be_above_the_firmware_and_complete(self):
        good = ps.Probe(probe_text([(T0 + 1, T0 + 1.05)], T0 + 5))
        self.assertTrue(all(ok for ok, _ in ps.premise(good, '', 50)))
        low = ps.Probe(probe_text([], T0 + 5, prio=50))
        self.assertFalse(ps.premise(low, '', 50)[1][0])
        refused = 'bins-fw: warning: SCHED_FIFO priority 50 not permitted (EPERM); normal scheduling\n'
        self.assertFalse(ps.premise(good, refused, 50)[0][0])
        self.assertFalse(ps.premise(good, '', 0)[0][0])
        cut = ps.Probe(probe_text([(T0 + 1, T0 + 1.05)], T0 + 5).replace('spikes = 1', 'spikes = 7'))
        self.assertFalse(ps.premise(cut, '', 50)[2][0])
        self.assertFalse(all(ok for ok, _ in ps.premise(None, '', 50)))

    def test_the_probe_must_have_measured_over_every_tick(self):
        ticks = [{'t': t} for t in (T0 + 1.0, T0 + 4.0)]
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, 'probe.txt')
            with open(path, 'w') as f:
                f.write(probe_text([], T0 + 5))
            cases = (('start %f\nstop %f\n' % (T0 + 0.5, T0 + 5), True, 'before the first'),
                     ('start %f\nstop %f\n' % (T0 + 2.0, T0 + 5), False, 'before the first'),  # began measuring late
                     ('nostart %f\nstop %f\n' % (T0 + 30, T0 + 31), False, 'never started measuring'),
                     ('stop %f\n' % (T0 + 5), False, 'without start'),
                     (None, False, 'no span recorded'))
            for span, ok, text in cases:
                if span is None:
                    os.remove(path + '.span')
                else:
                    with open(path + '.span', 'w') as f:
                        f.write(span)
                got_ok, what = ps.premise(ps.read_probe(path), '', 50, ticks)[0]
                self.assertEqual(got_ok, ok, what)
                self.assertIn(text, what)

    def test_coverage(self):
        p = ps.Probe(probe_text([(T0 + 1.0, T0 + 1.1), (T0 + 1.3, T0 + 1.31)], T0 + 5))
        self.assertAlmostEqual(p.covered(T0, T0 + 5), 0.1 + 0.01, delta=0.0051 * 2)
        self.assertAlmostEqual(p.covered(T0 + 1.05, T0 + 1.2), 0.05, delta=1e-6)
        self.assertEqual(p.covered(T0 + 2, T0 + 3), 0.0)
        self.assertAlmostEqual(p.longest_near(T0 + 1.2), 0.1, delta=0.006)


if __name__ == '__main__':
    unittest.main()
