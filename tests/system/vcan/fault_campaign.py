#!/usr/bin/python3
"""Fault campaign on vcan: the table (tests/system/vcan/fault_campaign.toml) drives
the runs and the checks, and is printed as the README's Markdown table with
each row's measured reaction.

  fault_campaign.py plan  TABLE OUT_DIR                 writes OUT_DIR/plan.tsv for the guest
  fault_campaign.py check TABLE OUT_DIR --dbc bins.dbc [--markdown F]
      checks every row (one PASS/FAIL line per check), prints the Markdown
      table (and writes it to F); exit 1 when any row failed.

Everything is judged from the firmware's own outputs (its final counters line,
BinsStatus Mode/Health and BinsCounters in the candump log, decoded through
the DBC by analyze_run.py's independent parser) against what the sim says it
did (its final line and its 'inject' lines) and the guest's event times."""
import argparse, os, re, sys, tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import analyze_run as ar  # noqa: E402  (DBC parser, CRC, log reader)
import platform_stalls as ps  # noqa: E402

HEALTH = ["sensor_silent", "rejecting", "outlier_rejected", "sequence_error", "transport_error", "overrun",
          "slip", "tx_error", "bus_down", "filter_reopened", "not_aligned", "schedule_stale", "invalid_sample",
          "filter_fault", "dropped_frames", "tle_stale", "manoeuvre", "restarted"]  # firmware/include/bins/core/mode.hpp, the DBC's Health comment
NAVIGATE, ALIGN, DEGRADED = 2, 1, 3
CMD_ID = 0x300


def load(table):
    with open(table, 'rb') as f:
        t = tomllib.load(f)
    camp = t['campaign']
    rows = []
    for r in t['row']:
        r = dict(r)
        r.setdefault('pad_s', camp['pad_s'])
        r.setdefault('duration_s', camp['duration_s'])
        r.setdefault('inject', '')
        r.setdefault('actions', [])
        r.setdefault('commands', [])
        r.setdefault('health', [])
        r.setdefault('health_any', [])
        r.setdefault('no_health', [])
        for b in r['health'] + r['health_any'] + r['no_health']:
            assert b in HEALTH, '%s: unknown health bit %s' % (r['id'], b)
        rows.append(r)
    return camp, rows


def command_frame(what, code):
    """A malformed BinsCommand (DBC: DLC 4, CmdKey 0xB1, CmdCodeInv = ~CmdCode, CRC data id 0x04)."""
    key, inv = 0xB1, (~code) & 0xFF
    if what == 'key': key = 0xB2
    if what == 'inv': inv = 0xFF
    body = bytes([code, key, inv])
    crc = ar.crc8(4, body)
    if what == 'crc': crc ^= 0xFF
    data = body + bytes([crc])
    if what == 'dlc': data = data[:3]
    assert what in ('key', 'inv', 'crc', 'dlc', 'code'), what
    return '%03X#%s' % (CMD_ID, data.hex().upper())


def plan(a):
    camp, rows = load(a.table)
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, 'plan.tsv'), 'w') as f:
        for r in rows:
            acts = list(r['actions']) + ['%.3f send %s' % (c['t'], command_frame(c['what'], c['code']))
                                         for c in r['commands']]
            acts.sort(key=lambda s: float(s.split()[0]))
            f.write('\t'.join([r['id'], '%g' % r['pad_s'], '%g' % r['duration_s'], r['inject'] or '-',
                               ';'.join(acts) or '-']) + '\n')
    return 0


def parse_final(path, prefix):
    try:
        return ar.final_counters(path, prefix)
    except FileNotFoundError:
        return None


def ticks_of(frames, ids):
    G, R, SG, ST, CN = (ids[n] for n in ('GyroSample', 'BinsRate', 'BinsSigma', 'BinsStatus', 'BinsCounters'))
    by = {m['id']: m for m in ids['_msgs'].values()}
    ticks, cur, gyro = [], None, []
    for t, _, cid, data, _ in frames:
        if cid == G:
            gyro.append((t, data))
        elif cid == R:
            cur = {'t': t}
            ticks.append(cur)
        elif cid in (SG, ST, CN) and cur is not None:
            cur[{SG: 'sigma', ST: 'status', CN: 'counters'}[cid]] = ar.decode(by[cid], data)
    return [k for k in ticks if 'sigma' in k and 'status' in k and 'counters' in k], gyro


