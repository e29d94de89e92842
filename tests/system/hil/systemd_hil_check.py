#!/usr/bin/python3
"""Judge one systemd session of the emulated flight computer
(toolchain/vm/session-systemd.sh, exported by run-vm.sh into RUN_DIR) on one
claim, from the evidence alone: the firmware's frames on the bus (candump,
decoded with the DBC), the unit's journal, `systemctl show` and
/proc/<pid>/status|stat snapshots, the session's phase marks.

  systemd_hil_check.py RUN_DIR --dbc bins.dbc TOPIC
  TOPIC: watchdog | crash | resume | stop | identity | journal | startup
Exit 0 when every check of the topic passes; one PASS/FAIL line per check.
Every topic writes RUN_DIR/systemd-report.md and systemd-metrics.txt (all
figures of the run: start-up, outages, restart times).

Clocks: frames and phase marks carry the guest's CLOCK_REALTIME; journal
entries carry it and CLOCK_MONOTONIC (their difference maps `systemctl show`
monotonic stamps and the kernel's start, monotonic 0); the console line
BINS-VM-CLOCK, stamped by the host when it arrives, maps guest realtime to
the host's clock since QEMU started (power-on)."""
import argparse, glob, gzip, json, os, re, statistics, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'vcan'))
from analyze_run import parse_dbc, decode, crc8, read_log, Checks  # noqa: E402

# Stated margins, sized for TCG on a shared 2-core host: the one-CPU guest
# runs 3-5x slower when other builds load the host. They catch a unit that
# does not restart, or restarts by another path (a TimeoutAbortSec wait adds
# 5 s, a start limit forever), not a slow emulator; the figures themselves
# go to the report. What each one covers:
REACT_MARGIN_S = 2.5   # systemd's reaction: timer slack, signal delivery, reaping, restart job, fork
                       # (measured 0.3-0.7 s on a quiet host, up to 1.7 s on an oversubscribed one)
START_LIMIT_S = 8.0    # process exec to its first valid estimate: sandbox set-up, bins-fw init
                       # (measured 0.5-1.5 s quiet, up to 5.9 s oversubscribed)
BOOT_LIMIT_S = 60.0    # QEMU start to the first valid estimate (measured 8.8-14 s quiet, 39 s oversubscribed)
RESUME_TICKS = 10      # valid estimates that must follow each restart before the next phase
ALIGN, NAVIGATE = 1, 2
HEALTH_NOT_ALIGNED, HEALTH_RESTARTED = 10, 17  # firmware/include/bins/core/mode.hpp


