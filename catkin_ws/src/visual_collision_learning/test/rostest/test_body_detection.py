#!/usr/bin/python3
"""After small commands in the simulator, BodyObservations with found=true arrive, the evaluator judges
them on the link, and a large repositioning command is not taken for a body probe. The compared matchers run
before any status and in body acquisition, not in the other phases (compare_in_phases)."""
import math
import threading
import unittest

import rospy
import rostest

from visual_collision_learning.msg import (BodyObservation, BodyVerdict, ExperimentStatus, FeatureFrame, MotorCommand,
                                          StepResult)
from launch_processes import TIME_SCALE

TIMEOUT = 30.0 * TIME_SCALE


class BodyDetectionTest(unittest.TestCase):
    def test_small_command_gives_a_body_on_the_link(self):
        rospy.init_node('test_body_detection')
        cond = threading.Condition()
        bodies, verdicts, steps, features, compared = {}, {}, {}, [], {}

        def keep(store, key):
            def cb(msg):
                with cond:
                    if key is None:
                        store.append(msg)
                    else:
                        store[getattr(msg, key)] = msg
                    cond.notify_all()
            return cb

        rospy.Subscriber('body', BodyObservation, keep(bodies, 'id'), queue_size=20)
        rospy.Subscriber('evaluation/body', BodyVerdict, keep(verdicts, 'id'), queue_size=20)
        rospy.Subscriber('arm/step', StepResult, keep(steps, 'id'), queue_size=20)
        rospy.Subscriber('features', FeatureFrame, keep(features, None), queue_size=20)
        rospy.Subscriber('body_detector/compare', BodyObservation, keep(compared, 'id'), queue_size=20)
        status = rospy.Publisher('experiment/status', ExperimentStatus, queue_size=10, latch=True)
        pub = rospy.Publisher('arm/command', MotorCommand, queue_size=10)
        deadline = rospy.get_time() + TIMEOUT
        while pub.get_num_connections() == 0 and rospy.get_time() < deadline:
            rospy.sleep(0.05)

        def send(i, q, mode, wait=TIMEOUT):
            pub.publish(MotorCommand(id=i, mode=mode, q=q))
            with cond:
                got = cond.wait_for(lambda: i in steps, wait)
            if wait == TIMEOUT:
                self.assertTrue(got, 'no step for %d' % i)
            return got

        # Warm-up: the chain simulator -> SIFT -> body detector is connected once a zero move comes back
        # as a body observation (found=false: nothing moved). A command published as the connection comes up may
        # be lost: a warm-up command without a step is sent again (under a new id) rather than failing.
        deadline = rospy.get_time() + TIMEOUT
        for i in range(100, 160):
            if not send(i, [0.0, 0.0], MotorCommand.RELATIVE, wait=5.0):
                self.assertLess(rospy.get_time(), deadline, 'no step for the warm-up commands 100..%d' % i)
                continue
            with cond:
                if cond.wait_for(lambda: i in bodies, 2.0):
                    break
        self.assertTrue(bodies, 'the body detector never answered')
        self.assertFalse(bodies[max(bodies)].found, 'a zero move was taken for a body')
        def wait_body(i):
            with cond:
                return cond.wait_for(lambda: i in bodies, TIMEOUT)

        # In lockstep, as the experiment driver runs: each probe's body before the next command.
        send(1, [math.radians(20), math.radians(90)], MotorCommand.ABSOLUTE)
        send(2, [math.radians(3), math.radians(-3)], MotorCommand.RELATIVE)
        self.assertTrue(wait_body(2), 'no body for command 2')
        send(3, [math.radians(40), math.radians(130)], MotorCommand.ABSOLUTE)  # repositioning, not a probe
        send(4, [math.radians(-2), math.radians(4)], MotorCommand.RELATIVE)
        self.assertTrue(wait_body(4), 'no body for command 4')
        with cond:
            ok = cond.wait_for(lambda: all(i in verdicts for i in (2, 4)), TIMEOUT)
        self.assertTrue(ok, 'verdicts: %s, bodies: %s' % (sorted(verdicts), sorted(bodies)))
        for i in (2, 4):
            self.assertTrue(bodies[i].found, bodies[i].reason)
            self.assertGreater(len(bodies[i].members), 4)
            self.assertGreater(bodies[i].mean_displacement, 1.0)
            self.assertTrue(verdicts[i].on_link, 'body of command %d at (%.1f, %.1f) is not on the link' %
                            (i, bodies[i].position.x, bodies[i].position.y))
        self.assertNotIn(3, bodies, 'a 20 deg repositioning was taken for a body probe')
        self.assertGreater(min(len(f.keypoints) for f in features), 500)
        self.assertTrue(all(f.processing_ms > 0 for f in features))
        self.assertTrue(all(len(f.descriptors) == 128 * len(f.keypoints) for f in features))

        # No status yet: the compared matcher ran. In another phase it does not; in body acquisition again.
        with cond:
            self.assertTrue(cond.wait_for(lambda: all(i in compared for i in (2, 4)), TIMEOUT), sorted(compared))
        for phase, probe, compares in (('jacobian_learning', 6, False), ('body_acquisition', 8, True)):
            status.publish(ExperimentStatus(phase=phase, phases=['body_acquisition', 'jacobian_learning']))
            rospy.sleep(1.0)  # the detector hears the status before the probe's frame
            send(probe - 1, [math.radians(20), math.radians(90)], MotorCommand.ABSOLUTE)
            send(probe, [math.radians(3), math.radians(-3)], MotorCommand.RELATIVE)
            self.assertTrue(wait_body(probe), 'no body for command %d' % probe)
            with cond:
                got = cond.wait_for(lambda: probe in compared, 3.0)
            self.assertEqual(got, compares, 'compared in %s: %s' % (phase, got))


if __name__ == '__main__':
    rostest.rosrun('visual_collision_learning', 'body_detection', BodyDetectionTest)