class Row:
    def __init__(self, r):
        self.r, self.ok, self.lines, self.measured = r, True, [], []

    def check(self, ok, what):
        self.lines.append(('PASS ' if ok else 'FAIL ') + self.r['id'] + ': ' + what)
        self.ok &= bool(ok)


def no_new_sample(ticks, gyro, i):
    """No gyro frame on the bus between tick i-1 and tick i."""
    return not any(ticks[i - 1]['t'] < t <= ticks[i]['t'] for t, _ in gyro)


def late_sample(ticks, gyro, i, probe):
    """Tick i had no sample since tick i-1 while the stall probe saw the guest
    stalled (>= OTHER_ALLOW_S) in between, and the next frame continues the
    gyro sequence: its sample came late (the sensor sim, in the same guest,
    held up), it was not missing (an injected silence or gap skips sequence
    numbers)."""
    if not no_new_sample(ticks, gyro, i): return False
    t0, t1 = ticks[i - 1]['t'], ticks[i]['t']
    b = [d for t, d in gyro if t <= t0 and len(d) == 8]
    n = [d for t, d in gyro if t > t1 and len(d) == 8]
    return (bool(b) and bool(n) and (n[0][6] - b[-1][6]) % 256 == 1 and
            probe.covered(t0, t1) >= ps.OTHER_ALLOW_S)


def missing_on_bus(gyro, t_from, t_to, period_s):
    """Samples missing on the bus in [t_from, t_to]: the longest gap between
    consecutive gyro frames there, in periods, less one."""
    gt = [t for t, _ in gyro if t_from <= t <= t_to]
    return max((round((b - a) / period_s) - 1 for a, b in zip(gt, gt[1:])), default=0)


