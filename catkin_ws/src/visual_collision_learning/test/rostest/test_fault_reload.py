#!/usr/bin/python3
"""Nodelets unloaded and loaded again mid-run (fault_reload.test), each case one 3 x 3 Jacobian sweep (36 probes):
 - the Jacobian estimator: it saves its grid when unloaded; loaded again with load_model it resumes from it,
   publishes the grid again at once, and the sweep ends with the grid (nearly) whole: only the cells whose tests
   fell into the gap may lack samples; the driver, which does not wait on the estimator, finishes;
 - the simulator: the command it swallowed while away is sent again once it is back (a warning says so), the
   driver finishes, and the probes after the restart keep their bodies."""
import os
import threading
import unittest

import rospy
import rostest

from fault_common import RunWatch, load, run_driver, trace, unload
from visual_collision_learning.msg import JacobianGrid

PROBES = 36
RUN_TIMEOUT = 150.0


def wait_probes(watch, n, timeout):
    deadline = rospy.get_time() + timeout
    while rospy.get_time() < deadline and not watch.done.is_set():
        with watch.lock:
            if len(watch.probes) >= n:
                return True
        rospy.sleep(0.05)
    return False


class FaultReloadTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_fault_reload')
        cls.model_path = rospy.get_param('~model_path')
        os.makedirs(os.path.dirname(cls.model_path), exist_ok=True)
        if os.path.exists(cls.model_path):
            os.remove(cls.model_path)

    def test_a_estimator_reloaded_mid_sweep_resumes(self):
        grids = []
        lock = threading.Lock()

        def on_grid(m):
            with lock:
                grids.append((rospy.get_time(), sum(m.valid)))

        grid_sub = rospy.Subscriber('jacobian_grid', JacobianGrid, on_grid, queue_size=100)
        watch = RunWatch()
        reloaded = {}

        def reload_estimator():
            self.assertTrue(wait_probes(watch, 16, 90), 'the sweep did not get going')
            with lock:
                before = grids[-1][1] if grids else 0
            self.assertTrue(unload('/jacobian_estimator'))
            self.assertTrue(os.path.exists(self.model_path), 'the estimator saved nothing when unloaded')
            rospy.set_param('/jacobian_estimator/load_model', self.model_path)
            reloaded['at'] = rospy.get_time()
            self.assertTrue(load('/jacobian_estimator', 'JacobianEstimator'), 'the estimator did not load again')
            reloaded['valid_before'] = before

        try:
            run_driver(self, watch, RUN_TIMEOUT, during=reload_estimator)
        finally:
            watch.close()
            rospy.delete_param('/jacobian_estimator/load_model')
        with watch.lock:
            self.assertEqual(watch.final_phase, 'done', watch.warnings(''))
            self.assertEqual(len(watch.probes), PROBES)
        trace('estimator case: the run ended ' + str(watch.final_phase))
        rospy.sleep(2.0)  # the estimator publishes after each sample
        grid_sub.unregister()
        with lock:
            after = [valid for t, valid in grids if t > reloaded['at']]
        self.assertTrue(after, 'the reloaded estimator published no jacobian_grid')
        self.assertGreaterEqual(after[0], reloaded['valid_before'],
                                'the reloaded estimator forgot the cells it had saved (%d valid before, %d after)' %
                                (reloaded['valid_before'], after[0]))
        trace('estimator case: waiting for the final grid')
        final = rospy.wait_for_message('jacobian_grid', JacobianGrid, timeout=10)
        self.assertGreaterEqual(sum(final.valid), 7, 'the sweep after the reload left cells invalid: %s' %
                                list(final.valid))

    def test_b_simulator_restarted_mid_sweep_the_driver_carries_on(self):
        watch = RunWatch()
        restart = {}

        def restart_simulator():
            self.assertTrue(wait_probes(watch, 10, 90), 'the sweep did not get going')
            self.assertTrue(unload('/simulator'))
            rospy.sleep(1.0)  # a command or two go unanswered
            with watch.lock:
                restart['probes'] = len(watch.probes)
            self.assertTrue(load('/simulator', 'Simulator'), 'the simulator did not load again')

        try:
            run_driver(self, watch, RUN_TIMEOUT, during=restart_simulator)
        finally:
            watch.close()
        with watch.lock:
            errors = [msg for level, msg in watch.logs if level >= 8]  # ERROR, FATAL
            self.assertEqual(watch.final_phase, 'done', 'the run ended %s: %s' % (watch.final_phase, errors))
            self.assertEqual(len(watch.probes), PROBES)
            later = watch.probes[restart['probes'] + 4:]  # a probe or two around the restart lack a before frame
            observed = set(watch.bodies)
        self.assertTrue(watch.warnings('was unanswered: sending it again'),
                        'no resend was reported: %s' % watch.warnings(''))
        missing = [i for i in later if i not in observed]
        self.assertLessEqual(len(missing), 2, 'probes after the restart without a body: %s' % missing)


if __name__ == '__main__':
    rostest.rosrun('visual_collision_learning', 'fault_reload', FaultReloadTest)