def load(run, dbc_path):
    dbc = parse_dbc(dbc_path)
    ids = {m['id']: m for m in dbc.values()}
    R, SG, ST = (dbc[n]['id'] for n in ('BinsRate', 'BinsSigma', 'BinsStatus'))
    # bus.log (for a human) is replaced atomically: the topics run as parallel
    # ctest tests, and one rewriting it in place truncated the file another
    # was reading (a topic then judged from a partial log).
    tmp = os.path.join(run, 'bus.log.%d' % os.getpid())
    with gzip.open(os.path.join(run, 'bus.log.gz'), 'rt') as f, open(tmp, 'w') as o:
        o.write(f.read())
    os.replace(tmp, os.path.join(run, 'bus.log'))
    ticks, cur = [], None
    for t, _, cid, data, ext in read_log(os.path.join(run, 'bus.log')):
        if ext:
            continue
        if cid == R:
            cur = {'t': t, 'counter': decode(ids[R], data)['RateCounter@raw']}
            ticks.append(cur)
        elif cid in (SG, ST) and cur is not None:
            d = decode(ids[cid], data)
            counter = d['SigmaCounter@raw' if cid == SG else 'StatusCounter@raw']
            ok = len(data) == 8 and data[7] == crc8(2 if cid == SG else 3, data[:7]) and counter == cur['counter']
            cur['sigma_ok' if cid == SG else 'status_ok'] = ok
            if cid == SG:
                cur['valid_flag'] = d['EstimateValid@raw']
            else:
                cur['mode'] = d['Mode@raw']
                cur['health'] = d['Health@raw']
    for k in ticks:
        k['valid'] = (k.get('sigma_ok') and k.get('status_ok') and k.get('valid_flag') == 1
                      and k.get('mode') in (ALIGN, NAVIGATE))
    events = {}
    for line in open(os.path.join(run, 'events.txt')):
        f = line.split()
        events[f[0]] = {'t': float(f[1]), 'pid': int(f[3]) if len(f) > 3 else None}
    with gzip.open(os.path.join(run, 'journal.json.gz'), 'rt') as f:
        journal = [json.loads(l) for l in f if l.strip()]
    for e in journal:
        e['t'] = int(e['__REALTIME_TIMESTAMP']) / 1e6
        e['mono'] = int(e['__MONOTONIC_TIMESTAMP']) / 1e6
        if isinstance(e.get('MESSAGE'), list):  # journald stores non-UTF-8 messages as byte arrays
            e['MESSAGE'] = bytes(e['MESSAGE']).decode('utf-8', 'replace')
    shows = {}
    for p in glob.glob(os.path.join(run, '*.show')):
        shows[os.path.basename(p)[:-5]] = dict(l.rstrip('\n').split('=', 1) for l in open(p) if '=' in l)
    status = {}
    for p in glob.glob(os.path.join(run, '*.status')):
        status[os.path.basename(p)[:-7]] = dict((l.split(':', 1)[0], l.split(':', 1)[1].strip()) for l in open(p) if ':' in l)
    stat = {}
    for p in glob.glob(os.path.join(run, '*.stat')):
        txt = open(p).read()
        stat[os.path.basename(p)[:-5]] = txt[txt.rindex(')') + 2:].split()  # fields from 3 (state) on
    mono_off = statistics.median(e['t'] - e['mono'] for e in journal)
    host_off = None
    for line in open(os.path.join(run, 'console.log')):
        m = re.match(r'^\[\s*([\d.]+)\] BINS-VM-CLOCK realtime=([\d.]+)', line)
        if m:
            host_off = float(m[1]) - float(m[2])
    multi_user = None
    with gzip.open(os.path.join(run, 'boot-journal.txt.gz'), 'rt') as f:
        for line in f:
            m = re.match(r'^\[\s*([\d.]+)\] .* Reached target multi-user.target', line)
            if m and multi_user is None:
                multi_user = float(m[1])
    memlock = {}
    for p in glob.glob(os.path.join(run, '*.limits')):
        m = re.search(r'^Max locked memory\s+(\S+)', open(p).read(), re.M)
        memlock[os.path.basename(p)[:-7]] = m[1] if m else None
    users = {l.split(':')[0]: l.rstrip('\n').split(':') for l in open(os.path.join(run, 'passwd'))}
    groups = {l.split(':')[0]: l.rstrip('\n').split(':') for l in open(os.path.join(run, 'group'))}
    failed = open(os.path.join(run, 'failed.txt')).read()
    return dict(ticks=ticks, events=events, journal=journal, shows=shows, status=status, stat=stat,
                mono_off=mono_off, host_off=host_off, multi_user=multi_user, users=users, groups=groups,
                failed=failed, memlock=memlock)


def usec(show, key):
    """A `systemctl show` duration (2s, 500ms, 1min 30s, infinity) in seconds."""
    v = show[key]
    if v == 'infinity':
        return float('inf')
    units = {'us': 1e-6, 'ms': 1e-3, 's': 1.0, 'min': 60.0, 'h': 3600.0}
    return sum(float(n) * units[u] for n, u in re.findall(r'([\d.]+)(us|ms|min|s|h)', v))


def first(seq, pred):
    return next((x for x in seq if pred(x)), None)


def msgs(d, pid=None, since=None, until=None, unit_only=False):
    out = []
    for e in d['journal']:
        if since is not None and e['t'] < since: continue
        if until is not None and e['t'] > until: continue
        if pid is not None and e.get('_PID') != str(pid): continue
        if unit_only and e.get('UNIT') != 'bins-fw.service': continue
        out.append(e)
    return out


