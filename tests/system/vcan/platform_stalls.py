"""Slips and overruns judged against the platform's own stalls (e2e, fault
campaign, soak, latency's control run).

The reference is a probe that sees every stall the firmware can suffer from
outside and none of the firmware's own time: cyclictest at SCHED_FIFO one
priority above bins-fw (which runs SCHED_FIFO in these tests, as in flight),
waking every 5 ms over the firmware's whole run (platform_probe.sh). In a UML
guest on a shared host everything in the guest stops when the host does not
run it, and the kernel is not preemptible (a fork, a hostfs write); the
probe then wakes late by as much, so a wake-up l late at time w says: nothing
ran in [w - l, w]. It preempts bins-fw, so the firmware's own time (a busy
loop, a slower cycle) never delays it. Lower-priority work in the guest
(sensor sim, candump, shells) delays neither, except through the kernel,
which the probe sees. (The guest's own accounting cannot do this: UML's
/proc/stat has no steal time, and a stalled guest counts the stall as the
running task's. Nor can a reference at bins-fw's own priority: FIFO does not
preempt at equal priority, so a busy firmware would delay it and explain
itself. And with bins-fw at normal priority the sensor sim and candump delay
it where a SCHED_FIFO probe sees nothing: 21 of 23 slips unexplained in one
such run on a loaded host.)

A slip of tick j (a wake-up >= one period late) shows in the candump log as
its estimate published late: expected at T = the earliest of t[k] + P *
(deadlines from k to j) over the last LOOKBACK ticks k that did not slip
(the grid of absolute deadlines, taken from the tick that waited least),
published at t[j]. The part of [T, t[j]] the probe saw stalled is the
platform's, the rest the firmware's own. The slip is the platform's when the
firmware's own part is under SLIP_ALLOW_S, a period less the estimate's
error: on its own the firmware would not have slipped. So a stall of any
size explains the slip it causes (the issue's case: a 99.8 ms wake-up beside
a 95.3 ms stall), and a slip with no stall beside it, or a 60 ms firmware
delay beside a 20 ms stall, does not. An overrun of tick j-1 (cycle > P,
counted in tick j's BinsCounters) is the platform's when the probe saw more
than P - OTHER_ALLOW_S of stall in [t[j-2], t[j]] (the cycle's length is not
in the log); so is a slip whose ticks are missing from the log (interface
down: StatusCounter jumps) when the stall over the gap exceeds n * P -
OTHER_ALLOW_S.
"""
import bisect
import re

PERIOD_S = 0.04
SLIP_ALLOW_S = 0.035     # firmware-own lateness of a platform slip: < P, less 5 ms of estimate error
OTHER_ALLOW_S = 0.020    # overruns and slips across missing ticks: >= half a period of stall beside them
LOOKBACK = 8             # non-slipped ticks the expected publish time is taken from
NEAR_S = 0.5             # longest_near(): a platform stall this close to an event


class Probe:
    """cyclictest --spike output: wake-ups later than the trigger, as stall intervals."""

    def __init__(self, text):
        self.spikes = sorted((int(m[2]) * 1e-6, int(m[1]) * 1e-6)
                             for m in re.finditer(r'Spike:\s*(\d+):\s*TS:\s*(\d+)', text))
        m = re.search(r'T:\s*0\s*\(\s*\d+\)\s*P:\s*(\d+)\s*I:\s*(\d+)\s*C:\s*(\d+).*?Max:\s*(\d+)', text)
        self.summary = ' '.join(m[0].split()) if m else ''
        self.prio, self.interval_s, self.loops, self.max_s = (
            (int(m[1]), int(m[2]) * 1e-6, int(m[3]), int(m[4]) * 1e-6) if m else (None, None, 0, None))
        m = re.search(r'^spikes = (\d+)', text, re.M)
        self.recorded = int(m[1]) if m else None
        self.stalls = merge(stall_intervals(self.spikes, self.interval_s or 0.0))
        self._ends = [b for _, b in self.stalls]
        self.span = None                          # (start, stop) it measured, s
        self.span_error = 'no span recorded'
        self.start_delay_s = None                 # launch to measuring, s

    def covered(self, a, b):
        """Seconds of [a, b] inside a stall interval."""
        s = 0.0
        for i in range(bisect.bisect_right(self._ends, a), len(self.stalls)):
            x, y = self.stalls[i]
            if x >= b: break
            s += min(y, b) - max(x, a)
        return max(s, 0.0)

    def longest_near(self, t, within_s=NEAR_S):
        """Longest stall interval overlapping [t - within_s, t + within_s], s."""
        return max((min(y, t + within_s) - max(x, t - within_s) for x, y in self.stalls
                    if y > t - within_s and x < t + within_s), default=0.0)


