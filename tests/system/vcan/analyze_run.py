#!/usr/bin/python3
"""Independent check of an end-to-end vcan run: decodes the candump log with
its own DBC parser (firmware/protocol/bins.dbc), not the firmware's codec, and
checks cadence, latency, accuracy against the truth CSV, fault reactions and
the exact replay of the candump log through bins-replay (its own frames,
--frames-out, compared with the logged ones byte for byte, tick by tick).

  analyze_run.py SCENARIO OUT_DIR --dbc bins.dbc [--replay-frames replay.log --replay-report replay.err]
  analyze_run.py liftoff OUT_DIR --dbc bins.dbc      (prints the lift-off command time)
Exit 0 when every check passes; each check prints one line."""
import argparse, bisect, csv, math, os, re, statistics, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import platform_stalls as ps  # noqa: E402

def parse_dbc(path):
    msgs, cur = {}, None
    bo = re.compile(r'^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)')
    sg = re.compile(r'^\s+SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([^,]+),([^)]+)\)\s*\[([^|]+)\|([^\]]+)\]')
    for line in open(path):
        m = bo.match(line)
        if m:
            cur = {'id': int(m[1]), 'name': m[2], 'dlc': int(m[3]), 'signals': {}}
            msgs[m[2]] = cur
            continue
        m = sg.match(line)
        if m and cur is not None:
            assert m[4] == '1', 'only Intel byte order expected'
            cur['signals'][m[1]] = dict(start=int(m[2]), length=int(m[3]), signed=m[5] == '-',
                                        factor=float(m[6]), offset=float(m[7]))
    return msgs

def decode(msg, data):
    word = int.from_bytes(bytes(data) + bytes(8 - len(data)), 'little')
    out = {}
    for name, s in msg['signals'].items():
        raw = (word >> s['start']) & ((1 << s['length']) - 1)
        if s['signed'] and raw >> (s['length'] - 1):
            raw -= 1 << s['length']
        out[name] = raw * s['factor'] + s['offset']
        out[name + '@raw'] = raw
    return out

def crc8(data_id, data):
    crc = 0xFF
    for b in [data_id] + list(data):
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF

def valid_gyro(msg, data):
    """A gyro frame the firmware must accept: DLC 8, CRC, no NaN marker, within +-300 deg/s."""
    if len(data) != 8 or data[7] != crc8(1, data[:7]): return False
    d = decode(msg, data)
    return all(d[ax + '@raw'] != -32768 and abs(d[ax]) <= 300 for ax in ('GyroX_dps', 'GyroY_dps', 'GyroZ_dps'))

def valid_from_bad_only(ticks, gyro, msg):
    """Ticks marked EstimateValid whose new gyro frames (since the previous tick) were all bad."""
    bad = 0
    for i, k in enumerate(ticks):
        lo = ticks[i - 1]['t'] if i else -1
        new = [d for t, d in gyro if lo < t <= k['t']]
        if new and k['sigma']['EstimateValid'] == 1 and not any(valid_gyro(msg, d) for d in new):
            bad += 1
    return bad

def read_log(path):
    frames = []
    for line in open(path):
        m = re.match(r'^\((\d+\.\d+)\)\s+(\S+)\s+([0-9A-Fa-f]+)#([0-9A-Fa-f]*)\s*$', line)
        if not m:
            continue
        frames.append((float(m[1]), m[2], int(m[3], 16), bytes.fromhex(m[4]), len(m[3]) == 8))
    return frames

def pct(v, p):
    v = sorted(v)
    return v[min(len(v) - 1, int(round(p * (len(v) - 1))))]

class Checks:
    """One PASS/FAIL line per check; the failed ones again by summary() (a CI
    log keeps the head and the tail of a long output)."""
    def __init__(self): self.failed, self.fail_lines = 0, []
    def check(self, ok, what):
        print(('PASS ' if ok else 'FAIL ') + what)
        if not ok:
            self.failed += 1
            self.fail_lines.append('FAIL ' + what)
    def summary(self, name):
        print('\n'.join(self.fail_lines + ['%s: %d check(s) failed' % (name, self.failed)]) if self.failed
              else '%s: all checks passed' % name)

def final_counters(path, prefix):
    for line in open(path):
        if line.startswith(prefix + ' final'):
            return {k: v.rstrip(')') for k, v in re.findall(r'(\w+)=([^\s]+)', line)}
    return None

