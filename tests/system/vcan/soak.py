#!/usr/bin/python3
"""Soak on vcan: the checks after soak_guest.sh.

  soak.py faults DURATION_S                      prints the --faults spec for a run
  soak.py check OUT_DIR --dbc bins.dbc           one PASS/FAIL line per check

Checks: (1) zero unexplained slips/overruns: each one with a platform stall
beside it (the stall probe in the same UML session, platform_stalls.py); (2) no growth of bins-fw's
resident memory or open file descriptors sampled from /proc: after the
warm-up, the last quarter's maximum vs the first quarter's maximum, plus a
least-squares trend; (3) counters consistent: frames the sim sent = frames
processed (accepted + rejected) + rejected by the decoder (CRC, DLC) +
dropped (socket overflow), each fault counted as injected, and vcan0's
kernel statistics = the frames every party says it sent."""
import argparse, os, re, statistics, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import analyze_run as ar  # noqa: E402
import platform_stalls as ps  # noqa: E402

WARMUP_S = 30.0        # the first samples: mlockall, first warnings, socket buffers
RSS_TOL_KB = 16        # 4 pages: no growth beyond page-granular noise
FD_TOL = 0             # descriptors: exactly none
# Sprinkled faults (per-sample probabilities; ~15 of each in 10 min). nan
# only (not sat): one invalid-value kind keeps the counts exact when two
# faults draw the same sample. Plus a 3-sample silence every 60 s and an
# 8-sample one (DEGRADED and back) every 300 s, as one-shots.
RANDOM = 'crc:0.001,dlc:0.0005,gap:0.001,dup:0.001,ooo:0.0005,nan:0.0005'