def has_msg(d, pattern, **kw):
    return first(msgs(d, **kw), lambda e: re.search(pattern, e.get('MESSAGE', '')))


class Run:
    """The run's figures, each from the evidence (None when it is missing)."""

    def __init__(self, d):
        self.d = d
        ev, sh, ticks = d['events'], d['shows'], d['ticks']
        self.exec_t = {n: int(s['ExecMainStartTimestampMonotonic']) / 1e6 + d['mono_off']
                       for n, s in sh.items() if s.get('ExecMainStartTimestampMonotonic', '0') != '0'}
        t_boot = self.exec_t.get('boot', 0.0)
        self.first_valid_boot = first(ticks, lambda k: k['valid'] and k['t'] > t_boot)
        self.restarts = {}
        marks = sorted(e['t'] for e in ev.values())
        for name in ('wd', 'segv', 'abrt', 'flight'):
            if name not in ev or name + '.back' not in ev: continue
            tk, tx = ev[name]['t'], self.exec_t.get(name)
            # The frames before the new process's exec are the old process's
            # (systemd starts the new one only once the old one is gone); the
            # phase ends at the session's next mark after NAME.back.
            t_end = first(marks, lambda t: t > ev[name + '.back']['t']) or float('inf')
            split = tx if tx is not None else tk
            before = [k for k in ticks if k['t'] < split]
            after = [k for k in ticks if split < k['t'] < t_end]
            r = {'kill': tk, 'old_pid': ev[name]['pid'], 'new_pid': int(sh[name]['MainPID']) if name in sh else None,
                 'last_before': before[-1]['t'] if before else None,
                 'last_valid_before': first(reversed(before), lambda k: k['valid']),
                 'first_after': after[0]['t'] if after else None,
                 'first_valid_after': first(after, lambda k: k['valid']),
                 'valid_after': sum(1 for k in after if k['valid']),
                 'exec': tx}
            r['outage'] = r['first_after'] - r['last_before'] if r['first_after'] and r['last_before'] else None
            fv, lv = r['first_valid_after'], r['last_valid_before']
            r['valid_outage'] = fv['t'] - lv['t'] if fv and lv else None
            r['kill_to_exec'] = r['exec'] - tk if r['exec'] else None
            r['exec_to_valid'] = fv['t'] - r['exec'] if fv and r['exec'] else None
            r['invalid_after'] = sum(1 for k in after if not k['valid'] and (not fv or k['t'] >= fv['t']))
            self.restarts[name] = r
        wd = self.restarts.get('wd')
        if wd:
            m = has_msg(d, r'Watchdog timeout', since=wd['kill'], unit_only=True)
            wd['detect'] = m['t'] - wd['kill'] if m else None

    def figures(self):
        d, f = self.d, {}
        fv = self.first_valid_boot
        if fv:
            if d['host_off'] is not None:
                f['power_on_to_first_valid_s'] = fv['t'] + d['host_off']
            f['kernel_to_first_valid_s'] = fv['t'] - d['mono_off']
            if 'boot' in self.exec_t:
                f['service_start_to_first_valid_s'] = fv['t'] - self.exec_t['boot']
        if d['multi_user'] is not None:
            f['kernel_to_multi_user_s'] = d['multi_user']
        if 'boot' in self.exec_t:
            f['kernel_to_service_start_s'] = self.exec_t['boot'] - d['mono_off']
            ready = has_msg(d, r'^Started bins-fw.service', since=self.exec_t['boot'], unit_only=True)
            if ready:
                f['service_start_to_ready_s'] = ready['t'] - self.exec_t['boot']
        ev = d['events']
        bare = [ev[n + '.end']['t'] - ev[n]['t'] for n in ('bare1', 'bare2', 'bare3') if n in ev and n + '.end' in ev]
        if bare:
            f['bare_run_once_1_min_s'] = min(bare)
        ready = []
        for n, tx in self.exec_t.items():
            m = has_msg(d, r'^Started bins-fw.service', since=tx, unit_only=True)
            if m and m['t'] - tx < 30:
                ready.append(m['t'] - tx)
        if ready:
            f['service_exec_to_ready_min_s'], f['service_exec_to_ready_max_s'] = min(ready), max(ready)
        for name, r in self.restarts.items():
            for k in ('detect', 'kill_to_exec', 'outage', 'valid_outage', 'exec_to_valid'):
                if r.get(k) is not None:
                    f['%s_%s_s' % (name, k)] = r[k]
        return f


