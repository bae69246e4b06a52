#!/usr/bin/python3
"""make eval: the whole experiment (experiment.launch, one parameter set: config/experiment.yaml) on every scene and
seed given, each run on a ROS master of its own, and results/eval/summary.{md,json}: a row per scene and seed with
its headline metrics beside the paper's values and the targets (issue: generalisation).

    eval.py [--scenes a.yaml,b.yaml] [--seeds 1,2] [--results DIR] [--jobs N] [--port P] [--timeout S]

Default: every scene in config/scenes/, seed 1, as many runs at once as there are pairs of cores (each run keeps
about two cores busy: the simulator and SIFT). A run's log is DIR/<scene>/seed<N>/run.log; its metrics.json and
report.md sit beside it."""
import argparse
import datetime
import glob
import json
import math
import os
import re
import signal
import socket
import subprocess
import sys
import time

PKG = 'visual_collision_learning'
HERE = os.path.dirname(os.path.realpath(__file__))
PKG_DIR = os.path.dirname(HERE)

# The targets for every scene with one parameter set; (metric path, comparison, bound).
TARGETS = [
    ('body_on_link', ('body_extraction', 'on_link_rate'), '>=', 0.97),
    ('tracked_spread_mm', ('body_tracking', 'spread_mm'), '<=', 20.0),
    ('jacobian_held_out_median', ('jacobian', 'held_out', 'median_rel_error'), '<=', 0.12),
    ('collision_tpr_a', ('collision_detection', 'tpr'), '>=', 0.90),
    ('collision_fpr_a', ('collision_detection', 'fpr'), '<=', 0.02),
    ('collision_tpr_b', ('collision_detection_moved', 'tpr'), '>=', 0.90),
    ('collision_fpr_b', ('collision_detection_moved', 'fpr'), '<=', 0.02),
    ('reaching_success', ('reaching', 'success_rate'), '>=', 0.90),
    ('avoidance_success', ('avoidance', 'success_rate'), '>=', 0.85),
]
# Reported beside them, no target: the hand matching (Table 2) and the batch grid against the true Jacobian.
EXTRA = [
    ('hand_matching', ('sift_matching', 'success_rate')),
    ('jacobian_grid_median', ('jacobian', 'median_rel_error')),
]
# The paper's values (Sec. 4.2, Tables 1 and 2); None where it gives none (Sec. 4.4 shows one demo each, no rate).
PAPER = {'body_on_link': 0.905, 'hand_matching': 0.487, 'collision_tpr_a': 15 / 21.0, 'collision_fpr_a': 4 / 273.0}
COLUMNS = [('body_on_link', 'body on link', 'rate'), ('tracked_spread_mm', 'tracked spread', 'mm'),
           ('hand_matching', 'hand matching', 'rate'), ('jacobian_grid_median', 'J grid median', 'rel'),
           ('jacobian_held_out_median', 'J held-out median', 'rel'), ('collision_tpr_a', 'TPR A', 'rate'),
           ('collision_fpr_a', 'FPR A', 'rate'), ('collision_tpr_b', 'TPR B', 'rate'),
           ('collision_fpr_b', 'FPR B', 'rate'), ('reaching_success', 'reaching', 'rate'),
           ('avoidance_success', 'avoidance', 'rate')]
ANSI = re.compile(r'\x1b\[[0-9;]*m|^\[ *[A-Z]+\] \[[0-9.]+\]: ')  # colours and rosconsole's "[ INFO] [stamp]: "
STAMP = re.compile(r'^(?:\x1b\[[0-9;]*m)?\[ *[A-Z]+\] \[([0-9]+\.[0-9]+)\]: ')
PHASE_LINE = re.compile(r'\[(body_acquisition|jacobian_learning|collision_learning|reaching|avoidance|evaluator)\]'
                        r'|(reaching|avoidance) [0-9]+/')


def get(d, path):
    for key in path:
        if not isinstance(d, dict):
            return None
        d = d.get(key)
    return d if isinstance(d, (int, float)) and not isinstance(d, bool) and math.isfinite(d) else None


def headline(metrics):
    values = {name: get(metrics, path) for name, path, _, _ in TARGETS}
    values.update({name: get(metrics, path) for name, path in EXTRA})
    return values


def misses(values):
    """[(name, value, comparison, bound)] of every target not held (a missing value misses too)."""
    out = []
    for name, _, op, bound in TARGETS:
        v = values.get(name)
        if v is None or (v < bound if op == '>=' else v > bound):
            out.append((name, v, op, bound))
    return out


def port_free(port):
    with socket.socket() as s:
        try:
            s.bind(('localhost', port))
            return True
        except OSError:
            return False


