#!/usr/bin/python3
"""A short run of every phase, recorded, then re-run offline from its bag: the re-run's metrics.json must equal the
live run's in every value but timing (launch/offline.launch). Then Ctrl-C: a run interrupted after its first phase
ends within 5 s, with no process escalated to SIGTERM or SIGKILL, and keeps the model that phase saved."""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rospkg
import rostest

from launch_processes import TIME_SCALE, free_port, run_launch, small_config, start, stop, tail

PKG = 'visual_collision_learning'
RUN_TIMEOUT = 180.0 * TIME_SCALE  # [s] the short live run (~45 s on an idle 2-core machine)
OFFLINE_TIMEOUT = 180.0 * TIME_SCALE  # [s] its re-run (~50 s)
INTERRUPT_WITHIN = 5.0   # [s] Ctrl-C to the end of roslaunch (issue: "within 5 s")


def shorten(config):
    """Every phase, a few commands each: 20 probes (the tracker needs 10 rigid ones), a 4 x 4 Jacobian grid, 3
    learning approaches and 8 test images per place, the demo and one trial of reaching and avoidance."""
    d = config['experiment_driver']
    d['body_acquisition']['poses'] = 20
    d['jacobian_learning'].update(held_out=4, sequence=4)
    config['jacobian_estimator']['grid'].update(n1=4, n2=4)
    d['collision_learning'].update(episodes=3, test_images=8, test_approaches=2)
    d['reaching']['trials'] = 1
    d['avoidance']['trials'] = 1


def flatten(value, prefix=''):
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            out.update(flatten(v, prefix + k + '.'))
        return out
    if isinstance(value, list):
        out = {}
        for i, v in enumerate(value):
            out.update(flatten(v, prefix + str(i) + '.'))
        return out
    return {prefix[:-1]: value}


def load(path):
    with open(path) as f:
        return json.load(f)


class OfflineRerunTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        # rostest ends a test over its time-limit with SIGINT (KeyboardInterrupt: the stops in finally run) or SIGTERM.
        signal.signal(signal.SIGTERM, lambda *_: sys.exit(1))
        cls.tmp = tempfile.mkdtemp(prefix='vcl_offline_rerun_')
        cls.pkg_dir = rospkg.RosPack().get_path(PKG)
        cls.env = dict(os.environ, PATH='/usr/bin:' + os.environ.get('PATH', ''))
        cls.config = small_config(cls.pkg_dir, os.path.join(cls.tmp, 'short.yaml'), shorten)
        cls.live = os.path.join(cls.tmp, 'live')
        cls.offline = os.path.join(cls.tmp, 'offline')
        cls.live_log = os.path.join(cls.tmp, 'live.log')
        cls.offline_log = os.path.join(cls.tmp, 'offline.log')
        _, took = run_launch([PKG, 'experiment.launch', 'record:=true', 'results_dir:=' + cls.live,
                              'config:=' + cls.config], cls.live_log, cls.env, RUN_TIMEOUT, 'the short live run')
        print('live run: %.1f s' % took, file=sys.stderr)
        cls.bag = os.path.join(cls.live, 'experiment.bag')
        if os.path.exists(cls.bag):
            _, took = run_launch([PKG, 'offline.launch', 'bag:=' + cls.bag, 'results_dir:=' + cls.offline,
                                  'config:=' + cls.config], cls.offline_log, cls.env, OFFLINE_TIMEOUT, 'the re-run')
            print('offline re-run: %.1f s' % took, file=sys.stderr)

    @classmethod
    def tearDownClass(cls):
        if os.environ.get('VCL_KEEP_TMP'):
            print('kept %s' % cls.tmp, file=sys.stderr)
        else:
            shutil.rmtree(cls.tmp, ignore_errors=True)

    def metrics(self, folder, log):
        path = os.path.join(folder, 'metrics.json')
        self.assertTrue(os.path.exists(path), 'no %s; %s:\n%s' % (path, log, tail(log)))
        return load(path)

    def test_1_live_run_recorded_every_phase(self):
        self.assertTrue(os.path.exists(self.bag), 'the live run wrote no bag; %s:\n%s' % (self.live_log, tail(self.live_log)))
        m = self.metrics(self.live, self.live_log)
        self.assertFalse(m.get('aborted'), 'the live run aborted; %s:\n%s' % (self.live_log, tail(self.live_log)))
        # Not a vacuous comparison: every phase left figures to compare.
        self.assertEqual(m['body_extraction']['poses'], 20)
        self.assertEqual(m['jacobian']['cells'], 16)
        self.assertGreater(m['collision_detection']['images'], 0)
        self.assertGreater(m['collision_detection_moved']['images'], 0)
        self.assertEqual(m['reaching']['trials'], 1)
        self.assertEqual(m['avoidance']['trials'], 1)

    def test_2_offline_metrics_equal_the_live_ones(self):
        live = flatten(self.metrics(self.live, self.live_log))
        offline = flatten(self.metrics(self.offline, self.offline_log))
        keys = sorted(k for k in set(live) | set(offline) if not k.startswith('timing.'))
        differ = ['%s: live %r, offline %r' % (k, live.get(k), offline.get(k)) for k in keys if live.get(k) != offline.get(k)]
        self.assertGreater(len(keys), 500, 'too few metrics to compare')
        self.assertEqual(differ, [], '%d of %d metrics differ (%s):\n%s' % (len(differ), len(keys), self.offline_log,
                                                                          '\n'.join(differ[:40])))

    def test_3_the_player_kept_pace_with_every_output(self):
        with open(self.offline_log, errors='replace') as f:
            log = f.read()
        self.assertIn('every output came as recorded', log, 'the offline player waited in vain; %s:\n%s' %
                      (self.offline_log, tail(self.offline_log)))

    def test_4_offline_wrote_the_learners_models(self):
        for name in ('noise_features.yml', 'body_model.yml', 'jacobian.yml'):
            path = os.path.join(self.offline, 'models', name)
            self.assertTrue(os.path.exists(path), 'the re-run wrote no %s' % path)
        self.assertTrue(os.path.exists(os.path.join(self.offline, 'report.md')), 'the re-run wrote no report.md')

    def test_5_ctrl_c_ends_a_run_within_5_s_keeping_what_was_saved(self):
        results = os.path.join(self.tmp, 'interrupted')
        log = os.path.join(self.tmp, 'interrupted.log')
        port = free_port()
        proc = start(['roslaunch', '-p', str(port), PKG, 'experiment.launch', 'results_dir:=' + results,
                      'config:=' + self.config], log, dict(self.env, ROS_MASTER_URI='http://localhost:%d' % port))
        try:
            deadline = time.time() + RUN_TIMEOUT
            while time.time() < deadline and proc.poll() is None and 'phase 2/5' not in tail(log, 400):
                time.sleep(0.2)
            self.assertIsNone(proc.poll(), 'the run ended before its second phase; %s:\n%s' % (log, tail(log)))
            self.assertIn('phase 2/5', tail(log, 400), 'no second phase within %.0f s; %s' % (RUN_TIMEOUT, log))
            time.sleep(2.0)  # into the Jacobian sweep: the driver waits for observations
            began = time.time()
            os.killpg(proc.pid, signal.SIGINT)  # what Ctrl-C in a terminal does
            try:
                proc.wait(30.0)
            except subprocess.TimeoutExpired:
                pass
            took = time.time() - began
        finally:
            stop(proc)
        print('Ctrl-C: the launch ended in %.1f s' % took, file=sys.stderr)
        with open(log, errors='replace') as f:
            text = f.read()
        escalated = re.findall(r'.*(?:escalating to SIGTERM|escalating to SIGKILL|\[SIGTERM\]|\[SIGKILL\]).*', text)
        self.assertEqual(escalated, [], 'roslaunch escalated; %s' % log)
        self.assertLess(took, INTERRUPT_WITHIN, 'Ctrl-C took %.1f s to end the run; %s:\n%s' % (took, log, tail(log)))
        self.assertTrue(os.path.exists(os.path.join(results, 'models', 'noise_features.yml')),
                        'the finished phase\'s noise store was not kept in %s/models' % results)


if __name__ == '__main__':
    rostest.rosrun(PKG, 'offline_rerun', OfflineRerunTest, sys.argv)