def check_row(r, camp, d, dbc, probe):
    row = Row(r)
    ids = {n: m['id'] for n, m in dbc.items()}
    ids['_msgs'] = dbc
    fw = parse_final(d + '/fw.err', 'bins-fw:')
    sim = parse_final(d + '/sim.err', 'bins-gyro-sim:')
    rc = lambda n: open(d + '/' + n).read().strip() if os.path.exists(d + '/' + n) else '?'
    row.check(rc('fw.rc') == '0' and fw is not None, 'bins-fw exited 0 on SIGTERM with a final counters line')
    row.check(rc('sim.rc') == '0' and sim is not None, 'bins-gyro-sim ran to the end')
    if fw is None or sim is None or not os.path.exists(d + '/run.log'):
        row.measured.append('no run')
        return row
    fwi = {k: int(v) for k, v in fw.items() if re.fullmatch(r'\d+', v)}
    simi = {k: int(v) for k, v in sim.items() if re.fullmatch(r'\d+', v)}
    frames = [f for f in ar.read_log(d + '/run.log') if not f[4]]
    ticks, gyro = ticks_of(frames, ids)
    events = {}
    for line in open(d + '/events.txt'):
        p = line.split()
        events.setdefault(p[0], float(p[1]))
    injects = [float(m[1]) for m in re.finditer(r'inject \S+ sample=\d+ seq=\d+ unix_s=(\S+)', open(d + '/sim.err').read())]
    lift = next((t for t, _, cid, data, _ in frames
                 if cid == ids['BinsCommand'] and len(data) == 4 and data[0] == 1 and data[1] == 0xB1
                 and data[2] == 0xFE and data[3] == ar.crc8(4, data[:3])), None)
    row.check(lift is not None and fwi['commands'] == 1, 'the genuine lift-off accepted (commands %s)' % fw['commands'])
    if lift is None or not ticks or not gyro:
        row.measured.append('no lift-off / no ticks')
        return row
    # Fault time: the one-shot's (the sim's inject line), else the first guest action.
    first_act = min((v for k, v in events.items() if k != 'send'), default=None)
    tf = injects[0] if injects else first_act
    if tf is None and r['commands']:
        tf = min(v for k, v in events.items())
    if r['inject'].startswith('flood'):
        m = re.match(r'flood:([\d.]+)\+', r['inject'])
        tf = gyro[0][0] + float(m[1])
    row.check(tf is not None, 'fault time known')
    if tf is None: return row

    # Counters: the listed ones as specified, every other quiet one 0.
    want = dict(r['counters'])
    for q in camp['quiet']:
        want.setdefault(q, camp['baseline'].get(q, 0))
    got = []
    # Slips and overruns are the platform's when the stall probe beside the run
    # stalled with each of them (then so are the slip/overrun health bits).
    platform = {}
    for k, name in (('slips', 'Slips'), ('overruns', 'Overruns')):
        ev = ps.judge(ticks, probe, name)
        platform[k] = (ev, fwi[k] > 0 and sum(e.n for e in ev) == fwi[k] and all(e.ok for e in ev))
    for k, v in want.items():
        have = fwi.get(k)
        if k in ('slips', 'overruns') and v == 0 and have:
            ev = platform[k][0]
            un = [e for e in ev if not e.ok]
            row.check(platform[k][1],
                      '%s %d, each with a platform stall beside it (unexplained: %s)' %
                      (k, have, ['%+.3f s after the fault: %s' % (e.t - tf, e) for e in un]))
            got.append('%s %d (platform stalls beside)' % (k, have))
            continue
        if isinstance(v, int):
            ok = have == v; spec = '%d' % v
        elif v.startswith('=sim.'):
            ok = have == simi[v[5:]]; spec = '= sim %s (%d)' % (v[5:], simi[v[5:]])
        elif v.startswith('>='):
            ok = have is not None and have >= int(v[2:]); spec = v
        else:
            raise ValueError(v)
        if not ok or k in r['counters'] and have or have != camp['baseline'].get(k, 0):
            got.append('%s %s' % (k, have))
        row.check(ok, 'counter %s = %s (spec %s)' % (k, have, spec))
    # Every frame the sim sent is accounted for by the firmware. After an
    # interface is re-added, frames the sim sends before the firmware's next
    # reopen attempt (reopen_interval_s) have no receiver: they must show up
    # as sequence gaps (gaps = sim tx_down + unreceived), at most `unbound_max`.
    sent = simi['sent'] + simi['dup']
    acct = fwi['samples'] + fwi['bad_crc'] + fwi['bad_dlc'] + fwi['rx_dropped']
    unrecv = sent - acct
    ok = unrecv == 0 if 'unbound_max' not in r else \
        0 <= unrecv <= r['unbound_max'] and fwi['gaps'] == simi['tx_down'] + unrecv
    row.check(ok, 'frames sent by the sim %d = samples %d + bad_crc %d + bad_dlc %d + rx_dropped %d%s' %
              (sent, fwi['samples'], fwi['bad_crc'], fwi['bad_dlc'], fwi['rx_dropped'],
               '' if 'unbound_max' not in r else ' + %d sent before the firmware re-bound (<= %d; gaps %d = sim tx_down %d + %d)' %
               (unrecv, r['unbound_max'], fwi['gaps'], simi['tx_down'], unrecv)))
    if unrecv: row.measured.append('%d frame(s) sent before the firmware re-bound, counted as gaps' % unrecv)
    last = ticks[-1]['counters']
    row.check(last['RejectedSamples'] == fwi['rejected'] and last['DroppedFrames'] == fwi['rx_dropped'] and
              last['Slips'] == fwi['slips'],
              'BinsCounters on the bus agree with the final line (rejected %d, dropped %d, slips %d)' %
              (last['RejectedSamples'], last['DroppedFrames'], last['Slips']))

    flight = [k for k in ticks if k['t'] > lift + 0.5 and k['t'] <= gyro[-1][0]]
    # Health window: from the fault to health_window_s after its end (the
    # lost samples, or the recovery action).
    w_end = tf + camp['period_s'] * int(str(r['lost']).lstrip('>='))
    if 'recover_from' in r: w_end = max(w_end, events[r['recover_from']])
    win = [k for k in ticks if tf - 0.05 <= k['t'] <= w_end + camp['health_window_s']]
    seen_win = 0
    for k in win: seen_win |= int(k['status']['Health'])
    seen_flight = 0
    for k in flight: seen_flight |= int(k['status']['Health'])
    bits = lambda w: [HEALTH[i] for i in range(len(HEALTH)) if w >> i & 1 and HEALTH[i] != 'not_aligned']
    for b in r['health']:
        row.check(seen_win >> HEALTH.index(b) & 1, 'health %s reported within the window' % b)
    if r['health_any']:
        row.check(any(seen_flight >> HEALTH.index(b) & 1 for b in r['health_any']),
                  'health %s reported' % ' or '.join(r['health_any']))
    for b in r['no_health']:
        theirs = b in ('slip', 'overrun') and platform[b + 's'][1]
        row.check(theirs or not seen_flight >> HEALTH.index(b) & 1, 'health %s never reported in flight%s' %
                  (b, ' but for the platform\'s %s above' % (b + 's') if theirs else ''))
    if bits(seen_win):
        row.measured.append('Health ' + ', '.join(bits(seen_win)))

    # No estimate marked valid from bad samples only (all ticks).
    def valid_gyro(data): return ar.valid_gyro(dbc['GyroSample'], data)
    bad = ar.valid_from_bad_only(ticks, gyro, dbc['GyroSample'])
    row.check(bad == 0, 'no estimate marked valid from bad samples only (%d)' % bad)
    # Estimate outage: tick slots between the last valid estimate before the
    # fault and the first one after it. The outage begins at the first
    # invalid tick from the fault on (a tick published after the fault time
    # behind a platform stall may still carry pre-fault data). Slots are
    # counted from the firmware's own counters, not from publish times, which
    # a stall shifts: ticks run = StatusCounter difference (4 bits, the wrap
    # resolved by the time between the two), plus the slots skipped (Slips).
    # Slips there that the stall probe explains (checked above) are the
    # platform's, and may cost a slot's estimate each: allowed on top of the
    # spec. Rows losing ">=N" (the interface gone: nothing published) count
    # by time.
    lost = r['lost']
    P = camp['period_s']
    platform_slips = 0
    if not isinstance(lost, int):
        before = [k['t'] for k in ticks if k['t'] < tf and k['sigma']['EstimateValid'] == 1]
        after = [k['t'] for k in ticks if k['t'] > tf and k['sigma']['EstimateValid'] == 1]
        outage = round((after[0] - before[-1]) / P) - 1 if before and after else -1
        t_after = after[0] if after else None
    else:
        i0 = next((i for i, k in enumerate(ticks)
                   if tf - P / 2 < k['t'] <= tf + P * (lost + 8) and k['sigma']['EstimateValid'] != 1), None)
        valid = [i for i, k in enumerate(ticks) if k['sigma']['EstimateValid'] == 1]
        ib = max((i for i in valid if i0 is not None and i < i0), default=None)
        ia = min((i for i in valid if i0 is not None and i > i0), default=None)
        t_after = ticks[ia]['t'] if ia is not None else None
        if i0 is None:
            outage = 0
        elif ib is None or ia is None:
            outage = -1
        else:
            kb, ka = ticks[ib], ticks[ia]
            skipped = ka['counters']['Slips'] - kb['counters']['Slips']
            dc = (ka['status']['StatusCounter'] - kb['status']['StatusCounter']) % 16
            ran = dc + 16 * round(((ka['t'] - kb['t']) / P - skipped - dc) / 16)
            outage = ran - 1 + skipped
            if skipped and platform['slips'][1]: platform_slips = skipped
            # A tick inside it that had no new sample while the probe saw the
            # guest stalled (the sensor, in the same guest, was held up too:
            # its samples arrive in a burst after the stall) had nothing to
            # estimate from: the platform's as well.
            platform_slips += sum(1 for i in range(ib + 1, ia) if late_sample(ticks, gyro, i, probe))
    if isinstance(lost, int):
        ok = lost <= outage <= lost + platform_slips
        spec = ('%d (+ up to %d for the platform\'s slips and stalled sensor in it)' % (lost, platform_slips)
                if platform_slips else lost)
    else:
        # An interface action: the samples lost are those missing on the bus
        # (the longest gap between gyro frames across it), at least N of them
        # (the action took effect). On a loaded host the guest's actions land
        # late, each by its own amount: the gap is measured, not assumed.
        missing = missing_on_bus(gyro, tf - 2.0, t_after if t_after is not None else tf + 3.0, P)
        ok = missing >= int(lost[2:]) and outage >= missing
        spec = '>= the %d missing on the bus across it, and >= %s of them' % (missing, lost[2:])
    row.check(ok, 'estimate outage %d period(s) (spec: samples lost %s)' % (outage, spec))
    if not ok:  # the evidence beside it, so a failed run is diagnosable from its log
        near = [g[0] - tf for g in gyro if -0.2 <= g[0] - tf <= (t_after - tf if t_after is not None else 0.2) + 0.05]
        row.lines.append('INFO %s: gyro frames at (s from the fault): %s' % (r['id'], ' '.join('%+.3f' % x for x in near)))
        for k in ticks:
            if -0.25 <= k['t'] - tf <= 0.25 or (t_after is not None and abs(k['t'] - t_after) < 0.1):
                row.lines.append('INFO %s: tick at fault %+.3f s: valid %d, StatusCounter %d, Slips %d, Mode %s' % (
                    r['id'], k['t'] - tf, k['sigma']['EstimateValid'], k['status']['StatusCounter'],
                    k['counters']['Slips'], k['status']['Mode']))
    row.measured.append('no valid estimate for %d period(s)' % outage if outage else 'no estimate lost')
    modes = [k['status']['Mode'] for k in flight]
    if r['mode'] == 'navigate':
        ok = bool(modes) and all(m == NAVIGATE for m in modes)
        row.check(ok, 'NAVIGATE on every tick in flight (%d ticks)' % len(modes))
        row.measured.append('NAVIGATE throughout' if ok else 'modes %s' % sorted(set(modes)))
    elif r['mode'] == 'degraded':
        # The first DEGRADED episode after the fault (the sensor stopping at
        # the end of the run makes another one).
        i0 = next((i for i, k in enumerate(ticks) if k['t'] >= tf - 0.05 and k['status']['Mode'] == DEGRADED), None)
        row.check(i0 is not None, 'DEGRADED after the fault')
        if i0 is not None:
            i1 = next((i for i in range(i0, len(ticks)) if ticks[i]['status']['Mode'] == NAVIGATE), None)
            t_from = events[r['recover_from']] if 'recover_from' in r else \
                next((t for t, dd in gyro if t > tf and valid_gyro(dd)), None)
            rec = ticks[i1]['t'] - t_from if i1 is not None and t_from is not None else None
            # The recovery is the firmware's time: what the stall probe saw
            # stalled in it (the whole guest stopped) is the platform's.
            stalled = probe.covered(t_from, t_from + rec) if rec is not None else 0.0
            row.check(rec is not None and rec - stalled <= r['recover_s'],
                      'NAVIGATE again %s s after %s (spec <= %.2f s%s)' %
                      ('%.3f' % rec if rec is not None else 'never', r.get('recover_from', 'data returned'),
                       r['recover_s'], ' + %.3f s the platform stalled in it' % stalled if stalled else ''))
            what = 'ip link ' + r['recover_from'] if 'recover_from' in r else 'data returned'
            row.measured.append('DEGRADED %.3f s after the fault (%d ticks published), NAVIGATE %s s after %s' %
                                (ticks[i0]['t'] - tf, (i1 if i1 is not None else len(ticks)) - i0,
                                 '%.3f' % rec if rec is not None else 'never', what))
            if 'recover_from' in r:
                # (the checks of the former vcan.e2e_updown) publishing resumed
                # Judged over the periods the run had left after the action,
                # which lands late on a busy host (its time is measured).
                # A tick with no sample on the bus since the one before it has
                # nothing to estimate from (the sensor, in the same guest, was
                # held up): it may publish no valid estimate, every other must.
                # Ticks skipped by slips (each judged against the stall probe
                # above) have nothing to publish.
                resumed = [k for k in ticks if t_from + 0.5 < k['t'] <= gyro[-1][0]]
                before = [k for k in ticks if k['t'] <= t_from + 0.5]
                skipped = resumed[-1]['counters']['Slips'] - before[-1]['counters']['Slips'] if resumed and before else 0
                periods = int((gyro[-1][0] - t_from - 0.5) / camp['period_s']) - skipped
                starved = [k for i, k in enumerate(ticks) if k in resumed and i > 0 and no_new_sample(ticks, gyro, i)]
                invalid = [k for k in resumed if k['sigma']['EstimateValid'] != 1]
                row.check(periods >= 12 and len(resumed) >= 0.8 * periods and
                          all(k['status']['Mode'] == NAVIGATE for k in resumed) and
                          all(k in starved for k in invalid),
                          'publishing resumed after ip link %s: %d ticks in the %d periods from 0.5 s after it to the '
                          'last sample, less %d slipped (>= 80 %%, >= 12 periods), all NAVIGATE, all '
                          'valid estimates but %d tick(s) '
                          'without a new sample (%d unexplained)' %
                          (r['recover_from'], len(resumed), periods, skipped, len(invalid),
                           len([k for k in invalid if k not in starved])))
            end = i1 if i1 is not None else len(ticks)
            other = [k['status']['Mode'] for k in flight if not ticks[i0]['t'] <= k['t'] < ticks[end - 1]['t'] + 0.001]
            row.check(all(m == NAVIGATE for m in other), 'NAVIGATE on every other tick in flight')
    elif r['mode'] == 'align':
        pre = [k['status']['Mode'] for k in ticks if k['t'] < lift]
        post = [k['status']['Mode'] for k in ticks if k['t'] > lift + 0.1 and k['t'] <= gyro[-1][0]]
        ok = bool(pre) and NAVIGATE not in pre and ALIGN in pre and post and all(m == NAVIGATE for m in post)
        row.check(ok, 'ALIGN until the genuine lift-off (%d ticks), NAVIGATE after (%d ticks)' % (len(pre), len(post)))
        row.measured.append('ALIGN until the genuine lift-off, NAVIGATE after' if ok else 'modes %s / %s' % (sorted(set(pre)), sorted(set(post))))

    if 'flood_frames_min' in r:
        tx0, tx1 = (int(x) for x in open(d + '/vcan0_tx_packets.txt').read().split())
        fl = tx1 - tx0 - len(frames)
        row.check(fl >= r['flood_frames_min'], 'flood on the bus: %d frames beyond the protocol frames (>= %d; sim sent %d)' %
                  (fl, r['flood_frames_min'], simi['flood']))
        row.measured.insert(0, '%d flood frames on vcan0; samples %d = sim sent %d' % (fl, fwi['samples'], simi['sent']))
    row.measured.insert(0, ', '.join(got) if got else 'no counter moved')
    if r['actions']:
        row.measured.append('slips %d, overruns %d, longest cycle %s ms' % (fwi['slips'], fwi['overruns'], fw['max_cycle_ms']))
    return row


