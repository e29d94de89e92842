#!/usr/bin/python3
"""A ground/sensor client of bins-fw written against bins.dbc alone
(dbc_spec.py: canmatrix encodes and decodes, signals by name) and python-can
on SocketCAN: no project code. Inside UML (dbc_client_guest.sh):

  dbc_client.py run OUT_DIR --dbc bins.dbc [--iface vcan0] [--seed N]
      a rate gyro at 25 Hz on absolute deadlines (GyroSample: rates = truth +
      a turn-on bias + white noise, sequence +1 mod 2^width, CRC), the
      lift-off command (BinsCommand: code by its VAL_ label, key from the
      signal's [min|max], inverted code, CRC) after the pad phase, and every
      frame bins-fw publishes read back; all of it in OUT_DIR/client.jsonl.
  dbc_client.py check OUT_DIR --dbc bins.dbc
      one PASS/FAIL line per check (host side).

The truth is unknown to bins-fw (its flight filter knows only the [program]):
still on the pad, then a step on every axis at lift-off and one on z later;
the estimates must follow it, which they can only do from the client's frames."""
import argparse
import json
import os
import random
import re
import statistics
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dbc_spec  # noqa: E402

PERIOD_S = 0.04
PAD_S = 8.0                          # alignment on the pad (bias observable)
FLIGHT_S = 14.0
STEP_S = 7.0                         # flight time of the second step
RATES = [(0.30, -0.40, -0.59),       # truth from lift-off, deg/s
         (0.30, -0.40, -0.11)]       # from STEP_S
BIAS_DPS = (0.012, -0.010, 0.008)    # turn-on bias (within the 0.015 deg/s prior)
NOISE_DPS = 0.2                      # white noise per sample
SETTLE_S = 3.0                       # after each step: the filter's convergence
AXES = 'XYZ'


def truth(flight_s, rates=RATES, step_s=STEP_S):
    if flight_s is None: return (0.0, 0.0, 0.0)
    return tuple(rates[0] if flight_s < step_s else rates[1])


def run(a):
    import can
    p = dbc_spec.Protocol(a.dbc)
    gyro, cmd = p.frame('GyroSample'), p.frame('BinsCommand')
    seq_sig = p.signal(gyro, 'GyroSeq')
    code_sig = p.signal(cmd, 'CmdCode')
    key_sig = p.signal(cmd, 'CmdKey')
    liftoff = p.value_of(code_sig, 'LIFTOFF')
    command = p.encode(cmd, {'CmdCode': liftoff, 'CmdKey': int(key_sig.min),
                             'CmdCodeInv': (~liftoff) & ((1 << p.signal(cmd, 'CmdCodeInv').size) - 1)})
    rx_ids = {f.arbitration_id.id: f for f in p.db.frames if 'BINS' in f.transmitters}
    rng = random.Random(a.seed)
    out = open(os.path.join(a.out, 'client.jsonl'), 'w')

    def log(**kw):
        out.write(json.dumps(kw) + '\n')

    def receive(m):
        f = rx_ids.get(m.arbitration_id)
        if f is None or m.is_error_frame: return
        data = bytes(m.data)
        ok_len = len(data) == f.size
        sig = {n: float(v) for n, (_, v) in p.decode(f, data).items()} if ok_len else {}
        log(dir='rx', t=m.timestamp, frame=f.name, sig=sig, dlc_ok=ok_len, crc_ok=ok_len and p.crc_ok(f, data))

    bus = can.Bus(interface='socketcan', channel=a.iface)
    n_pad, n = int(a.pad_s / PERIOD_S), int((a.pad_s + a.flight_s) / PERIOD_S)
    log(dir='info', pad_s=a.pad_s, flight_s=a.flight_s, step_s=STEP_S, rates=RATES, bias=BIAS_DPS, noise=NOISE_DPS,
        period_s=PERIOD_S, seed=a.seed)
    t0 = time.monotonic() + 0.2
    for k in range(n + int(0.5 / PERIOD_S)):
        deadline = t0 + k * PERIOD_S
        while True:
            rem = deadline - time.monotonic()
            if rem <= 0: break
            m = bus.recv(timeout=rem)
            if m is not None: receive(m)
        if k >= n: continue                       # listen a little after the last sample
        flight_s = (k - n_pad) * PERIOD_S if k >= n_pad else None
        w = truth(flight_s)
        meas = [w[i] + BIAS_DPS[i] + rng.gauss(0.0, NOISE_DPS) for i in range(3)]
        phys = {'Gyro%s_dps' % ax: meas[i] for i, ax in enumerate(AXES)}
        phys['GyroSeq'] = k % (1 << seq_sig.size)
        data = p.encode(gyro, phys)
        bus.send(can.Message(arbitration_id=gyro.arbitration_id.id, data=data, is_extended_id=False))
        log(dir='tx', t=time.time(), frame='GyroSample', k=k, truth=w, meas=meas)
        if k == n_pad:
            bus.send(can.Message(arbitration_id=cmd.arbitration_id.id, data=command, is_extended_id=False))
            log(dir='tx', t=time.time(), frame='BinsCommand', k=k, data=command.hex())
    bus.shutdown()
    out.close()
    return 0