class Run:
    def __init__(self, scene, seed, results, port, timeout):
        self.scene, self.seed, self.port, self.timeout = scene, seed, port, timeout
        self.name = os.path.splitext(os.path.basename(scene))[0]
        self.dir = os.path.join(results, self.name, 'seed%d' % seed)
        self.proc, self.started, self.ended, self.status, self.last_note = None, None, None, 'pending', 0.0

    def start(self, extra_args):
        os.makedirs(self.dir, exist_ok=True)
        for stale in ('metrics.json', 'report.md'):
            if os.path.exists(os.path.join(self.dir, stale)):
                os.remove(os.path.join(self.dir, stale))
        env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % self.port, ROSCONSOLE_STDOUT_LINE_BUFFERED='1')
        cmd = ['roslaunch', '-p', str(self.port), PKG, 'experiment.launch', 'scene:=' + self.scene,
               'seed:=%d' % self.seed, 'results_dir:=' + self.dir] + extra_args
        with open(os.path.join(self.dir, 'run.log'), 'wb') as log:
            self.proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True)
        self.started = time.time()
        self.status = 'running'

    def stop(self):
        """SIGINT to roslaunch's group (it shuts its nodes down), then SIGKILL whatever is left."""
        for sig, wait in ((signal.SIGINT, 20.0), (signal.SIGKILL, 5.0)):
            if self.proc.poll() is not None:
                return
            try:
                os.killpg(self.proc.pid, sig)
                self.proc.wait(wait)
            except (ProcessLookupError, subprocess.TimeoutExpired):
                pass

    def last_phase_line(self):
        try:
            with open(os.path.join(self.dir, 'run.log'), errors='replace') as f:
                lines = [ANSI.sub('', ANSI.sub('', l.strip())) for l in f if PHASE_LINE.search(l)]
        except OSError:
            return ''
        return lines[-1][-160:] if lines else '(starting)'

    def judge_saved(self):
        """The status of a run made earlier (--summarize-only): from its metrics.json and run.log alone."""
        self.proc = None
        stamps = []  # the run's span from its log's rosconsole stamps
        try:
            with open(os.path.join(self.dir, 'run.log'), errors='replace') as f:
                stamps = [float(m.group(1)) for m in (STAMP.search(l) for l in f) if m]
        except OSError:
            pass
        if stamps:
            self.started, self.ended = stamps[0], stamps[-1]
        path = os.path.join(self.dir, 'metrics.json')
        try:
            with open(path) as f:
                aborted = json.load(f).get('aborted')
        except (OSError, ValueError) as e:
            self.status = 'failed: no readable metrics.json (%s)' % e
            return
        self.status = 'aborted: %s' % (self.abort_reason() or 'see run.log') if aborted else 'ok'

    def poll(self):
        """True when the run is over (status set)."""
        if self.proc.poll() is None:
            if time.time() - self.started > self.timeout:
                self.stop()
                self.status = 'failed: no end within %.0f s (see run.log)' % self.timeout
                self.ended = time.time()
                return True
            return False
        self.ended = time.time()
        path = os.path.join(self.dir, 'metrics.json')
        if not os.path.exists(path):
            self.status = 'failed: roslaunch ended (code %s) without metrics.json (see run.log)' % self.proc.returncode
            return True
        try:
            with open(path) as f:
                aborted = json.load(f).get('aborted')
        except (OSError, ValueError) as e:
            self.status = 'failed: unreadable metrics.json (%s)' % e
            return True
        # An aborted experiment (a phase stopped, e.g. no body model) is a result of the scene: its metrics are
        # partial and every target of a phase that did not run is missed. A launch that failed otherwise is not.
        if aborted:
            self.status = 'aborted: %s' % (self.abort_reason() or 'see run.log')
        elif self.proc.returncode != 0:
            self.status = 'failed: roslaunch ended with code %s (see run.log)' % self.proc.returncode
        else:
            self.status = 'ok'
        return True

    def has_metrics(self):
        return self.status == 'ok' or self.status.startswith('aborted')

    def abort_reason(self):
        try:
            with open(os.path.join(self.dir, 'run.log'), errors='replace') as f:
                lines = [ANSI.sub('', ANSI.sub('', l.strip())) for l in f if 'experiment aborted' in l]
        except OSError:
            return ''
        return lines[-1].split('experiment aborted: ', 1)[-1][:200] if lines else ''


def fmt(v, kind):
    if v is None:
        return '—'
    return '%.1f %%' % (100 * v) if kind == 'rate' else ('%.1f' % v if kind == 'mm' else '%.3f' % v)


def target_text(name, kind):
    for n, _, op, bound in TARGETS:
        if n == name:
            return ('≥ ' if op == '>=' else '≤ ') + fmt(bound, kind)
    return '—'


