#!/usr/bin/python3
"""Firmware timing against the platform's, measured at the same time in one
UML session (latency_guest.sh): bins-fw's own wake-up lateness and
sample-to-publish distributions beside cyclictest's clock_nanosleep wake-up
lateness at the same period, one SCHED_FIFO priority above bins-fw (so it
sees every stall that delays the firmware from outside, and never the
firmware's own time). Prints a Markdown table and the ratios; exits 1 if a
check fails.

  latency_report.py OUT_DIR [--ticks 1500] [--max-ratio 1.5] [--hard-ratio 3]
                    [--md FILE] [--control CONTROL_DIR --control-ticks 300 --dbc bins.dbc]

Checks (the same for the run and the control):
  wake-up lateness p99 <= hard-ratio x cyclictest's tail + 10 us, where the
  tail is cyclictest's quantile one binomial spread (2.5 sigma of the count
  of wake-ups above p99) further out: the two sample the same stalls at
  different phases, so their p99 ranks scatter by that much even when both
  see exactly the same platform; sample-to-publish p99 the same plus the
  path's system calls (PATH_US, as its median: a wake-up and then the path,
  where cyclictest has the wake-up only);
  wake-up lateness p50 <= 2 x cyclictest p50 + 1 ms (the median: a loop
  that is slower on every tick, whatever the stalls); sample-to-publish p50
  <= 2 x cyclictest p50 + the path's system calls (PATH_US).
With --control: the run made slower by fw_delay_shim.c (5 ms on every
wake-up, 60 ms on every 60th) must fail those checks, and the slip judge
(platform_stalls.py) must flag each injected 60 ms delay (but one whose tick
met a platform stall long enough to hide it, reported as masked; at least 3
unmasked) and explain every other slip by a platform stall (the stall probe
beside the control run)."""
import argparse
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import analyze_run as ar  # noqa: E402  (DBC parser, log reader, Checks)
import platform_stalls as ps  # noqa: E402


# Sample-to-publish is a wake-up (on the socket) plus the firmware's read,
# filter step and four sends, each a system call that costs UML host context
# switches: p50 0.18 ms on a quiet host, 1.9-3.5 ms measured on a 2-core host
# shared by several builds. Its median is allowed that path on top of the
# platform's wake-up (a phase lock one sample behind gives ~39 ms); a loop
# slower on every tick is caught like with like, by the wake-up p50.
PATH_US = 5000
# The wake-up itself is like with like (same sleep, same class, one priority
# apart); 1 ms covers the firmware's 10 us bins and its clock read through
# the HAL (p50 0.42 vs 0.19 ms seen on a quiet host, 0.33 vs 0.34 on a loaded
# one) and still fails a loop that is a few ms slower on every tick.
WAKE_US = 1000
# The control's injected delay (latency_guest.sh: BINS_DELAY_SPIKE_MS=60).
CONTROL_SPIKE_S = 0.060


def cyclictest_hist(path):
    hist, overflow, mx = {}, 0, None
    for line in open(path):
        m = re.match(r'^(\d{6})\s+(\d+)', line)
        if m:
            hist[int(m.group(1))] = hist.get(int(m.group(1)), 0) + int(m.group(2))
        m = re.match(r'^# Histogram Overflows:\s+(\d+)', line)
        if m:
            overflow = int(m.group(1))
        m = re.match(r'^# Max Latencies:\s+(\d+)', line)
        if m:
            mx = int(m.group(1))
    return hist, overflow, mx