def final_counters(path):
    for line in open(path):
        if line.startswith('bins-fw: final'):
            return {k: int(v) for k, v in re.findall(r'(\w+)=(\d+)\b', line)}
    return None


def check(a):
    fails = []

    def chk(ok, what):
        print(('PASS ' if ok else 'FAIL ') + what)
        if not ok: fails.append(what)

    p = dbc_spec.Protocol(a.dbc)
    mode_sig = p.signal(p.frame('BinsStatus'), 'Mode')
    ALIGN, NAVIGATE = p.value_of(mode_sig, 'ALIGN'), p.value_of(mode_sig, 'NAVIGATE')
    rc = lambda n: open(os.path.join(a.out, n)).read().strip() if os.path.exists(os.path.join(a.out, n)) else '?'
    fw = final_counters(os.path.join(a.out, 'fw.err'))
    chk(rc('client.rc') == '0', 'the DBC client ran to the end (rc %s)' % rc('client.rc'))
    chk(rc('fw.rc') == '0' and fw is not None, 'bins-fw exited 0 on SIGTERM with a final counters line')
    if fw is None or not os.path.exists(os.path.join(a.out, 'client.jsonl')): return 1
    recs = [json.loads(l) for l in open(os.path.join(a.out, 'client.jsonl'))]
    info = next(r for r in recs if r['dir'] == 'info')
    sent = [r for r in recs if r['dir'] == 'tx' and r['frame'] == 'GyroSample']
    lift = next(r['t'] for r in recs if r['dir'] == 'tx' and r['frame'] == 'BinsCommand')

    # Counters: every frame the client sent reached the executive, none rejected by transport or sequence.
    chk(fw['samples'] == len(sent) and fw['accepted'] + fw['rejected'] == fw['samples'],
        'bins-fw processed every gyro frame the client sent (%d of %d; accepted %d + rejected %d)' %
        (fw['samples'], len(sent), fw['accepted'], fw['rejected']))
    chk(fw['bad_crc'] == fw['bad_dlc'] == fw['sequence'] == fw['gaps'] == fw['invalid'] == 0 and fw['rejected'] <= 1,
        'the client\'s CRC, DLC, sequence and values accepted (bad_crc %d, bad_dlc %d, sequence %d, gaps %d, invalid %d; '
        'rejected %d: at most the first sample by the gate)' %
        (fw['bad_crc'], fw['bad_dlc'], fw['sequence'], fw['gaps'], fw['invalid'], fw['rejected']))
    chk(fw['commands'] == 1 and fw['commands_rejected'] == 0, 'the client\'s lift-off command accepted (commands %d, rejected %d)' %
        (fw['commands'], fw['commands_rejected']))

    # The firmware's frames, grouped per tick (BinsRate opens a tick).
    ticks, cur = [], None
    for r in recs:
        if r['dir'] != 'rx': continue
        if r['frame'] == 'BinsRate':
            cur = {'t': r['t']}; ticks.append(cur)
        if cur is not None and r['frame'] in ('BinsRate', 'BinsSigma', 'BinsStatus', 'BinsCounters'):
            cur[r['frame']] = r
    full = [k for k in ticks if all(n in k for n in ('BinsRate', 'BinsSigma', 'BinsStatus', 'BinsCounters'))]
    chk(len(full) >= len(ticks) - 1 and len(full) >= 0.95 * len(sent),
        'estimate ticks read back: %d (%d with all four frames) for %d samples sent' % (len(ticks), len(full), len(sent)))
    chk(all(k[n]['dlc_ok'] and k[n]['crc_ok'] for k in full for n in ('BinsRate', 'BinsSigma', 'BinsStatus', 'BinsCounters')),
        'every frame read back has the DBC\'s DLC and a valid CRC (BinsSigma, BinsStatus)')
    cnt = [k['BinsStatus']['sig']['StatusCounter'] for k in full]
    chk(all(k['BinsRate']['sig']['RateCounter'] == k['BinsSigma']['sig']['SigmaCounter'] == k['BinsStatus']['sig']['StatusCounter']
            for k in full) and all((b - a_) % 16 == 1 for a_, b in zip(cnt, cnt[1:])),
        'RateCounter = SigmaCounter = StatusCounter in every tick, +1 per tick (no tick lost while listening)')
    last = full[-1]['BinsCounters']['sig'] if full else {}
    # bins-fw runs on after the client's last read (no sample comes then, so
    # rejected and dropped cannot move, but a slip can: the host's).
    chk(last.get('RejectedSamples') == fw['rejected'] and last.get('DroppedFrames') == fw['rx_dropped'] and
        0 <= last.get('Slips', -1) <= fw['slips'],
        'BinsCounters read back agree with the final line (rejected %d = %d, dropped %d = %d, slips %d <= %d)' %
        (int(last.get('RejectedSamples', -1)), fw['rejected'], int(last.get('DroppedFrames', -1)), fw['rx_dropped'],
         int(last.get('Slips', -1)), fw['slips']))

    # Modes: ALIGN before the command, NAVIGATE after it until the client stopped.
    end = sent[-1]['t']
    pre = [k['BinsStatus']['sig']['Mode'] for k in full if sent[0]['t'] + 2.0 < k['t'] < lift]
    post = [k for k in full if k['t'] > lift]
    nav = next((k['t'] for k in post if k['BinsStatus']['sig']['Mode'] == NAVIGATE), None)
    flying = [k['BinsStatus']['sig']['Mode'] for k in post if nav is not None and nav <= k['t'] <= end]
    chk(pre and all(m == ALIGN for m in pre), 'ALIGN on the pad (%d ticks)' % len(pre))
    chk(nav is not None and nav - lift <= 0.2 and flying.count(NAVIGATE) >= 0.98 * len(flying),
        'NAVIGATE %.3f s after the lift-off command, on %d of %d ticks until the client stopped' %
        ((nav - lift) if nav else -1, flying.count(NAVIGATE), len(flying)))

    # Estimates against the client's truth, settled after each step.
    pad, step = info['pad_s'], info['step_s']
    t_lift = sent[int(pad / info['period_s'])]['t']
    windows = [(t_lift + SETTLE_S, t_lift + step), (t_lift + step + SETTLE_S, end)]
    err, z = [[] for _ in AXES], []
    for k in full:
        if k['BinsSigma']['sig']['EstimateValid'] != 1 or not any(a_ <= k['t'] <= b for a_, b in windows): continue
        w = truth(k['t'] - t_lift, info['rates'], step)
        for i, ax in enumerate(AXES):
            e = k['BinsRate']['sig']['Rate%s_dps' % ax] - w[i]
            err[i].append(e)
            z.append(abs(e) / max(k['BinsSigma']['sig']['Sigma%s_dps' % ax], 1e-4))
    n_set = min(len(e) for e in err)
    chk(n_set >= 0.75 * (sum(b - a_ for a_, b in windows) / info['period_s']),
        'settled estimates compared with the client\'s truth: %d per axis' % n_set)
    if n_set:
        mx = [max(abs(x) for x in e) for e in err]
        print('INFO settled error per axis (deg/s): mean %s, max |.| %s; mean (error / published sigma)^2 %.2f, max |error| / sigma %.2f' %
              (['%+.4f' % statistics.mean(e) for e in err], ['%.4f' % x for x in mx], statistics.mean(x * x for x in z), max(z)))
        # A firmware that did not follow the client's frames would be off by
        # the steps (0.30 to 0.59 deg/s). The client's motion is not the
        # [program]: the flight filter takes each step through its manoeuvre
        # models and, until the bias and rate separate again, publishes a
        # larger sigma; what counts is that the error stays well under a step
        # and inside what sigma says.
        mz = statistics.mean(x * x for x in z)
        chk(max(mx) <= 0.20 and max(z) <= 4.5 and mz <= 2.0,
            'the estimates follow the client\'s rates: max |error| %.4f deg/s (<= 0.20, the smallest step 0.30), '
            'max |error| / published sigma %.2f (<= 4.5), mean (error / sigma)^2 %.2f (<= 2)' % (max(mx), max(z), mz))
    print('dbc_client: %s' % ('%d check(s) failed' % len(fails) if fails else 'all checks passed'))
    return 1 if fails else 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('cmd', choices=['run', 'check'])
    ap.add_argument('out', nargs='?')
    ap.add_argument('--dbc', required=True)
    ap.add_argument('--iface', default='vcan0')
    ap.add_argument('--seed', type=int, default=3)
    ap.add_argument('--pad-s', type=float, default=PAD_S)
    ap.add_argument('--flight-s', type=float, default=FLIGHT_S)
    a = ap.parse_args()
    return run(a) if a.cmd == 'run' else check(a)


if __name__ == '__main__':
    sys.exit(main())
