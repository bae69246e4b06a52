#!/usr/bin/python3
"""The reach action in the whole pipeline: free reaching, going around a box, and a goal outside the grid."""
import json
import os
import threading
import unittest

import actionlib
import rospy
import rostest
from std_msgs.msg import String
from visual_collision_learning.msg import ExperimentStatus, ReachAction, ReachActionResult, ReachGoal


class ReachTest(unittest.TestCase):
    def test_reaches_goes_around_the_box_and_refuses_a_target_outside_the_grid(self):
        rospy.init_node('test_reach')
        results_dir = rospy.get_param('~results_dir')
        metrics_path = os.path.join(results_dir, 'metrics.json')
        if os.path.exists(metrics_path):
            os.remove(metrics_path)
        lock = threading.Lock()
        done = threading.Event()
        results = []  # (phase, result) in the order the goals ended
        phase = ['']

        def on_status(m):
            with lock:
                phase[0] = m.phase
            if m.experiment_done:
                done.set()

        def on_result(m):
            with lock:
                results.append((phase[0], m.result))

        rospy.Subscriber('experiment/status', ExperimentStatus, on_status, queue_size=100)
        rospy.Subscriber('reach/result', ReachActionResult, on_result, queue_size=100)
        self.assertTrue(done.wait(470), 'the driver did not finish its four phases')
        with lock:
            by_phase = {}
            for p, r in results:
                by_phase.setdefault(p, []).append(r)
        self.assertEqual(phase[0], 'done', 'the run ended as %s' % phase[0])
        self.assertEqual(len(by_phase.get('reaching', [])), 2, 'reaching: the demo and one trial')
        self.assertEqual(len(by_phase.get('avoidance', [])), 2, 'avoidance: the demo and one trial')
        free, around = by_phase['reaching'][0], by_phase['avoidance'][0]
        self.assertTrue(free.success, 'the free demo failed: %s' % free.reason)
        self.assertEqual(len(free.path), free.steps + 1)
        self.assertTrue(around.success, 'the demo with the box failed: %s' % around.reason)
        # The same start and target: around the box is longer than straight there, and the planner learnt the box.
        self.assertGreater(around.steps, free.steps, 'the avoidance demo did not go around: %d vs %d steps' %
                           (around.steps, free.steps))
        self.assertGreaterEqual(around.blocked, 1, 'the avoidance demo switched no transition to the static model')
        self.assertEqual(free.blocked, 0)

        # The evaluator's blocks, from the same results and the ground truth (evaluation/written is latched).
        written = rospy.wait_for_message('evaluation/written', String, timeout=30)
        self.assertEqual(written.data, metrics_path)
        with open(metrics_path) as f:
            metrics = json.load(f)
        self.assertEqual(metrics['reaching']['trials'], 1)
        self.assertTrue(metrics['reaching']['demo']['success'])
        self.assertEqual(metrics['avoidance']['trials'], 1)
        self.assertTrue(metrics['avoidance']['demo']['success'])
        self.assertGreaterEqual(metrics['avoidance']['demo']['contacts'], 1, 'the box was never touched: not in the way?')
        self.assertTrue(os.path.exists(os.path.join(results_dir, 'figures', 'reaching_camera.png')))
        self.assertTrue(os.path.exists(os.path.join(results_dir, 'models', 'planner.yml')))

        # A target outside the grid ends at once with the reason.
        client = actionlib.SimpleActionClient('reach', ReachAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(10)))
        goal = ReachGoal()
        goal.target.x, goal.target.y = -500.0, -500.0
        client.send_goal(goal)
        self.assertTrue(client.wait_for_result(rospy.Duration(30)), 'no result for a goal outside the grid')
        r = client.get_result()
        self.assertFalse(r.success)
        self.assertEqual(r.steps, 0)
        self.assertIn('outside', r.reason)


if __name__ == '__main__':
    rostest.rosrun('visual_collision_learning', 'reach', ReachTest)