def platform_reference(c, out, ticks):
    """The stall probe beside the run (platform_stalls.py), its premises checked."""
    probe = ps.read_probe(out + '/probe.txt')
    for ok, what in ps.premise(probe, open(out + '/fw.err').read(), ps.fw_priority(open(out + '/fw.toml').read()), ticks):
        c.check(ok, what)
    return probe or ps.Probe('')


def sensor_on_time(vg, period=0.04):
    """Indices of the gyro frames the sensor sent <= 10 ms after its absolute deadline."""
    t0 = min(t - k * period for k, t in enumerate(vg))
    return set(i for i, t in enumerate(vg) if t - (t0 + i * period) <= 0.010)


def check_within_period(c, vg, on_time, complete, probe, slips):
    """Every valid gyro frame gives an estimate within one period, the platform's
    delays not counted: a frame the sensor sent late, one of the two after it
    (the phase lock follows the late frame's time stamp, and the next frame
    can then arrive just after its tick's window: seen 41-44 ms), or a probe
    stall on its way to the estimate (the remainder < one period). Two frames
    allowed (the gate's first sample, the end) and two per slip (judged on
    their own)."""
    late, excused, ci = 0, 0, 0
    for i, t in enumerate(vg):
        while ci < len(complete) and complete[ci]['t'] < t: ci += 1
        k = complete[ci] if ci < len(complete) else None
        if k is not None and k['sigma']['EstimateValid'] == 1 and k['t'] - t < 0.04: continue
        late += 1
        after_late = any(j not in on_time for j in (i - 1, i - 2) if j >= 0)
        if i not in on_time or after_late or (k is not None and k['t'] - t - probe.covered(t, k['t']) < 0.04): excused += 1
    c.check(late - excused <= 2 + 2 * slips,
            'every valid gyro sample produced an estimate within one period (%d of %d; of the %d others, %d sent late by the '
            'sensor, right after such a frame, or delayed by a platform stall; %d slips)' % (len(vg) - late, len(vg), late, excused, slips))


def judge_slips(c, ticks, probe, what):
    """Slips and overruns: each one the platform's (the probe stalled with it) or a failure."""
    ev, summary = ps.verdicts(ticks, probe)
    for e in ev['Slips'] + ev['Overruns']:
        print('INFO ' + str(e))
    c.check(all(e.ok for n in ev for e in ev[n]),
            'no slip or overrun during %s beyond the platform stalls beside it (%s)' % (what, summary))


def tick_groups(path, dbc):
    """The firmware's frames per executive tick, from a candump log: {tick: {id: data hex}}.
    A tick's frames end with its BinsTick record (TickCounter, 12 bits, unwrapped here);
    BinsStart belongs to the tick it precedes."""
    tx = {dbc[n]['id'] for n in ('BinsRate', 'BinsSigma', 'BinsStatus', 'BinsCounters', 'BinsTick', 'BinsStart')}
    tick_id = dbc['BinsTick']['id']
    groups, cur, last = {}, {}, 0
    for t, _, cid, data, ext in read_log(path):
        if ext or cid not in tx:
            continue
        cur[cid] = data.hex()
        if cid == tick_id:
            n = last + ((int(decode(dbc['BinsTick'], data)['TickCounter']) - last) % 4096 or 4096)
            groups[n], cur, last = cur, {}, n
    return groups, cur