def read_probe(path):
    """The probe's output and, from PATH.span (platform_probe.sh), when it ran."""
    try:
        p = Probe(open(path).read())
    except FileNotFoundError:
        return None
    try:
        span = {k: float(v) for k, v in (l.split() for l in open(path + '.span') if l.strip())}
    except FileNotFoundError:
        return p                                  # span_error: 'no span recorded'
    except ValueError:
        span = {}
    if 'start' in span and 'stop' in span:
        p.span = (span['start'], span['stop'])
        p.start_delay_s = span['start'] - span['launch'] if 'launch' in span else None
    else:
        p.span_error = ('the probe never started measuring (PROBE_START_S)' if 'nostart' in span
                        else 'span file without start and stop')
    return p


def stall_intervals(spikes, interval_s):
    """[(from, to)] the guest was stalled, one per late wake-up (w, l): nothing
    ran from its deadline w - l to w. Within a burst (the previous wake-up was
    late too and no deadline came between them) the probe was asleep from that
    wake-up to this deadline on a platform that was stalling, so the stall is
    taken from the previous wake-up: a host that lets the guest run only in
    slivers otherwise looks stalled only at the probe's deadlines."""
    out, prev_w = [], None
    for w, l in spikes:
        d = w - l
        # Alone, the stall began somewhere in the probe's sleep before its
        # deadline d (it cannot tell when): up to one interval unseen, taken.
        a = prev_w if prev_w is not None and prev_w >= d - interval_s else d - interval_s
        out.append((min(a, d), w))
        prev_w = w
    return out


def merge(intervals):
    out = []
    for a, b in sorted(intervals):
        if out and a <= out[-1][1]:
            out[-1] = (out[-1][0], max(out[-1][1], b))
        else:
            out.append((a, b))
    return out


class Event:
    def __init__(self, kind, t, n, late_s, covered_s, how, allow_s):
        self.kind, self.t, self.n, self.how = kind, t, n, how
        self.late_s, self.covered_s, self.allow_s = late_s, covered_s, allow_s
        self.own_s = late_s - covered_s          # the firmware's own part
        self.ok = self.own_s < allow_s

    def __str__(self):
        return '%s +%d at %.3f: %.1f ms late, %.1f ms platform stall, %.1f ms own (%s; allowed < %.0f)%s' % (
            self.kind, self.n, self.t, self.late_s * 1e3, self.covered_s * 1e3, self.own_s * 1e3, self.how,
            self.allow_s * 1e3, '' if self.ok else ' UNEXPLAINED')


def _rise(ticks, j, name):
    return int(ticks[j]['counters'][name]) - int(ticks[j - 1]['counters'][name]) if j > 0 else 0


def _consecutive(ticks, j):
    """True when no tick is missing from the log between ticks j-1 and j."""
    return j > 0 and (int(ticks[j]['status']['StatusCounter']) - int(ticks[j - 1]['status']['StatusCounter'])) % 16 == 1


def expected_publish(ticks, j, period_s=PERIOD_S, k_max=LOOKBACK):
    """When tick j's estimate would have been published had it woken on
    time: the earliest of t[k] + P * (deadlines between k and j) over the last
    k_max ticks k that did not slip themselves, logged without a gap up to j
    (the earliest: the one that waited least after its own deadline). None
    when there is no such tick (start, or ticks missing from the log)."""
    best, advance = None, 0
    for k in range(j - 1, max(-1, j - 1 - 4 * k_max), -1):
        if not _consecutive(ticks, k + 1): break
        skipped = _rise(ticks, k, 'Slips') if k > 0 and _consecutive(ticks, k) else 0
        advance += 1 + skipped
        if skipped == 0 and k > 0:
            T = ticks[k]['t'] + period_s * advance
            best = T if best is None else min(best, T)
            k_max -= 1
            if k_max == 0: break
    return best


