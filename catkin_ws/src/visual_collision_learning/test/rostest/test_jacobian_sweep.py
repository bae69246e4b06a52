#!/usr/bin/python3
"""A 3 x 3 Jacobian sweep yields a latched jacobian_grid over the scene's joint range, every cell valid; the driver
sends ahead of the learners (commands_in_flight) and no probe loses its step or its body on the way."""
import math
import threading
import unittest

import rospy
import rostest
from nodelet.srv import NodeletLoad

from visual_collision_learning.msg import BodyObservation, ExperimentStatus, JacobianGrid, MotorCommand


class JacobianSweepTest(unittest.TestCase):
    def test_sweep_fills_the_grid(self):
        rospy.init_node('test_jacobian_sweep')
        done = threading.Event()
        lock = threading.Lock()
        probes, totals, events = [], [], []  # events: ('command', id) and ('body', id) in arrival order

        def on_status(m):
            with lock:
                if m.probe_id:
                    probes.append(m.probe_id)
                    totals.append(m.total)
            if m.experiment_done:
                done.set()

        def log(kind):
            def cb(m):
                with lock:
                    events.append((kind, m.id))
            return cb

        rospy.Subscriber('experiment/status', ExperimentStatus, on_status, queue_size=1000)
        rospy.Subscriber('arm/command', MotorCommand, log('command'), queue_size=1000)
        rospy.Subscriber('body', BodyObservation, log('body'), queue_size=1000)
        rospy.wait_for_service('vcl_manager/load_nodelet', 60)
        load = rospy.ServiceProxy('vcl_manager/load_nodelet', NodeletLoad)
        rospy.sleep(1.0)  # our subscriptions connect
        self.assertTrue(load(name='/experiment_driver', type='visual_collision_learning/ExperimentDriver',
                             remap_source_args=[], remap_target_args=[], my_argv=[], bond_id='').success)
        self.assertTrue(done.wait(180), 'the driver did not finish the 3 x 3 sweep')
        rospy.sleep(0.5)
        with lock:
            # 9 nodes x 4 tests, 2 held-out, 2 chained: each labelled once, and each has its body observation.
            self.assertEqual(len(probes), 40, probes)
            self.assertEqual(len(set(probes)), 40)
            self.assertEqual(totals[-1], 40)
            bodies = [i for kind, i in events if kind == 'body']
            self.assertEqual(sorted(set(probes) - set(bodies)), [], 'probes without a body observation')
            # Pipelined: some command went out before the body of an earlier probe had come back.
            sent = set()
            ahead = 0
            for kind, i in events:
                if kind == 'command':
                    sent.add(i)
                elif i in probes and any(c > i for c in sent):
                    ahead += 1
            self.assertGreater(ahead, 0, 'the driver waited for every body before its next command')
        # A late subscriber still gets the grid: it is latched.
        grid = rospy.wait_for_message('jacobian_grid', JacobianGrid, timeout=10)
        self.assertEqual((grid.n1, grid.n2), (3, 3))
        # The grid follows the scene's joint limits (not the default scene's), with no other edit.
        arm = rospy.get_param('~scene/arm')
        for k in range(2):
            self.assertAlmostEqual(grid.q_min[k], arm['q_min'][k], places=9)
            self.assertAlmostEqual(grid.q_max[k], arm['q_max'][k], places=9)
        self.assertEqual(list(grid.valid), [1] * 9, 'invalid cells: %s' % list(grid.valid))
        self.assertTrue(all(s >= 3 for s in grid.samples))
        for k in range(9):
            j = grid.J[4 * k:4 * k + 4]
            self.assertTrue(all(math.isfinite(v) for v in j))
            # The hand moves some 100-400 px per radian in this scene: a sanity bound, not a tolerance.
            norm = math.sqrt(sum(v * v for v in j))
            self.assertGreater(norm, 30.0)
            self.assertLess(norm, 2000.0)


if __name__ == '__main__':
    rostest.rosrun('visual_collision_learning', 'jacobian_sweep', JacobianSweepTest)