def write_report(run, d, fig, lims):
    names = {
        'power_on_to_first_valid_s': 'VM power-on (QEMU start) to the first valid estimate on the bus',
        'kernel_to_first_valid_s': 'kernel start (CLOCK_MONOTONIC 0) to the first valid estimate',
        'kernel_to_multi_user_s': 'kernel start to multi-user.target',
        'kernel_to_service_start_s': 'kernel start to bins-fw.service exec',
        'service_start_to_first_valid_s': 'bins-fw.service exec (boot) to the first valid estimate',
        'service_start_to_ready_s': 'bins-fw.service exec (boot) to READY=1 ("Started" in the journal)',
        'bare_run_once_1_min_s': 'bins-fw --once 1 run bare by the session (no unit, no sandbox): start to exit, best of 3',
        'service_exec_to_ready_min_s': 'bins-fw.service exec to READY=1, every start of the run: shortest',
        'service_exec_to_ready_max_s': 'bins-fw.service exec to READY=1, every start of the run: longest',
    }
    for n, what in (('wd', 'hung loop (SIGSTOP)'), ('segv', 'crash (SIGSEGV)'), ('abrt', 'crash (SIGABRT)'),
                    ('flight', 'crash in flight (SIGKILL 10 s after lift-off)')):
        names.update({
            n + '_detect_s': what + ': signal to systemd\'s "Watchdog timeout"',
            n + '_kill_to_exec_s': what + ': signal to the restarted process\'s exec',
            n + '_outage_s': what + ': outage on the bus (last estimate frame before, first after)',
            n + '_valid_outage_s': what + ': last valid estimate before to the first valid one after',
            n + '_exec_to_valid_s': what + ': restart (exec) to the first valid estimate',
        })
    with open(os.path.join(run, 'systemd-metrics.txt'), 'w') as m:
        for k, v in fig.items():
            m.write('%s %.3f\n' % (k, v))
    with open(os.path.join(run, 'systemd-report.md'), 'w') as o:
        o.write('# bins-fw under systemd on the emulated flight computer\n\n')
        o.write('Unit as the VM ran it: WatchdogSec=%s RestartSec=%s TimeoutAbortSec=%s WatchdogSignal=%s\n\n' % lims)
        o.write('| figure | s |\n|---|---|\n')
        for k, v in fig.items():
            o.write('| %s | %.3f |\n' % (names.get(k, k), v))


PREV_SNAPSHOT = {'wd': 'boot', 'segv': 'wd', 'abrt': 'segv', 'flight': 'abrt'}