def expected_publish_first(ticks, n, period_s=PERIOD_S, k_max=LOOKBACK):
    """The log's first tick carries n slips from before it (the loop's first
    deadlines, missed behind a stall at start-up): when it would have been
    published had it not slipped. Its slot on the grid of the ticks after it
    (the earliest of t[k] - P * k over the next k_max ticks logged without a
    gap or a slip), less the n skipped periods. None without such ticks."""
    best = None
    for k in range(1, min(len(ticks), k_max + 1)):
        if not _consecutive(ticks, k) or _rise(ticks, k, 'Slips'): break
        T = ticks[k]['t'] - period_s * k
        best = T if best is None else min(best, T)
    return None if best is None else best - n * period_s


def judge(ticks, probe, name, period_s=PERIOD_S):
    """Events of BinsCounters `name` ('Slips' or 'Overruns'), each judged.
    ticks: [{'t': publish time (s, candump clock), 'counters': BinsCounters,
    'status': BinsStatus}] in log order. Counts already non-zero on the first
    tick are events before it, judged like the others."""
    out = []
    for j in range(len(ticks)):
        # The first tick's counts were counted before the log began, from 0.
        n = _rise(ticks, j, name) if j else int(ticks[0]['counters'][name])
        if n <= 0: continue
        t = ticks[j]['t']
        T = None
        if name == 'Slips':
            T = expected_publish(ticks, j, period_s) if j else expected_publish_first(ticks, n, period_s)
        if T is not None:
            out.append(Event(name, t, n, t - T, probe.covered(T, t), '%spublished %.1f ms after its slot' %
                             ('' if j else 'before the first logged tick: ', (t - T) * 1e3), SLIP_ALLOW_S))
            continue
        if j == 0:
            a, what = t - (n + 1) * period_s, 'before the first logged tick'
        else:
            i = j - 2 if name == 'Overruns' and j > 1 and _consecutive(ticks, j - 1) and _consecutive(ticks, j) else j - 1
            a = ticks[i]['t']
            what = 'cycle > %g ms' % (period_s * 1e3) if name == 'Overruns' else 'ticks missing from the log before it'
        out.append(Event(name, t, n, n * period_s, probe.covered(a, t), '%s; stall looked for over %.0f ms' % (what, (t - a) * 1e3),
                         OTHER_ALLOW_S))
    return out


def premise(probe, fw_err_text, fw_prio, ticks=None):
    """(ok, text) pairs: what the judgement rests on, each checked."""
    got_fifo = fw_prio > 0 and 'SCHED_FIFO priority' not in fw_err_text
    out = []
    if ticks is not None:
        span = probe.span if probe is not None else None
        out.append((span is not None and bool(ticks) and span[0] <= ticks[0]['t'] and ticks[-1]['t'] <= span[1],
                    'the probe measured over every tick in the log (%s)' %
                    ('%.1f s before the first, %.1f s after the last%s' % (
                        ticks[0]['t'] - span[0], span[1] - ticks[-1]['t'],
                        '; measuring %.2f s after its launch' % probe.start_delay_s if probe.start_delay_s is not None else '')
                     if span and ticks else probe.span_error if probe is not None and not span else 'no ticks')))
    return out + [
        (got_fifo, 'bins-fw ran SCHED_FIFO priority %d (no refusal warning)' % fw_prio),
        (probe is not None and probe.prio is not None and probe.prio > fw_prio,
         'probe beside it: %s (SCHED_FIFO %s, above bins-fw)' % (probe.summary if probe else 'no output', probe.prio if probe else '-')),
        (probe is not None and probe.recorded is not None and probe.recorded == len(probe.spikes),
         'every late probe wake-up recorded (%s of %s)' % (len(probe.spikes) if probe else '-', probe.recorded if probe else '-')),
    ]


def fw_priority(fw_toml_text):
    m = re.search(r'^\s*rt_priority\s*=\s*(\d+)', fw_toml_text, re.M)
    return int(m[1]) if m else 0


def verdicts(ticks, probe, names=('Slips', 'Overruns')):
    """{name: [Event]} and a one-line summary."""
    ev = {n: judge(ticks, probe, n) for n in names}
    parts = []
    for n in names:
        un = [e for e in ev[n] if not e.ok]
        parts.append('%s %d in %d events, %d unexplained' % (n.lower(), sum(e.n for e in ev[n]), len(ev[n]), len(un)))
    return ev, '; '.join(parts)
