#!/usr/bin/python3
"""launch/real_arm.launch drives the simulator only through a real arm's topics (real_arm.test): every command is
answered on arm/step by the position command adapter, with the one image the learners pair it with; body_acquisition
finds bodies and jacobian_learning fills a 3 x 3 grid over the arm file's limits whose predictions match what was
seen. The learners see no simulator topic."""
import math
import threading
import unittest

import rosgraph
import rospy
import rostest
from sensor_msgs.msg import Image
from std_msgs.msg import Float64MultiArray

from visual_collision_learning.msg import (BodyObservation, ExperimentStatus, JacobianGrid, JacobianPrediction,
                                           MotorCommand, StepResult)

RUN_TIMEOUT = 200.0  # [s] ~20 s body_acquisition (20 poses), ~40 s the sweep on 2 cores


class RealArmTest(unittest.TestCase):
    def test_learners_on_a_position_controlled_arm(self):
        rospy.init_node('test_real_arm')
        lock = threading.Lock()
        done = threading.Event()
        got = {'commands': [], 'steps': [], 'targets': [], 'images': set(), 'bodies': [], 'predictions': [],
               'final': None, 'started': False,
               'held_out': set()}

        def keep(key, f=lambda m: m):
            def cb(m):
                with lock:
                    got[key].append(f(m))
            return cb

        def on_image(m):
            with lock:
                got['images'].add(m.header.stamp)

        def on_command(m):
            with lock:
                # From the first status on (the first phase; by then every subscription here has long connected).
                if got['started']:
                    got['commands'].append(m)

        def on_status(m):
            with lock:
                got['started'] = True
                if m.probe_id and m.phase == 'jacobian_prediction':
                    got['held_out'].add(m.probe_id)
            if m.experiment_done:
                with lock:
                    got['final'] = m.phase
                done.set()

        rospy.Subscriber('arm/command', MotorCommand, on_command, queue_size=1000)
        rospy.Subscriber('arm/step', StepResult, keep('steps'), queue_size=1000)
        rospy.Subscriber('arm_controller/command', Float64MultiArray, keep('targets'), queue_size=1000)
        rospy.Subscriber('stereo/left/image_raw', Image, on_image, queue_size=100)
        rospy.Subscriber('body', BodyObservation, keep('bodies'), queue_size=1000)
        rospy.Subscriber('jacobian_estimator/predictions', JacobianPrediction, keep('predictions'), queue_size=1000)
        rospy.Subscriber('experiment/status', ExperimentStatus, on_status, queue_size=1000)

        self.assertTrue(done.wait(RUN_TIMEOUT), 'the driver did not finish body_acquisition and jacobian_learning')
        rospy.sleep(1.0)  # the last answers and images arrive
        with lock:
            self.assertEqual(got['final'], 'done', 'the driver aborted the run (see its log)')
            commands, steps = got['commands'], got['steps']
            self.assertGreater(len(commands), 40)
            # Every command answered once, by the adapter, accepted, with neither a timeout nor a missing image.
            answered = [s.id for s in steps]
            self.assertEqual(len(set(answered)), len(answered), 'a command answered twice')
            self.assertEqual(sorted(answered), list(range(min(answered), max(answered) + 1)), 'unanswered ids')
            self.assertEqual(sorted(set(c.id for c in commands) - set(answered)), [], 'commands without an answer')
            ours = [s for s in steps if s.id >= min(c.id for c in commands)]
            for s in steps:
                self.assertTrue(s.accepted, 'command %d refused: %s' % (s.id, s.reason))
                self.assertNotIn('timed out', s.reason)
                self.assertNotIn('no camera image', s.reason)
                self.assertEqual(len(s.q_after), 2)
                self.assertTrue(all(math.isfinite(v) for v in s.q_before + s.q_after))
            # Each answer was stamped as an image the learners got, one image per answer.
            missing = [s.id for s in ours if s.header.stamp not in got['images']]
            self.assertEqual(missing, [], 'answers without their image on stereo/left/image_raw')
            self.assertEqual(len(set(s.header.stamp for s in steps)), len(steps), 'two answers with one image')
            # Each command went to the controller as its target, q_before + dq_commanded, and the arm got there
            # (the simulator reaches it exactly).
            targets = got['targets']
            for s in ours:
                target = [b + d for b, d in zip(s.q_before, s.dq_commanded)]
                self.assertTrue(any(max(abs(a - b) for a, b in zip(t.data, target)) < 1e-9 for t in targets),
                                'command %d: no position target %s' % (s.id, target))
                self.assertLess(max(abs(a - b) for a, b in zip(s.q_after, target)), 0.005, 'command %d' % s.id)
            self.assertLessEqual(len(targets), len(steps))
            # body_acquisition: bodies found in most probes.
            found = [b for b in got['bodies'] if b.found]
            self.assertGreaterEqual(len(found), 20, '%d of %d body observations found a body' %
                                    (len(found), len(got['bodies'])))
            # The held-out commands, after the sweep: the grid's prediction J(q) dq against the body's motion.
            predictions = [p for p in got['predictions'] if p.id in got['held_out']]

        # The grid spans the arm file's limits, every cell valid and of a sane size.
        grid = rospy.wait_for_message('jacobian_grid', JacobianGrid, timeout=10)
        self.assertEqual((grid.n1, grid.n2), (3, 3))
        arm = rospy.get_param('~real_arm/arm')
        for k in range(2):
            self.assertAlmostEqual(grid.q_min[k], arm['q_min'][k], places=9)
            self.assertAlmostEqual(grid.q_max[k], arm['q_max'][k], places=9)
        self.assertEqual(list(grid.valid), [1] * 9, 'invalid cells: %s' % list(grid.valid))
        for k in range(9):
            norm = math.sqrt(sum(v * v for v in grid.J[4 * k:4 * k + 4]))
            self.assertGreater(norm, 30.0)   # the hand moves some 100-400 px per radian in this scene
            self.assertLess(norm, 2000.0)
        self.assertGreaterEqual(len(predictions), 3, 'predictions of the 4 held-out commands: %s' % predictions)
        self.assertTrue(all(math.isfinite(v) for p in predictions for v in p.dx_batch), 'a held-out posture had no cell')
        errors = sorted(math.hypot(p.dx_batch[0] - p.dx_observed[0], p.dx_batch[1] - p.dx_observed[1]) /
                        max(math.hypot(*p.dx_observed), 1.0) for p in predictions)
        print('real_arm: %d commands answered, %d bodies found, held-out relative prediction errors %s' %
              (len(steps), len(found), ', '.join('%.2f' % e for e in errors)))
        # A 3 x 3 grid over the whole range: a coarse model, but its predictions point the way the body moved.
        self.assertLess(errors[len(errors) // 2], 0.3, 'relative prediction errors of the held-out commands: %s' % errors)

        # The learners saw no simulator: its topics are hidden_sim/'s, read by the shim alone.
        master = rosgraph.Master('/test_real_arm')
        publishers, subscribers, _ = master.getSystemState()
        pub = dict((t, n) for t, n in publishers)
        self.assertEqual(pub.get('/arm/step'), ['/vcl_manager'])
        self.assertEqual(pub.get('/stereo/left/image_raw'), ['/vcl_manager'])
        self.assertNotIn('/ground_truth/state', pub)
        self.assertNotIn('/ground_truth/labels', pub)
        for topic, nodes in subscribers:
            if topic.startswith('/hidden_sim/'):
                self.assertEqual([n for n in nodes if n not in ('/position_controller_shim', '/hidden_sim/sim_manager')],
                                 [], topic)


if __name__ == '__main__':
    rostest.rosrun('visual_collision_learning', 'real_arm', RealArmTest)