def faults(duration_s, pad_s=5.0):
    spec = [RANDOM]
    n = int(duration_s / 0.04)
    for k in range(1, int(duration_s // 60) + 1):
        first = int((k * 60 - 30) / 0.04)
        L = 8 if k % 5 == 0 else 3
        if first + L < n - 50 and first * 0.04 > pad_s + 5:
            spec.append('silence@%d+%d' % (first, L))
    return ','.join(spec)


def check(a):
    c = ar.Checks()
    o = a.out
    dbc = ar.parse_dbc(a.dbc)
    fw = ar.final_counters(o + '/fw.err', 'bins-fw:')
    sim = ar.final_counters(o + '/sim.err', 'bins-gyro-sim:')
    c.check(open(o + '/fw.rc').read().strip() == '0' and fw is not None, 'bins-fw exited 0 on SIGTERM with a final counters line')
    c.check(open(o + '/sim.rc').read().strip() == '0' and sim is not None, 'bins-gyro-sim ran to the end')
    if fw is None or sim is None: return 1
    f = {k: int(v) for k, v in fw.items() if re.fullmatch(r'\d+', v)}
    s = {k: int(v) for k, v in sim.items() if re.fullmatch(r'\d+', v)}

    ST, CN = dbc['BinsStatus']['id'], dbc['BinsCounters']['id']
    ticks, cur = [], None
    for t, _, cid, data, ext in ar.read_log(o + '/run.log'):
        if ext: continue
        if cid == ST:
            cur = {'t': t, 'status': ar.decode(dbc['BinsStatus'], data)}
            ticks.append(cur)
        elif cid == CN and cur is not None:
            cur['counters'] = ar.decode(dbc['BinsCounters'], data)
    ticks = [k for k in ticks if 'counters' in k]
    dur = ticks[-1]['t'] - ticks[0]['t'] if ticks else 0
    print('INFO %d ticks logged over %.1f s; sim sent %d samples' % (len(ticks), dur, s['sent']))
    c.check(len(ticks) >= 0.98 * f['published'], 'status+counters frames of %d of %d published ticks in the log' % (len(ticks), f['published']))

    # (1) slips and overruns against the platform's stalls beside the run.
    probe = ps.read_probe(o + '/probe.txt')
    for ok, what in ps.premise(probe, open(o + '/fw.err').read(), ps.fw_priority(open(o + '/fw.toml').read()), ticks):
        c.check(ok, what)
    probe = probe or ps.Probe('')
    print('INFO stall probe: %d late wake-ups, %.1f s stalled in all, longest %.1f ms' %
          (len(probe.spikes), sum(b - a_ for a_, b in probe.stalls), (probe.max_s or 0) * 1e3))
    print('INFO bins-fw max lateness %s ms, max cycle %s ms' % (fw['max_lateness_ms'], fw['max_cycle_ms']))
    ev, _ = ps.verdicts(ticks, probe)
    for name, key in (('Slips', 'slips'), ('Overruns', 'overruns')):
        un = [e for e in ev[name] if not e.ok]
        for e in ev[name]:
            print('INFO ' + str(e))
        c.check(sum(e.n for e in ev[name]) == f[key] and not un,
                '%s %d (%d events), unexplained by a platform stall beside them: %d' %
                (key, f[key], len(ev[name]), len(un)))

    # (2) resident memory and descriptors.
    rows = []
    for line in open(o + '/proc.tsv').read().split('\n')[1:]:
        p = line.split()
        if len(p) == 5 and int(p[1]) > 0:
            rows.append(tuple(float(x) for x in p))
    t0 = rows[0][0] if rows else 0
    post = [r for r in rows if r[0] - t0 >= WARMUP_S]
    c.check(len(post) >= 8, '/proc samples after the %.0f s warm-up: %d' % (WARMUP_S, len(post)))
    if len(post) >= 8:
        q = len(post) // 4
        first, last = post[:q], post[-q:]
        for col, name, tol, unit in ((1, 'bins-fw VmRSS', RSS_TOL_KB, 'kB'), (2, 'bins-fw open fds', FD_TOL, ''),
                                     (3, 'bins-gyro-sim VmRSS', RSS_TOL_KB, 'kB'), (4, 'bins-gyro-sim open fds', FD_TOL, '')):
            a1, a2 = max(r[col] for r in first), max(r[col] for r in last)
            xs = [r[0] - t0 for r in post]
            ys = [r[col] for r in post]
            slope = statistics.linear_regression(xs, ys).slope if len(set(ys)) > 1 else 0.0
            c.check(a2 - a1 <= tol, '%s: last quarter max %g %s vs first quarter max %g (tolerance %g); trend %+.2f %s/h; range %g..%g' %
                    (name, a2, unit, a1, tol, slope * 3600, unit, min(ys), max(ys)))

    # (3) counters.
    sent = s['sent'] + s['dup']
    acct = f['samples'] + f['bad_crc'] + f['bad_dlc'] + f['rx_dropped']
    c.check(sent == acct, 'frames sent by the sim %d (sent %d + duplicates %d) = processed %d (accepted %d + rejected %d) + '
            'rejected by the decoder %d (CRC %d, DLC %d) + dropped %d' %
            (sent, s['sent'], s['dup'], f['samples'], f['accepted'], f['rejected'], f['bad_crc'] + f['bad_dlc'],
             f['bad_crc'], f['bad_dlc'], f['rx_dropped']))
    c.check(f['samples'] == f['accepted'] + f['rejected'], 'processed = accepted + rejected')
    c.check(f['bad_crc'] == s['crc'] and f['bad_dlc'] == s['dlc'], 'bad CRC %d = injected %d, wrong DLC %d = injected %d' %
            (f['bad_crc'], s['crc'], f['bad_dlc'], s['dlc']))
    c.check(f['sequence'] == s['dup'] + s['ooo'], 'rejected by sequence %d = duplicates %d + out of order %d' % (f['sequence'], s['dup'], s['ooo']))
    c.check(f['invalid'] == s['nan'] + s['sat'], 'rejected as invalid %d = NaN %d + saturated %d' % (f['invalid'], s['nan'], s['sat']))
    # A frame the kernel dropped from the firmware's full socket queue
    # (counted: rx_dropped) never reaches the sequence check either.
    lost = s['gap'] + s['silent'] + s['crc'] + s['dlc'] + s['ooo'] + f['rx_dropped']
    c.check(f['gaps'] == lost, 'sequence gaps %d = lost %d (gaps %d + silent %d + CRC %d + DLC %d + out of order %d'
            ' + dropped %d)' % (f['gaps'], lost, s['gap'], s['silent'], s['crc'], s['dlc'], s['ooo'], f['rx_dropped']))
    c.check(f['gate'] <= 1, 'innovation-gate rejections %d (<= 1)' % f['gate'])
    last = ticks[-1]['counters'] if ticks else {}
    c.check(last.get('RejectedSamples') == f['rejected'] and last.get('DroppedFrames') == f['rx_dropped'],
            'BinsCounters on the bus agree with the final line (rejected %d, dropped %d)' % (last.get('RejectedSamples', -1), last.get('DroppedFrames', -1)))
    c.check(f['tx_full'] == 0 and f['tx_down'] == 0 and s['tx_full'] == 0 and s['tx_down'] == 0 and f['commands'] == 1,
            'no transmit failures (firmware tx_full %d tx_down %d, sim %d %d); lift-off command accepted' %
            (f['tx_full'], f['tx_down'], s['tx_full'], s['tx_down']))
    st = open(o + '/vcan0_stats.txt').read().split()
    tx0, rx0, txd0, rxd0, tx1, rx1, txd1, rxd1 = (int(x) for x in st)
    ktx = tx1 - tx0
    # Per published tick: BinsRate, BinsSigma, BinsStatus, BinsCounters and the
    # replay record BinsTick; one BinsStart at start-up.
    want = s['sent'] + s['dup'] + s['commands'] + 5 * f['published'] + 1
    c.check(ktx == want and txd1 == txd0 and rxd1 == rxd0,
            'vcan0 kernel statistics: tx_packets +%d = sim %d + commands %d + 5 x published %d + 1 BinsStart; tx_dropped +%d, rx_dropped +%d' %
            (ktx, s['sent'] + s['dup'], s['commands'], f['published'], txd1 - txd0, rxd1 - rxd0))
    # DEGRADED: entered at every 8-sample silence (and left within 0.3 s of
    # the data returning: 3 good samples), at the end (the sensor stops), and
    # nowhere else unless the platform stalled (a probe stall beside).
    lens = {int(m[1]): int(m[2]) for m in re.finditer(r'silence@(\d+)\+(\d+)', open(o + '/faults.txt').read())}
    sil = [(float(m[2]), lens.get(int(m[1]), 0)) for m in
           re.finditer(r'inject silence sample=(\d+) seq=\d+ unix_s=(\S+)', open(o + '/sim.err').read())]
    longs = [t for t, L in sil if L >= 5]
    entries = [i for i in range(1, len(ticks)) if ticks[i]['status']['Mode'] == 3 and ticks[i - 1]['status']['Mode'] != 3]
    rec, unexpl = [], []
    for i in entries:
        t = ticks[i]['t']
        at = [ts for ts in longs if ts - 0.05 <= t <= ts + 0.5]
        if at:
            back = next((k['t'] for k in ticks[i:] if k['status']['Mode'] == 2), None)
            L = dict(sil)[at[0]]
            rec.append(back - (at[0] + L * 0.04) if back else 99.0)
        elif any(k['status']['Mode'] == 2 for k in ticks[i:]) and probe.longest_near(t) < ps.OTHER_ALLOW_S:
            unexpl.append(t)  # (not the end: NAVIGATE came back after it)
    hit = sum(1 for ts in longs if any(ts - 0.05 <= ticks[i]['t'] <= ts + 0.5 for i in entries))
    c.check(hit == len(longs), 'DEGRADED at each of the %d 8-sample silences (%d)' % (len(longs), hit))
    c.check(all(x <= 0.3 for x in rec), 'NAVIGATE again after each: max %.3f s after the data returned (<= 0.3 s)' % max(rec, default=0))
    c.check(not unexpl, 'DEGRADED entries %d: %d at the long silences, the rest at the end or beside a platform stall >= %.0f ms (unexplained: %d)' %
            (len(entries), len(rec), ps.OTHER_ALLOW_S * 1e3, len(unexpl)))
    c.summary('soak')
    return 1 if c.failed else 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('cmd', choices=['faults', 'check'])
    ap.add_argument('arg')
    ap.add_argument('--dbc')
    a = ap.parse_args()
    if a.cmd == 'faults':
        print(faults(float(a.arg)))
        return 0
    a.out = a.arg
    return check(a)


if __name__ == '__main__':
    sys.exit(main())