def check_restart(c, d, run, name, sig_re, result, bound, bound_what):
    r = run.restarts.get(name)
    n_restarts = int(d['shows'].get(PREV_SNAPSHOT[name], {}).get('NRestarts', -9)) + 1
    c.check(r is not None and r['new_pid'] not in (None, 0, r['old_pid']),
            '%s: a new main process after the signal (old %s, new %s)' % (name, r and r['old_pid'], r and r['new_pid']))
    if r is None: return
    ex = has_msg(d, r'Main process exited, code=(killed|dumped), status=%s' % sig_re, since=r['kill'], unit_only=True)
    c.check(ex is not None, '%s: journal: main process exited, status=%s (%s)' % (name, sig_re, ex and ex['MESSAGE']))
    c.check(has_msg(d, r"Failed with result '%s'" % result, since=r['kill'], unit_only=True) is not None,
            "%s: journal: failed with result '%s'" % (name, result))
    c.check(has_msg(d, r'Scheduled restart job, restart counter is at %d' % n_restarts, since=r['kill'], unit_only=True) is not None
            and d['shows'][name].get('NRestarts') == str(n_restarts),
            '%s: Restart= restarted it (restart counter %d, NRestarts=%s)' % (name, n_restarts, d['shows'][name].get('NRestarts')))
    k2e = r['kill_to_exec']
    c.check(k2e is not None and k2e <= bound,
            '%s: signal to the new process\'s exec %s s <= %.1f s (%s)' % (name, k2e and '%.3f' % k2e, bound, bound_what))
    out, e2v = r['outage'], r['exec_to_valid']
    c.check(out is not None and out <= bound + START_LIMIT_S,
            '%s: outage on the bus %s s <= %.1f s (the bound above + %.1f s exec to first estimate)'
            % (name, out and '%.3f' % out, bound + START_LIMIT_S, START_LIMIT_S))
    c.check(e2v is not None and e2v <= START_LIMIT_S,
            '%s: restart (exec) to the first valid estimate %s s <= %.1f s' % (name, e2v and '%.3f' % e2v, START_LIMIT_S))
    # (a tick without a sample is not valid: under TCG on a busy host some are late)
    c.check(r['valid_after'] >= RESUME_TICKS,
            '%s: estimates valid again: %d valid ticks after the restart (>= %d), %d not valid after the first valid one'
            % (name, r['valid_after'], RESUME_TICKS, r['invalid_after']))


def topic_watchdog(c, d, run, lim):
    wds, rs, abort = lim['wd'], lim['rs'], lim['abort']
    r = run.restarts.get('wd')
    det = r and r.get('detect')
    # The loop feeds the watchdog every WatchdogSec/2 (+ one tick): stopped
    # right after a kick, systemd fires after ~WatchdogSec; right before one,
    # after ~WatchdogSec/2.
    c.check(det is not None and wds / 2 - 0.1 <= det <= wds + REACT_MARGIN_S,
            'wd: journal "Watchdog timeout" %s s after SIGSTOP, within [WatchdogSec/2 - 0.1, WatchdogSec + margin] = [%.1f, %.1f]'
            % (det and '%.3f' % det, wds / 2 - 0.1, wds + REACT_MARGIN_S))
    sig = lim['wdsig']
    c.check(has_msg(d, r'Killing process %d \(bins-fw\) with signal %s' % (r['old_pid'] if r else -1, sig),
                    since=r and r['kill'], unit_only=True) is not None,
            'wd: journal: the stopped process killed with WatchdogSignal (%s)' % sig)
    check_restart(c, d, run, 'wd', {'SIGABRT': '6/ABRT', 'SIGKILL': '9/KILL'}.get(sig, r'\d+/\w+'), 'watchdog',
                  wds + rs + REACT_MARGIN_S, 'WatchdogSec %.1f + RestartSec %.1f + margin %.1f' % (wds, rs, REACT_MARGIN_S))


def topic_crash(c, d, run, lim):
    rs = lim['rs']
    for name, sig in (('segv', '11/SEGV'), ('abrt', '6/ABRT')):
        check_restart(c, d, run, name, sig, 'signal', rs + REACT_MARGIN_S,
                      'RestartSec %.1f + margin %.1f' % (rs, REACT_MARGIN_S))