def quantile(hist, overflow, mx, q):
    n = sum(hist.values()) + overflow
    rank, seen = max(1, -(-int(q * n * 1000) // 1000)), 0
    for us in sorted(hist):
        seen += hist[us]
        if seen >= rank:
            return us
    return mx


def tail_quantile(n, q=0.99, z=2.5):
    """The quantile one binomial spread beyond q: k = n (1 - q) wake-ups lie
    above the q-quantile, give or take sqrt(k)."""
    k = n * (1.0 - q)
    return 1.0 - max(1.0, k - z * math.sqrt(k)) / n


def judge(out, ticks, max_ratio, hard_ratio):
    """[(ok, text)], the table rows and the numbers of one run."""
    res = []
    hist, ovf, mx = cyclictest_hist(os.path.join(out, 'cyclictest.txt'))
    n_ct = sum(hist.values()) + ovf
    res.append((n_ct == ticks and mx is not None, 'cyclictest beside it: %d of %d wake-ups in its histogram' % (n_ct, ticks)))
    fw = open(os.path.join(out, 'fw.err')).read()
    rc = open(os.path.join(out, 'fw.rc')).read().strip()
    prio = ps.fw_priority(open(os.path.join(out, 'fw.toml')).read())
    res.append((prio > 0 and 'SCHED_FIFO priority' not in fw, 'bins-fw ran SCHED_FIFO priority %d, cyclictest one above it' % prio))
    m = re.search(r'timing ticks=(\d+) wake_lateness_us p50=(\d+) p99=(\d+) max=(\d+) '
                  r'sample_to_publish_us n=(\d+) p50=(\d+) p99=(\d+) max=(\d+)', fw)
    res.append((rc == '0' and m is not None, 'bins-fw ran --once %d and printed its timing line (rc %s)' % (ticks, rc)))
    if m is None or n_ct == 0:
        return res, [], None
    n, wl50, wl99, wlmax, n_pub, sp50, sp99, spmax = map(int, m.groups())
    res.append((n == ticks, 'bins-fw timed %d ticks' % n))
    res.append((n_pub >= 0.95 * ticks - 25, 'samples published: %d (>= 95 %% of the ticks after the sensor started)' % n_pub))
    slips = re.search(r'final ticks=\d+ .*? slips=(\d+)', fw)
    qt = tail_quantile(n_ct)
    ct = [quantile(hist, ovf, mx, 0.5), quantile(hist, ovf, mx, 0.99), mx, quantile(hist, ovf, mx, qt)]
    floor = max(ct[1], 1)
    rows = ['| %d ticks at 40 ms, one UML session, side by side | p50 (us) | p99 (us) | max (us) | p99 / cyclictest p99 |' % ticks,
            '|---|---|---|---|---|',
            '| cyclictest -m -p %d -i 40000 (clock_nanosleep wake-up lateness) | %d | %d | %d | 1.00 |' % (prio + 1, *ct[:3]),
            '| bins-fw wake-up lateness (its absolute-deadline sleep, SCHED_FIFO %d) | %d | %d | %d | %.2f |' % (prio, wl50, wl99, wlmax, wl99 / floor),
            '| bins-fw sample (kernel rx stamp) -> estimate published | %d | %d | %d | %.2f |' % (sp50, sp99, spmax, sp99 / floor)]
    goals = []
    for name, fw99, fw50 in (('wake-up lateness', wl99, wl50), ('sample-to-publish', sp99, sp50)):
        goals.append('GOAL %s %s: p99 %d us = %.2f x cyclictest p99 %d us (goal <= %.1f)' %
                     ('met' if fw99 <= max_ratio * ct[1] + 10 else 'NOT met', name, fw99, fw99 / floor, ct[1], max_ratio))
        extra = WAKE_US if name == 'wake-up lateness' else PATH_US
        path = 0 if name == 'wake-up lateness' else PATH_US
        res.append((fw99 <= hard_ratio * ct[3] + path + 10, '%s p99 %d us <= %.1f x cyclictest p%.2f %d us%s (its p99 %d us one binomial spread out)' %
                    (name, fw99, hard_ratio, 100 * qt, ct[3], ' + the path %d us' % path if path else '', ct[1])))
        res.append((fw50 <= 2.0 * ct[0] + extra, '%s p50 %d us <= 2 x cyclictest p50 %d us + %d us' % (name, fw50, ct[0], extra)))
    info = 'firmware slips %s; bins 10 us (firmware) and 1 us (cyclictest)' % (slips.group(1) if slips else '?')
    return res, rows + [''] + goals + ['INFO ' + info], (wl50, ct[0])


def injected_flagged(out, dbc_path):
    """[(ok, text)]: the slip judge on the control run's log and stall probe."""
    dbc = ar.parse_dbc(dbc_path)
    ST, CN = dbc['BinsStatus'], dbc['BinsCounters']
    ticks, cur = [], None
    for t, _, cid, data, ext in ar.read_log(os.path.join(out, 'run.log')):
        if ext: continue
        if cid == ST['id']:
            cur = {'t': t, 'status': ar.decode(ST, data)}; ticks.append(cur)
        elif cid == CN['id'] and cur is not None:
            cur['counters'] = ar.decode(CN, data)
    ticks = [k for k in ticks if 'counters' in k]
    probe = ps.read_probe(os.path.join(out, 'probe.txt'))
    res = [(ok, 'control: ' + what) for ok, what in ps.premise(probe, open(os.path.join(out, 'fw.err')).read(),
                                                              ps.fw_priority(open(os.path.join(out, 'fw.toml')).read()), ticks)]
    probe = probe or ps.Probe('')
    spikes = [tuple(map(float, l.split()[1:3])) for l in open(os.path.join(out, 'delay.log')) if l.startswith('spike')]
    slips = ps.judge(ticks, probe, 'Slips')
    injected = [e for e in slips if any(b - 0.005 <= e.t <= b + 0.05 for _, b in spikes)]
    for e in slips:
        print('INFO control %s%s' % ('(injected) ' if e in injected else '', e))
    # A delay whose tick also met a platform stall of more than SPIKE - allow
    # (60 - 35 = 25 ms) can be judged platform-caused: the judge subtracts the
    # whole stall from the lateness and cannot see how much of it overlapped
    # the firmware's own delay. Such a delay is reported as masked; every
    # other one must be flagged, and at least 3 delays flagged in all.
    masked_s = CONTROL_SPIKE_S - ps.SLIP_ALLOW_S
    clear = [e for e in injected if e.covered_s <= masked_s]
    masked = [e for e in injected if e.covered_s > masked_s]
    flagged = [e for e in injected if not e.ok]
    missed = [e for e in clear if e.ok]
    other = [e for e in slips if e not in injected and not e.ok]
    res.append((len(spikes) >= 3 and len(injected) == len(spikes) and not missed and len(flagged) >= 3,
                'control: the slip judge flags every injected 60 ms firmware delay not masked by a platform stall '
                '> %.0f ms (%d of %d flagged, %d masked, %d unmasked missed; firmware-own lateness %s ms)' %
                (masked_s * 1e3, len(flagged), len(spikes), len(masked), len(missed),
                 ', '.join('%.0f%s' % (e.own_s * 1e3, ' (masked: %.0f ms stall)' % (e.covered_s * 1e3) if e in masked else '')
                           for e in injected))))
    res.append((not other, 'control: every other slip explained by a platform stall (%d of %d unexplained)' %
                (len(other), len(slips) - len(injected))))
    return res


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('out')
    ap.add_argument('--ticks', type=int, default=1500)
    ap.add_argument('--max-ratio', type=float, default=1.5, help='the goal (reported)')
    ap.add_argument('--hard-ratio', type=float, default=3.0, help='fails above this')
    ap.add_argument('--md', help='also write the table here')
    ap.add_argument('--control', help='the control run made slower (latency_guest.sh)')
    ap.add_argument('--control-ticks', type=int, default=300)
    ap.add_argument('--dbc', help='bins.dbc (for the control run\'s slip judge)')
    a = ap.parse_args()
    c = ar.Checks()
    check = c.check

    res, lines, _ = judge(a.out, a.ticks, a.max_ratio, a.hard_ratio)
    for ok, what in res:
        check(ok, what)
    print('\n' + '\n'.join(lines) + '\n')
    if a.md and lines:
        with open(a.md, 'w') as f:
            f.write('\n'.join(l for l in lines if l.startswith('|')) + '\n')
    if a.control:
        cres, clines, cp50 = judge(a.control, a.control_ticks, a.max_ratio, a.hard_ratio)
        print('\n'.join('control ' + l for l in clines if l.startswith('|')))
        setup = [r for r in cres if 'histogram' in r[1] or 'SCHED_FIFO' in r[1] or 'timing line' in r[1]]
        for ok, what in setup:
            check(ok, 'control: ' + what)
        caught = [what for ok, what in cres if not ok and (r'p50' in what or 'p99' in what)]
        p50_caught = any('wake-up lateness p50' in w for w in caught)
        check(p50_caught, 'control: the latency checks fail the slower loop (wake-up p50 %s us vs cyclictest p50 %s us; failed: %s)' %
              (cp50[0] if cp50 else '?', cp50[1] if cp50 else '?', '; '.join(caught) or 'none'))
        for ok, what in injected_flagged(a.control, a.dbc):
            check(ok, what)
    c.summary('latency')
    return 1 if c.failed else 0


if __name__ == '__main__':
    sys.exit(main())