def write_summary(results, runs, args, started):
    rows = []
    for r in runs:
        metrics = {}
        if r.has_metrics():
            with open(os.path.join(r.dir, 'metrics.json')) as f:
                metrics = json.load(f)
        values = headline(metrics)
        rows.append({'scene': r.name, 'scene_file': os.path.abspath(r.scene), 'seed': r.seed, 'status': r.status,
                     'aborted': metrics.get('aborted'), 'results_dir': r.dir,
                     'wall_time_s': round(r.ended - r.started, 1) if r.started and r.ended else None,
                     'metrics': values,
                     'misses': [{'metric': n, 'value': v, 'target': '%s %g' % (op, b)} for n, v, op, b in misses(values)]})
    summary = {'generated': datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds'),
               'config': args.config or os.path.join(PKG_DIR, 'config', 'experiment.yaml'),
               'seeds': args.seeds, 'wall_time_s': round(time.time() - started, 1),
               'targets': {n: {'metric': '.'.join(p), 'op': op, 'bound': b} for n, p, op, b in TARGETS},
               'paper': PAPER, 'runs': rows}
    tmp = os.path.join(results, 'summary.json.tmp')
    with open(tmp, 'w') as f:
        json.dump(summary, f, indent=2)
    os.replace(tmp, os.path.join(results, 'summary.json'))

    head = '| scene | seed | ' + ' | '.join(label for _, label, _ in COLUMNS) + ' | targets missed |'
    lines = ['# Generalisation: every scene, one parameter set', '',
             'Generated %s by `make eval` (scripts/eval.py): the whole experiment (config/experiment.yaml, unchanged) '
             'on each scene of the table, seeds %s, %.0f min in all. Rates in %%; the Jacobian columns are median '
             'relative errors (the batch grid against the true Jacobian, and its held-out predictions); the tracked '
             'spread is the tracked point\'s spread on its link in mm. TPR/FPR: collision detection at the learning '
             'place A and at place B, never seen while learning (paper Table 1). The paper row is its Sec. 4.2 and '
             'Tables 1-2 (one place, real images; no rates for reaching and avoidance: it shows one demo each).' %
             (summary['generated'], ','.join(str(s) for s in args.seeds), summary['wall_time_s'] / 60.0), '',
             head, '|' + '---|' * (len(COLUMNS) + 3),
             '| paper | | ' + ' | '.join(fmt(PAPER.get(n), k) for n, _, k in COLUMNS) + ' | |',
             '| target | | ' + ' | '.join(target_text(n, k) for n, _, k in COLUMNS) + ' | |']
    for row in rows:
        if row['status'] != 'ok' and not row['status'].startswith('aborted'):
            lines.append('| %s | %d | %s |' % (row['scene'], row['seed'], row['status']) + ' |' * len(COLUMNS))
            continue
        missed = ', '.join(m['metric'] for m in row['misses']) or 'none'
        if row['status'] != 'ok':
            missed = '**%s**; %s' % (row['status'].replace('|', '/'), missed)
        lines.append('| %s | %d | ' % (row['scene'], row['seed']) +
                     ' | '.join(fmt(row['metrics'].get(n), k) for n, _, k in COLUMNS) + ' | %s |' % missed)
    held = sum(1 for r in rows if r['status'] == 'ok' and not r['misses'])
    lines += ['', '%d of %d runs hold every target. Each run\'s report.md (linked below) has its figures.' %
              (held, len(rows)), '']
    lines += ['- [%s, seed %d](%s/report.md) — %s, %s s' % (r['scene'], r['seed'], os.path.relpath(r['results_dir'], results),
                                                       r['scene_file'], r['wall_time_s']) for r in rows]
    tmp = os.path.join(results, 'summary.md.tmp')
    with open(tmp, 'w') as f:
        f.write('\n'.join(lines) + '\n')
    os.replace(tmp, os.path.join(results, 'summary.md'))
    return rows


