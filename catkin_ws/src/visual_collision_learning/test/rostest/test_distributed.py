#!/usr/bin/python3
"""experiment.launch distributed:=true runs body acquisition with every nodelet in its own process: while it runs, the
master knows each nodelet as a node of its own with a process of its own and no nodelet manager; at its end the
metrics are those of a healthy body acquisition (every probe answered, the body found and on the link)."""
import json
import os
import shutil
import signal
import sys
import tempfile
import time
import unittest
import xmlrpc.client

import rospkg
import rostest

from launch_processes import TIME_SCALE, free_port, small_config, start, stop, tail

PKG = 'visual_collision_learning'
POSES = 12
RUN_TIMEOUT = 180.0 * TIME_SCALE  # [s] the first phase, 12 probes (~30 s on an idle machine)
NODELETS = ['simulator', 'feature_extractor', 'body_detector', 'body_tracker', 'jacobian_estimator',
            'collision_learner', 'planner', 'evaluator', 'experiment_driver']


class DistributedTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        # rostest ends a test over its time-limit with SIGINT (KeyboardInterrupt: the stops in finally run) or SIGTERM.
        signal.signal(signal.SIGTERM, lambda *_: sys.exit(1))
        cls.tmp = tempfile.mkdtemp(prefix='vcl_distributed_')
        pkg_dir = rospkg.RosPack().get_path(PKG)
        config = small_config(pkg_dir, os.path.join(cls.tmp, 'short.yaml'),
                              lambda c: c['experiment_driver']['body_acquisition'].update(poses=POSES))
        cls.results = os.path.join(cls.tmp, 'results')
        cls.log = os.path.join(cls.tmp, 'distributed.log')
        port = free_port()
        master = 'http://localhost:%d' % port
        env = dict(os.environ, PATH='/usr/bin:' + os.environ.get('PATH', ''), ROS_MASTER_URI=master)
        proc = start(['roslaunch', '-p', str(port), PKG, 'experiment.launch', 'distributed:=true',
                      'phases:=body_acquisition', 'results_dir:=' + cls.results, 'config:=' + config], cls.log, env)
        cls.nodes, cls.pids, cls.returncode = {}, {}, None
        try:
            deadline = time.time() + RUN_TIMEOUT
            # While the phase runs: who is registered, and in which process.
            while time.time() < deadline and proc.poll() is None:
                try:
                    cls.look(xmlrpc.client.ServerProxy(master))
                except OSError:
                    pass  # the master is not up yet
                if all(n in cls.pids for n in NODELETS):
                    break
                time.sleep(0.5)
            proc.wait(max(1.0, deadline - time.time()))
            cls.returncode = proc.returncode
        except Exception:  # a timeout: the tests say what is missing
            pass
        finally:
            stop(proc)

    @classmethod
    def look(cls, master):
        code, _, state = master.getSystemState('/test_distributed')
        if code != 1:
            return
        names = {n for kind in state for _, nodes in kind for n in nodes}
        cls.nodes = names
        for name in names:
            short = name.lstrip('/')
            if short in cls.pids:
                continue
            code, _, uri = master.lookupNode('/test_distributed', name)
            if code == 1:
                code, _, pid = xmlrpc.client.ServerProxy(uri).getPid('/test_distributed')
                if code == 1:
                    cls.pids[short] = pid

    @classmethod
    def tearDownClass(cls):
        if not os.environ.get('VCL_KEEP_TMP'):
            shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_1_every_nodelet_is_a_process_of_its_own(self):
        missing = [n for n in NODELETS if n not in self.pids]
        self.assertEqual(missing, [], 'not registered as nodes of their own: %s; %s:\n%s' % (missing, self.log, tail(self.log)))
        pids = [self.pids[n] for n in NODELETS]
        self.assertEqual(len(set(pids)), len(NODELETS), 'nodelets share a process: %s' % self.pids)
        self.assertNotIn('/vcl_manager', self.nodes, 'a nodelet manager ran in distributed mode')

    def test_2_the_phase_ran_over_ros_transport(self):
        path = os.path.join(self.results, 'metrics.json')
        self.assertTrue(os.path.exists(path), 'no %s; %s:\n%s' % (path, self.log, tail(self.log)))
        with open(path) as f:
            m = json.load(f)
        self.assertFalse(m.get('aborted'), 'the run aborted; %s:\n%s' % (self.log, tail(self.log)))
        b = m['body_extraction']
        self.assertEqual(b['poses'], POSES)
        self.assertGreaterEqual(b['found_rate'], 0.9, b)
        self.assertGreaterEqual(b['on_link_rate'], 0.9, b)
        self.assertEqual(self.returncode, 0, 'roslaunch exit code %s; %s' % (self.returncode, self.log))


if __name__ == '__main__':
    rostest.rosrun(PKG, 'distributed', DistributedTest, sys.argv)