def replay_check(c, dbc, live_log, replay_log, report, gyro_t):
    """bins-replay re-ran every logged tick from the log alone: its encoded frames equal the
    logged ones byte for byte (BinsRate/Sigma/Status/Counters, and the records BinsTick/BinsStart)."""
    live, live_tail = tick_groups(live_log, dbc)
    rep, _ = tick_groups(replay_log, dbc)
    compared = [n for n in live if n in rep]
    bad = [n for n in compared if live[n] != rep[n]]
    live_only = [n for n in live if n not in rep]
    replay_only = [n for n in rep if n not in live]
    frames = sum(len(live[n]) for n in compared)
    print('INFO replay: %d ticks compared (%d frames byte for byte), %d mismatches, unmatched: %d live without '
          'replay, %d replay without live%s' % (len(compared), frames, len(bad), len(live_only), len(replay_only),
                                                 (' (first mismatch at tick %d)' % bad[0]) if bad else ''))
    line = ''
    if report:
        line = next((l.strip() for l in open(report) if 'exact replay of' in l), '')
        print('INFO ' + (line or 'bins-replay printed no report line'))
    # The log's first ticks come before the sensor's first sample: the phase lock acquires it in the log.
    start = next((t for t, _, cid, data, ext in read_log(live_log) if not ext and cid == dbc['BinsStart']['id']), None)
    pre = gyro_t and start is not None and gyro_t[0] - start > 0.2
    c.check(pre, 'the log starts with bins-fw before the sensor (the phase lock acquires it in the replayed run)')
    c.check(len(compared) > 100 and len(compared) == len(live) and not bad and not live_only and not replay_only
            and not live_tail, 'exact replay from the log alone: every logged tick reproduced bit for bit (%d ticks)' % len(compared))
    c.check(' 0 mismatches' in line and '0 live without replay, 0 replay without live' in line,
            "bins-replay's own report: 0 mismatches, 0 unmatched")

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('scenario')
    ap.add_argument('out')
    ap.add_argument('--dbc', required=True)
    ap.add_argument('--replay-frames', help="bins-replay --frames-out of run.log")
    ap.add_argument('--replay-report', help="bins-replay's stderr (its report line)")
    a = ap.parse_args()
    dbc = parse_dbc(a.dbc)
    ids = {m['id']: m for m in dbc.values()}
    G, R, SG, ST, CN, CMD = (dbc[n]['id'] for n in ('GyroSample', 'BinsRate', 'BinsSigma', 'BinsStatus', 'BinsCounters', 'BinsCommand'))
    frames = [f for f in read_log(a.out + '/run.log') if not f[4]]
    if a.scenario == 'liftoff':
        for t, _, cid, data, _ in frames:
            if cid == CMD and len(data) == 4 and data[0] == 1 and data[3] == crc8(4, data[:3]):
                print('%.6f' % t); return 0
        print('no lift-off command in the log', file=sys.stderr); return 1
    c = Checks()
    fw = final_counters(a.out + '/fw.err', 'bins-fw:')
    sim = final_counters(a.out + '/sim.err', 'bins-gyro-sim:')
    c.check(open(a.out + '/fw.rc').read().strip() == '0', 'bins-fw exited 0 on SIGTERM')
    c.check(fw is not None, 'bins-fw printed a final counters line')
    c.check(sim is not None and open(a.out + '/sim.rc').read().strip() == '0', 'bins-gyro-sim ran to the end')
    if fw is None or sim is None: return 1

    # Group the firmware's per-tick output: BinsRate, BinsSigma, BinsStatus, BinsCounters.
    ticks, cur = [], None
    gyro = []  # (t, data)
    for t, _, cid, data, _ in frames:
        if cid == G:
            gyro.append((t, data))
        elif cid == R:
            cur = {'t': t, 'rate': decode(ids[R], data)}
            ticks.append(cur)
        elif cid in (SG, ST, CN) and cur is not None:
            cur[{SG: 'sigma', ST: 'status', CN: 'counters'}[cid]] = decode(ids[cid], data)
            if cid in (SG, ST):
                ok = data[7] == crc8(2 if cid == SG else 3, data[:7])
                cur.setdefault('crc_ok', True)
                cur['crc_ok'] &= ok
    complete = [k for k in ticks if 'sigma' in k and 'status' in k and 'counters' in k]
    c.check(len(complete) > 0 and len(complete) >= len(ticks) - 1, '%d estimate ticks, %d complete (4 frames)' % (len(ticks), len(complete)))
    c.check(all(k.get('crc_ok') for k in complete), 'every BinsSigma/BinsStatus CRC valid')
    c.check(all(k['rate']['RateCounter'] == k['sigma']['SigmaCounter'] == k['status']['StatusCounter'] for k in complete),
            'RateCounter = SigmaCounter = StatusCounter within every tick')
    gyro_t = [t for t, _ in gyro]

    def sample_before(t):  # newest gyro frame at or before t
        i = bisect.bisect_right(gyro_t, t) - 1
        return i

    def valid(data): return valid_gyro(ids[G], data)

    # Cadence: estimate ticks while the sensor runs.
    if gyro:
        run = [k for k in complete if gyro_t[0] + 0.5 <= k['t'] <= gyro_t[-1]]
        iv = [b['t'] - a['t'] for a, b in zip(run, run[1:])]
        if iv:
            med = statistics.median(iv)
            rate = (len(run) - 1) / (run[-1]['t'] - run[0]['t'])
            # The deadlines the loop skipped count: each slip is judged on its own
            # (judge_slips: the platform's, or a failure).
            skipped = int(run[-1]['counters']['Slips']) - int(run[0]['counters']['Slips'])
            grid = (len(run) - 1 + skipped) / (run[-1]['t'] - run[0]['t'])
            print('INFO cadence: %d ticks, mean rate %.3f Hz (%.3f Hz with the %d deadlines slips skipped), interval median %.3f ms, min %.3f, max %.3f' %
                  (len(run), rate, grid, skipped, med * 1e3, min(iv) * 1e3, max(iv) * 1e3))
            if a.scenario != 'updown':
                c.check(abs(grid - 25.0) < 0.25 and abs(med - 0.04) < 0.002, 'estimate cadence 25 Hz')

    # Latency: valid gyro frame -> the next BinsRate frame with EstimateValid.
    lat = []
    ci = 0
    for t, data in gyro:
        if not valid(data): continue
        while ci < len(complete) and complete[ci]['t'] < t: ci += 1
        if ci < len(complete) and complete[ci]['sigma']['EstimateValid'] == 1 and complete[ci]['t'] - t < 0.04:
            lat.append(complete[ci]['t'] - t)
    if lat:
        print('INFO latency gyro->estimate (ms, n=%d): min %.3f median %.3f p99 %.3f max %.3f' %
              (len(lat), min(lat) * 1e3, statistics.median(lat) * 1e3, pct(lat, 0.99) * 1e3, max(lat) * 1e3))
    nvalid = sum(1 for _, d in gyro if valid(d))

    # No estimate from a rejected sample: a tick whose only new frames were invalid is not "valid".
    bad = valid_from_bad_only(complete, gyro, ids[G])
    c.check(bad == 0, 'no estimate marked valid from rejected samples only (%d violations)' % bad)

    truth = []
    try:
        with open(a.out + '/truth.csv') as f:
            rd = csv.DictReader(f)
            assert rd.fieldnames[:5] == ['unix_time_s', 'flight_time_s', 'wx_dps', 'wy_dps', 'wz_dps'], rd.fieldnames
            truth = [(float(r['unix_time_s']), float(r['flight_time_s']), float(r['wx_dps']), float(r['wy_dps']), float(r['wz_dps'])) for r in rd]
    except FileNotFoundError:
        pass
    tt = [r[0] for r in truth]

    def truth_at(t):
        i = bisect.bisect_left(tt, t)
        best = min((j for j in (i - 1, i) if 0 <= j < len(tt)), key=lambda j: abs(tt[j] - t), default=None)
        return truth[best] if best is not None and abs(tt[best] - t) < 0.015 else None

    if a.scenario == 'nominal':
        probe = platform_reference(c, a.out, complete)
        ct = probe.max_s or 0.0
        slips = int(fw['slips'])
        p99 = pct(lat, 0.99) if lat else 1.0
        # The sensor sends on absolute deadlines t0 + k*P; a frame that left more
        # than 10 ms late (the sensor process was not scheduled: platform) can miss
        # the firmware's capture window through no fault of the firmware.
        vg = [t for t, d in gyro if valid(d)]
        on_time = sensor_on_time(vg)
        check_within_period(c, vg, on_time, complete, probe, slips)
        lat_on = []
        ci = 0
        for i, t in enumerate(vg):
            while ci < len(complete) and complete[ci]['t'] < t: ci += 1
            if i in on_time and ci < len(complete) and complete[ci]['sigma']['EstimateValid'] == 1 and complete[ci]['t'] - t < 0.04:
                lat_on.append(complete[ci]['t'] - t)
        p99_on = pct(lat_on, 0.99) if lat_on else 1.0
        print('INFO sensor frames sent > 10 ms late: %d of %d; latency over on-time frames (ms): median %.3f p99 %.3f max %.3f' %
              (len(vg) - len(on_time), len(vg), statistics.median(lat_on) * 1e3 if lat_on else -1, p99_on * 1e3, max(lat_on) * 1e3 if lat_on else -1))
        # Target 5 ms; on a loaded host a UML guest can be slower than that on its
        # own, which the stall probe beside the run shows (the platform's floor).
        c.check(p99_on <= 0.005 or p99_on <= ct,
                'latency p99 %.3f ms (on-time sensor frames; all frames %.3f ms) <= 5 ms or <= the longest platform stall %.3f ms beside the run' % (p99_on * 1e3, p99 * 1e3, ct * 1e3))
        errs = [[], [], []]
        nees = []
        for k in complete:
            if k['sigma']['EstimateValid'] != 1: continue
            i = sample_before(k['t'])
            if i < 0: continue
            tr = truth_at(gyro_t[i])
            if tr is None or tr[1] < 2.0: continue  # settled: >= 2 s after lift-off
            if k['status']['Mode'] != 2: continue
            for ax, n in enumerate('XYZ'):
                e = k['rate']['Rate%s_dps' % n] - tr[2 + ax]
                errs[ax].append(abs(e))
                s = k['sigma']['Sigma%s_dps' % n]
                if s > 0: nees.append((e / s) ** 2)
        c.check(all(len(e) > 100 for e in errs), 'settled flight estimates compared with the truth (%d per axis)' % len(errs[0]))
        if all(errs):
            mx = [max(e) for e in errs]
            p99 = [pct(e, 0.99) for e in errs]
            print('INFO settled |error| deg/s: max %s p99 %s' % (['%.4f' % x for x in mx], ['%.4f' % x for x in p99]))
            # This run covers the first 20 s of flight only, where the drift term's 1/sqrt(t) is
            # steepest; the acceptance matrix (tests/sim_hal/app/acceptance.py, whole flights, 200
            # runs) holds the accuracy targets. Here: no worse than the paper's published stage-1
            # band (max 0.083 deg/s), and the published sigma honest: errors beyond 3 sigma in at
            # most 1 % of the samples, mean NEES per axis <= 2 (not overconfident; early in flight
            # the drift term's doubt makes sigma conservative: the matrix checks the two-sided range
            # over whole flights).
            c.check(max(mx) <= 0.083, 'settled error max %.4f <= 0.083 deg/s (the paper\'s stage-1 band)' % max(mx))
            if nees:
                out3 = sum(1 for v in nees if v > 9.0)
                m = statistics.mean(nees)
                print('INFO mean normalised error squared per axis: %.3f; beyond 3 sigma: %d of %d' % (m, out3, len(nees)))
                c.check(out3 <= 0.01 * len(nees) and m <= 2.0,
                        'published sigma honest: %d of %d beyond 3 sigma (<= 1 %%), mean NEES per axis %.3f <= 2' % (out3, len(nees), m))
            else:
                c.check(False, 'published sigma honest: no sigma > 0 in the settled flight')
        c.check(all(k['status']['Mode'] == 2 for k in complete if k['t'] > gyro_t[-1] - 1.0 and k['t'] <= gyro_t[-1]), 'NAVIGATE at the end of the run')
        judge_slips(c, complete, probe, 'the run')
        try:
            print('INFO cyclictest (same UML session): ' + ' '.join(open(a.out + '/cyclictest.txt').read().split()))
        except FileNotFoundError:
            c.check(False, 'cyclictest output present')

    if a.scenario == 'faults':
        judge_slips(c, complete, platform_reference(c, a.out, complete), 'the faults')
        c.check(int(fw['bad_crc']) == int(sim['crc']), 'every bad CRC counted (%s sent, %s counted)' % (sim['crc'], fw['bad_crc']))
        c.check(int(fw['bad_dlc']) == int(sim['dlc']), 'every wrong DLC counted (%s sent, %s counted)' % (sim['dlc'], fw['bad_dlc']))
        # Frames that pass CRC/DLC but carry NaN (raw -32768) or > 300 deg/s, counted from the log.
        n_inv, prev_seq = 0, None
        for t, d in gyro:
            if len(d) != 8 or d[7] != crc8(1, d[:7]): continue
            v = decode(ids[G], d)
            if v['GyroSeq'] != prev_seq and not valid(d): n_inv += 1
            prev_seq = v['GyroSeq']
        c.check(int(fw['invalid']) >= n_inv > 0, 'NaN/saturated samples rejected as invalid (%d on the bus, %s rejected)' % (n_inv, fw['invalid']))
        c.check(int(fw['sequence']) >= int(sim['dup']), 'duplicates rejected by sequence (%s sent, %s rejected)' % (sim['dup'], fw['sequence']))
        c.check(int(fw['gaps']) >= int(sim['gap']), 'sequence gaps counted (%s made, %s counted)' % (sim['gap'], fw['gaps']))
        seen = 0
        for k in complete: seen |= int(k['status']['Health'])
        for bit, name in ((4, 'transport_error'), (3, 'sequence_error'), (12, 'invalid_sample'), (0, 'sensor_silent')):
            c.check(seen >> bit & 1, 'health bit %d (%s) reported in the status frame' % (bit, name))
        rej = [k['counters']['RejectedSamples'] for k in complete]
        c.check(rej == sorted(rej) and rej[-1] >= int(sim['nan']) + int(sim['sat']), 'RejectedSamples counter in the status frames rises to %d' % rej[-1])
        # Silence: DEGRADED during it, NAVIGATE again within 1 s of data returning.
        deg = [k['t'] for k in complete if k['status']['Mode'] == 3]
        c.check(len(deg) > 0, 'DEGRADED reported during the silence (%d ticks)' % len(deg))
        if deg:
            # first DEGRADED episode (the one at the very end is the sensor stopping)
            back = [k['t'] for k in complete if k['t'] > deg[0] and k['status']['Mode'] == 2]
            resumed = [t for t in gyro_t if t > deg[0]]
            c.check(back and resumed and back[0] - resumed[0] <= 1.0, 'NAVIGATE again %.3f s after data returned' % ((back[0] - resumed[0]) if back and resumed else -1))

    if a.scenario == 'flood':
        tx0, tx1 = (int(x) for x in open(a.out + '/vcan0_tx_packets.txt').read().split())
        own = len(frames)  # protocol frames (logged)
        fl = tx1 - tx0 - own
        print('INFO flood: sim sent %s frames (tx_full %s); vcan0 carried %d frames beyond the %d protocol frames' % (sim['flood'], sim['tx_full'], fl, own))
        c.check(int(sim['flood']) >= 5 * 3900 and fl >= int(sim['flood']) - 10, 'flood at >= 4000 frames/s (500 kbit/s bus capacity) for 5 s on the bus')
        c.check(int(fw['samples']) == int(sim['sent']), 'every gyro sample processed during the flood (%s of %s read by the executive)' %
                (fw['samples'], sim['sent']))
        probe = platform_reference(c, a.out, complete)
        vg = [t for t, d in gyro if valid(d)]
        check_within_period(c, vg, sensor_on_time(vg), complete, probe, int(fw['slips']))
        c.check(int(fw['unknown_id']) == 0, 'flood stopped by the kernel filter (unknown_id %s)' % fw['unknown_id'])
        judge_slips(c, complete, probe, 'the flood')
        if lat: print('INFO latency max %.3f ms during the flood' % (max(lat) * 1e3))

    if a.scenario == 'qemu':
        err = open(a.out + '/fw.err').read()
        c.check('kernel filter no (user space)' in err, 'qemu-user refused CAN_RAW_FILTER: user-space filter in use')
        c.check('timestamps us' in err or 'timestamps clock' in err, 'qemu-user refused SO_TIMESTAMPNS: fallback timestamps in use')
        # Under qemu-user inside UML the emulated firmware can start, or drain
        # its socket, a little after the sensor's first frames (seen: 334 of
        # 350 once in a CI-like run); what this scenario proves is the
        # fallbacks, so it asks for at least 90 %, and prints the count.
        c.check(int(fw['samples']) >= 0.9 * int(sim['sent']),
                'at least 90 %% of the gyro samples processed under emulation (%s of %s)' % (fw['samples'], sim['sent']))
        c.check(int(fw['commands']) == 1, 'lift-off command received')
        c.check(any(k['status']['Mode'] == 2 for k in complete), 'NAVIGATE reached')

    if a.scenario == 'updown':
        ev = dict(l.split() for l in open(a.out + '/events.txt'))
        add = float(ev['add'])
        up = float(ev['up'])
        after_up = [k for k in complete if up + 0.5 < k['t'] < float(ev['del'])]
        after_add = [k for k in complete if k['t'] > add + 1.0]
        c.check(len(after_up) > 25, 'publishing resumed after ip link up (%d ticks)' % len(after_up))
        c.check(len(after_add) > 25, 'publishing resumed after ip link del/add (%d ticks)' % len(after_add))
        c.check(any(k['sigma']['EstimateValid'] == 1 and k['status']['Mode'] == 2 for k in after_add), 'valid NAVIGATE estimates after re-add')
        c.check(int(fw['down_events']) >= 1 and int(fw['reopens']) >= 1, 'down (%s) and reopen (%s) counted' % (fw['down_events'], fw['reopens']))
        seen = 0
        for k in complete: seen |= int(k['status']['Health'])
        c.check(seen >> 8 & 1 or seen >> 7 & 1, 'bus_down/tx_error reported in the status frame after recovery')

    if a.replay_frames:
        replay_check(c, dbc, a.out + '/run.log', a.replay_frames, a.replay_report, gyro_t)
    c.summary(a.scenario)
    return 1 if c.failed else 0

if __name__ == '__main__':
    sys.exit(main())