def parse_args():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--scenes', default='', help='comma-separated scene files; default: every config/scenes/*.yaml')
    p.add_argument('--seeds', default='1', help='comma-separated seeds (>= 0)')
    p.add_argument('--results', default=os.path.join(os.getcwd(), 'results', 'eval'))
    p.add_argument('--jobs', type=int, default=0, help='runs at once; 0: one per two cores')
    p.add_argument('--port', type=int, default=11711, help='the first run\'s master port; the others follow')
    p.add_argument('--timeout', type=float, default=3600.0, help='a run that has not ended by then fails [s]')
    p.add_argument('--config', default='', help='another experiment.yaml (default: the package\'s)')
    p.add_argument('--summarize-only', action='store_true',
                   help='run nothing: write the summary from the runs already in --results')
    args = p.parse_args()
    scenes = [s for s in args.scenes.split(',') if s] or sorted(glob.glob(os.path.join(PKG_DIR, 'config', 'scenes',
                                                                                         '*.yaml')))
    shipped = os.path.join(PKG_DIR, 'config', 'scenes')
    scenes = [s if os.path.isfile(s) or not os.path.isfile(os.path.join(shipped, s)) else os.path.join(shipped, s)
              for s in scenes]  # a bare name: one of config/scenes/
    for s in scenes:
        if not os.path.isfile(s):
            p.error('no scene file %s (nor %s)' % (s, os.path.join(shipped, s)))
    names = [os.path.splitext(os.path.basename(s))[0] for s in scenes]
    if len(set(names)) != len(names):
        p.error('two scene files share a name (results are kept by name): %s' % ', '.join(scenes))
    try:
        args.seeds = [int(s) for s in args.seeds.split(',') if s]
    except ValueError:
        p.error('--seeds must be comma-separated integers, got %r' % args.seeds)
    if not args.seeds or min(args.seeds) < 0:
        p.error('--seeds needs at least one seed, each >= 0')
    if args.jobs < 0 or args.timeout <= 0:
        p.error('--jobs must be >= 0 and --timeout > 0')
    args.jobs = args.jobs or max(1, (os.cpu_count() or 2) // 2)
    if args.config and not os.path.isfile(args.config):
        p.error('no config file %s' % args.config)
    args.scene_files = [os.path.abspath(s) for s in scenes]
    return args


def main():
    args = parse_args()
    results = os.path.abspath(args.results)
    os.makedirs(results, exist_ok=True)
    extra = ['config:=' + os.path.abspath(args.config)] if args.config else []
    runs, port = [], args.port
    for scene in args.scene_files:
        for seed in args.seeds:
            while not port_free(port) or not port_free(port + 1):
                port += 2
            runs.append(Run(scene, seed, results, port, args.timeout))
            port += 2
    if args.summarize_only:
        for r in runs:
            r.judge_saved()
        write_summary(results, runs, args, time.time())
        print(open(os.path.join(results, 'summary.md')).read(), flush=True)
        return 0
    print('[eval] %d runs (%d scenes x %d seeds), %d at a time, into %s' %
          (len(runs), len(args.scene_files), len(args.seeds), args.jobs, results), flush=True)
    started = time.time()
    pending, running, done = list(runs), [], []
    try:
        while pending or running:
            while pending and len(running) < args.jobs:
                r = pending.pop(0)
                r.start(extra)
                running.append(r)
                print('[eval] start %s seed %d (port %d)' % (r.name, r.seed, r.port), flush=True)
            time.sleep(2.0)
            for r in list(running):
                if r.poll():
                    running.remove(r)
                    done.append(r)
                    write_summary(results, done, args, started)
                    with_metrics = r.has_metrics()
                    values = headline(json.load(open(os.path.join(r.dir, 'metrics.json')))) if with_metrics else {}
                    missed = ', '.join(n for n, _, _, _ in misses(values)) if with_metrics else ''
                    elapsed = time.time() - started
                    left = elapsed / len(done) * (len(runs) - len(done)) / max(1, min(args.jobs, len(runs)))
                    print('[eval] %d/%d %s seed %d: %s in %.0f s%s; ~%.0f min left' %
                          (len(done), len(runs), r.name, r.seed, r.status, r.ended - r.started,
                           ' (targets missed: %s)' % missed if missed else (', every target held' if r.status == 'ok' else ''),
                           left / 60.0), flush=True)
                elif time.time() - r.last_note > 60.0:
                    r.last_note = time.time()
                    print('[eval] %s seed %d, %.0f s: %s' % (r.name, r.seed, time.time() - r.started,
                                                             r.last_phase_line()), flush=True)
    except KeyboardInterrupt:
        print('[eval] interrupted: stopping %d run(s)' % len(running), flush=True)
        for r in running:
            r.stop()
            r.status, r.ended = 'failed: interrupted', time.time()
            done.append(r)
        write_summary(results, done, args, started)
        return 130
    order = {id(r): i for i, r in enumerate(runs)}
    rows = write_summary(results, sorted(done, key=lambda r: order[id(r)]), args, started)
    print(open(os.path.join(results, 'summary.md')).read(), flush=True)
    failed = [r for r in rows if r['status'].startswith('failed')]
    if failed:
        print('[eval] %d run(s) failed: %s' % (len(failed), ', '.join('%s seed %d' % (r['scene'], r['seed'])
                                                                    for r in failed)), file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