def topic_resume(c, d, run, lim):
    """A crash in flight: the restarted bins-fw resumes NAVIGATE from its restart record, never ALIGN."""
    ev, ticks = d['events'], d['ticks']
    r = run.restarts.get('flight')
    t_lo = ev['liftoff']['t'] if 'liftoff' in ev else None
    flying = [k for k in ticks if t_lo is not None and r is not None and t_lo < k['t'] < r['kill']]
    nav = sum(1 for k in flying if k['valid'] and k['mode'] == NAVIGATE)
    c.check(nav >= RESUME_TICKS, 'flight: lift-off taken before the kill: %d valid NAVIGATE ticks in the %s s between'
            % (nav, r and t_lo and '%.1f' % (r['kill'] - t_lo)))
    check_restart(c, d, run, 'flight', '9/KILL', 'signal', lim['rs'] + REACT_MARGIN_S,
                  'RestartSec %.1f + margin %.1f' % (lim['rs'], REACT_MARGIN_S))
    if r is None: return
    t_end = first(sorted(e['t'] for e in ev.values()), lambda t: t > ev['flight.back']['t']) or float('inf')
    after = [k for k in ticks if (r['exec'] or r['kill']) < k['t'] < t_end]
    fv = r['first_valid_after']
    c.check(fv is not None and fv['mode'] == NAVIGATE,
            'flight: the restarted process\'s first valid estimate is NAVIGATE (mode %s), %s s after its exec'
            % (fv and fv['mode'], r['exec_to_valid'] and '%.3f' % r['exec_to_valid']))
    c.check(after and all(k.get('mode') != ALIGN for k in after),
            'flight: never ALIGN after the restart (%d ticks, modes %s)' % (len(after), sorted({k.get('mode') for k in after})))
    valid = [k for k in after if k['valid']]
    res = [k for k in valid if (k.get('health', 0) >> HEALTH_RESTARTED) & 1 and not (k.get('health', 0) >> HEALTH_NOT_ALIGNED) & 1]
    c.check(valid and len(res) == len(valid),
            'flight: health bit 17 restarted set, 10 not_aligned clear (resumed from the record) on %d of %d valid ticks'
            % (len(res), len(valid)))
    m = has_msg(d, r'resumed in flight from the restart record', pid=r['new_pid'])
    c.check(m is not None, 'flight: journal: the restarted process says it resumed (%s)' % (m and m['MESSAGE']))
    old = has_msg(d, r'restart record (not written|ignored|unreadable)', since=t_lo)
    c.check(old is None, 'flight: journal: no restart-record failure (%s)' % (old and old['MESSAGE']))


def topic_stop(c, d, run, lim):
    ev, ticks = d['events'], d['ticks']
    st = d['shows'].get('stop', {})
    t0, t1 = ev['stop']['t'], ev['stopped']['t']
    t_next = min(e['t'] for e in ev.values() if e['t'] > t1)  # the session's next step
    pid = ev['stop']['pid']
    fin = has_msg(d, r'^bins-fw: final ticks=\d+ ', pid=pid, since=t0, until=t1 + 1)
    c.check(fin is not None, 'stop: journal: the stopped process\'s final counters line (%s)' % (fin and fin['MESSAGE'][:60] + '...'))
    c.check(has_msg(d, r'Deactivated successfully', since=t0, until=t_next, unit_only=True) is not None,
            'stop: journal: "Deactivated successfully" (exit 0 on SIGTERM)')
    c.check(has_msg(d, r'Scheduled restart job', since=t0, until=t_next, unit_only=True) is None,
            'stop: journal: no restart scheduled after the stop')
    c.check(st.get('ActiveState') == 'inactive' and st.get('MainPID') == '0' and st.get('Result') == 'success'
            and st.get('NRestarts') == d['shows']['flight'].get('NRestarts'),
            'stop: %.1f s after: ActiveState=%s MainPID=%s Result=%s NRestarts=%s (as before the stop)'
            % (t_next - t1, st.get('ActiveState'), st.get('MainPID'), st.get('Result'), st.get('NRestarts')))
    quiet = [k for k in ticks if t1 + 0.05 < k['t'] < t_next]
    c.check(len(quiet) == 0 and t_next - t1 >= lim['rs'] + 1.0,
            'stop: no firmware frame on the bus for %.1f s after the stop (RestartSec %.1f + 1 s): %d ticks'
            % (t_next - t1, lim['rs'], len(quiet)))


CAP_SYS_NICE = 1 << 23