def check(a):
    camp, rows = load(a.table)
    dbc = ar.parse_dbc(a.dbc)
    probe = ps.read_probe(os.path.join(a.out, 'probe.txt'))
    fw_err = ''.join(open(p).read() for p in (os.path.join(a.out, r['id'], 'fw.err') for r in rows) if os.path.exists(p))
    logs = [os.path.join(a.out, r['id'], 'run.log') for r in rows]
    times = [f[0] for p in (logs[0], logs[-1]) if os.path.exists(p) for f in ar.read_log(p)]
    premise = ps.premise(probe, fw_err, ps.fw_priority(open(os.path.join(a.out, 'fw.toml')).read()),
                         [{'t': min(times)}, {'t': max(times)}] if times else [])
    for ok, what in premise:
        print(('PASS ' if ok else 'FAIL ') + what)
    if not all(ok for ok, _ in premise): return 1
    print('INFO stall probe beside the campaign: %d late wake-ups, %.1f s stalled in all, longest %.1f ms' %
          (len(probe.spikes), sum(b - a_ for a_, b in probe.stalls), probe.max_s * 1e3))
    results = [check_row(r, camp, os.path.join(a.out, r['id']), dbc, probe) for r in rows]
    # A CI log keeps the head and the tail of a long output: the failed checks
    # and their evidence come first, then every check.
    for res in results:
        if not res.ok:
            print('\n'.join(l for l in res.lines if not l.startswith('PASS ')))
    for res in results:
        print('\n'.join(res.lines))
    md = ['| # | fault | injected | specified reaction | measured | |', '|---|---|---|---|---|---|']
    for i, (r, res) in enumerate(zip(rows, results), 1):
        inj = r['inject'] or ', '.join(r['actions']) or ('%d commands (cansend)' % len(r['commands']))
        md.append('| %d | %s | `%s` | %s | %s | %s |' % (i, r['fault'], inj, r['reaction'], '; '.join(res.measured),
                                                        'pass' if res.ok else '**FAIL**'))
    text = '\n'.join(md) + '\n'
    print('\n' + text)
    if a.markdown:
        open(a.markdown, 'w').write(text)
    failed = [r['id'] for r, res in zip(rows, results) if not res.ok]
    print('fault campaign: %d of %d rows passed%s' % (len(rows) - len(failed), len(rows),
                                                        '; failed: ' + ' '.join(failed) if failed else ''))
    for r, res in zip(rows, results):
        if not res.ok:
            print('\n'.join(l for l in res.lines if l.startswith('FAIL ')))
    return 1 if failed else 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('cmd', choices=['plan', 'check'])
    ap.add_argument('table')
    ap.add_argument('out')
    ap.add_argument('--dbc')
    ap.add_argument('--markdown')
    a = ap.parse_args()
    return plan(a) if a.cmd == 'plan' else check(a)


if __name__ == '__main__':
    sys.exit(main())
