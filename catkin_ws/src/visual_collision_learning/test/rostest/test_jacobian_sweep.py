#!/usr/bin/python3
"""A 3 x 3 Jacobian sweep yields a latched jacobian_grid over the scene's joint range, every cell valid."""
import math
import threading
import unittest

import rospy
import rostest

from visual_collision_learning.msg import ExperimentStatus, JacobianGrid


class JacobianSweepTest(unittest.TestCase):
    def test_sweep_fills_the_grid(self):
        rospy.init_node('test_jacobian_sweep')
        done = threading.Event()
        rospy.Subscriber('experiment/status', ExperimentStatus,
                         lambda m: done.set() if m.experiment_done else None, queue_size=10)
        self.assertTrue(done.wait(180), 'the driver did not finish the 3 x 3 sweep')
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