def topic_identity(c, d, run, lim):
    u, g = d['users'].get('bins'), d['groups'].get('gpio')
    c.check(u is not None and u[5] == '/nonexistent' and u[6].endswith('nologin'),
            'sysusers created user bins (%s)' % (u and ':'.join(u)))
    c.check(g is not None and 'bins' in g[3].split(','), 'sysusers: bins is in group gpio (%s)' % (g and ':'.join(g)))
    if u is None or g is None: return
    for snap in ('boot', 'rt0', 'rt1'):
        s = d['status'].get(snap)
        c.check(s is not None, '%s: /proc/<pid>/status recorded' % snap)
        if s is None: continue
        caps = {k: int(s[k], 16) for k in ('CapInh', 'CapPrm', 'CapEff', 'CapBnd', 'CapAmb')}
        c.check(s['Uid'].split() == [u[2]] * 4 and s['Gid'].split() == [u[3]] * 4 and g[2] in s['Groups'].split(),
                '%s: runs as bins (Uid %s, Gid %s, Groups %s; gpio = %s)' % (snap, s['Uid'], s['Gid'], s['Groups'], g[2]))
        c.check(s['NoNewPrivs'] == '1' and s['Seccomp'] == '2',
                '%s: NoNewPrivs=%s Seccomp=%s (filter mode)' % (snap, s['NoNewPrivs'], s['Seccomp']))
        want = CAP_SYS_NICE if snap == 'rt1' else 0
        c.check(all(caps[k] == want for k in ('CapPrm', 'CapEff', 'CapBnd', 'CapAmb')),
                '%s: CapPrm/CapEff/CapBnd/CapAmb all %#x (%s)' % (snap, want, ' '.join('%s=%x' % kv for kv in caps.items())))
        pid = int(s['Pid'])
        f = d['stat'][snap]
        policy, prio = int(f[38]), int(f[37])  # stat fields 41 (policy), 40 (rt_priority)
        if snap == 'rt1':
            c.check(policy == 1 and prio == 50, 'rt1: SCHED_FIFO priority 50 with the RT drop-in (policy %d, rt_priority %d)' % (policy, prio))
            lck = int(s['VmLck'].split()[0])
            c.check(lck > 0 and d['memlock'].get('rt1') == 'unlimited',
                    'rt1: memory locked (VmLck %d kB of VmSize %s), RLIMIT_MEMLOCK %s (LimitMEMLOCK=infinity)'
                    % (lck, s['VmSize'], d['memlock'].get('rt1')))
            c.check(has_msg(d, r'warning: (SCHED_FIFO|mlockall)', pid=pid) is None, 'rt1: no SCHED_FIFO/mlockall warning')
        else:
            c.check(policy == 0, '%s: SCHED_OTHER (policy %d)' % (snap, policy))
        if snap == 'rt0':
            ml = d['memlock'].get('rt0')
            print('INFO rt0: RLIMIT_MEMLOCK %s bytes, VmLck %s, VmSize %s (mlockall fits the default limit)'
                  % (ml, s['VmLck'], s['VmSize']))
            w = has_msg(d, r'warning: SCHED_FIFO priority 50 not permitted', pid=pid)
            c.check(w is not None, 'rt0: without the drop-in, the refused SCHED_FIFO is a journal warning (%s)' % (w and w['MESSAGE']))
        # DevicePolicy=closed + DeviceAllow=char-gpiochip, the udev rule and the gpio group: the chip opened.
        gp = has_msg(d, r'^bins-fw: gpio gpiochip0: ', pid=pid)
        c.check(gp is not None, '%s: opened /dev/gpiochip0 under the device policy (%s)' % (snap, gp and gp['MESSAGE']))


def topic_journal(c, d, run, lim):
    """Every invocation of the unit in the run: its start, its own lines, its end with the reason."""
    inv = []
    for e in d['journal']:
        i = e.get('INVOCATION_ID') or e.get('_SYSTEMD_INVOCATION_ID')
        if i and i not in inv:
            inv.append(i)
    ends = {'wd': r"Failed with result 'watchdog'", 'segv': r'status=11/SEGV', 'abrt': r'status=6/ABRT',
            'flight': r'status=9/KILL'}
    c.check(len(inv) == 7, 'journal: %d invocations of bins-fw.service (boot, 4 restarts, 2 real-time starts)' % len(inv))
    for n, i in enumerate(inv):
        es = [e for e in d['journal'] if i in (e.get('INVOCATION_ID'), e.get('_SYSTEMD_INVOCATION_ID'))]
        own = [e for e in es if e.get('_SYSTEMD_UNIT') == 'bins-fw.service']
        sysd = [e['MESSAGE'] for e in es if e.get('_PID') == '1']
        pid = own[0]['_PID'] if own else '?'
        start = any(m.startswith('Starting bins-fw.service') for m in sysd) and any(m.startswith('Started bins-fw.service') for m in sysd)
        c.check(start, 'journal: invocation %d (pid %s): "Starting" and "Started" (READY=1) from systemd' % (n + 1, pid))
        c.check(any(e['MESSAGE'].startswith('bins-fw: socketcan can0:') for e in own),
                'journal: invocation %d: the firmware\'s own start-up lines (socketcan can0, gpio)' % (n + 1))
        end = [m for m in sysd if re.search(r'Watchdog timeout|Main process exited|Failed with result|Deactivated successfully', m)]
        fin = any(e['MESSAGE'].startswith('bins-fw: final ticks=') for e in own)
        c.check(bool(end) and (fin or any('exited, code=' in m for m in end)),
                'journal: invocation %d: exit reason: %s%s' % (n + 1, '; '.join(end) or 'none', '; final counters line' if fin else ''))
    warn = [e for e in d['journal'] if e.get('_SYSTEMD_UNIT') == 'bins-fw.service' and 'bins-fw: warning:' in e['MESSAGE']]
    c.check(len(warn) >= 1, 'journal: the firmware\'s warnings are in it (%d, e.g. "%s")' % (len(warn), warn[0]['MESSAGE'] if warn else ''))
    for name, pat in ends.items():
        r = run.restarts.get(name)
        c.check(r is not None and has_msg(d, pat, since=r['kill'], unit_only=True) is not None,
                'journal: %s: the exit reason after the signal ("%s")' % (name, pat))


def topic_startup(c, d, run, lim):
    fig = run.figures()
    for k, v in fig.items():
        print('BINS-METRIC %s %.3f' % (k, v))
    p, s = fig.get('power_on_to_first_valid_s'), fig.get('service_start_to_first_valid_s')
    c.check(p is not None and p <= BOOT_LIMIT_S, 'VM power-on to the first valid estimate %s s <= %.0f s' % (p and '%.3f' % p, BOOT_LIMIT_S))
    c.check(s is not None and 0 < s <= START_LIMIT_S, 'service start (exec) to the first valid estimate %s s <= %.1f s' % (s and '%.3f' % s, START_LIMIT_S))
    c.check(re.search(r'^0 loaded units listed', d['failed'], re.M) is not None,
            'no failed unit after the boot (systemctl --failed: %s)' % d['failed'].strip().replace('\n', ' | '))
    fv = run.first_valid_boot
    c.check(fv is not None and fv['mode'] == ALIGN, 'the first valid estimate is an ALIGN one (on the pad): mode %s' % (fv and fv['mode']))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('run')
    ap.add_argument('--dbc', required=True)
    ap.add_argument('topic', choices=['watchdog', 'crash', 'resume', 'stop', 'identity', 'journal', 'startup'])
    a = ap.parse_args()
    d = load(a.run, a.dbc)
    run = Run(d)
    sh = d['shows']['boot']
    lim = {'wd': usec(sh, 'WatchdogUSec'), 'rs': usec(sh, 'RestartUSec'), 'abort': usec(sh, 'TimeoutAbortUSec'),
           'wdsig': {'6': 'SIGABRT', '9': 'SIGKILL', '15': 'SIGTERM'}.get(sh['WatchdogSignal'], sh['WatchdogSignal'])}
    write_report(a.run, d, run.figures(), (sh['WatchdogUSec'], sh['RestartUSec'], sh['TimeoutAbortUSec'], lim['wdsig']))
    c = Checks()
    globals()['topic_' + a.topic](c, d, run, lim)
    c.summary(a.topic)
    return 1 if c.failed else 0


if __name__ == '__main__':
    sys.exit(main())
