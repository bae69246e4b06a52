#!/usr/bin/python3
"""Faults between the simulator and the learners (fault_relay.test). A relay here feeds the feature extractor's
images (fault/stereo/left/image_raw) and the body detector's steps (fault/arm/step) from the simulator's; the driver
and this test see the simulator's own. Each case is one body_acquisition run of 6 probes:
 - a frame dropped between a command and its answer: the driver warns naming the command and the topic, says at
   the phase's end how many probes went without, and finishes; the other probes keep their bodies;
 - a burst (commands_in_flight 8) faster than SIFT: every probe keeps its body;
 - each step held until its frame's features are out (the frame before its step): every probe keeps its body;
 - steps swapped in pairs (out of id order): never unnoticed (test_d), and every probe keeps its body (test_e: the
   pairers take steps in stamp order and wait briefly for a missing predecessor)."""
import struct
import threading
import unittest

import rospy
import rostest
from sensor_msgs.msg import Image

from fault_common import RunWatch, run_driver
from visual_collision_learning.msg import StepResult

POSES = 6
RUN_TIMEOUT = 150.0


def stamp_ns(stamp):
    return stamp.secs * 1000000000 + stamp.nsecs


class Relay:
    """Simulator -> learners, with one fault at a time (mode): 'pass', 'drop' (the image after the 3rd probe-sized
    step), 'frame_first' (a step waits for its frame's features), 'swap' (steps released in swapped pairs)."""

    def __init__(self):
        self.lock = threading.Lock()
        self.mode = 'pass'
        self.images = {}  # stamp ns -> (Image, wall time) awaiting their step
        self.decided = {}  # stamp ns -> drop its image: steps whose image has not come yet
        self.steps = []   # (StepResult, wall time) held in the step modes
        self.features = set()  # stamps of the FeatureFrames seen
        self.small_steps = 0
        self.dropped, self.swapped, self.after_features = [], 0, 0
        self.image_pub = rospy.Publisher('fault/stereo/left/image_raw', Image, queue_size=100)
        self.step_pub = rospy.Publisher('fault/arm/step', StepResult, queue_size=100)
        rospy.Subscriber('stereo/left/image_raw', Image, self.on_image, queue_size=100, buff_size=1 << 26)
        rospy.Subscriber('arm/step', StepResult, self.on_step, queue_size=100)
        rospy.Subscriber('features', rospy.AnyMsg, self.on_features, queue_size=100, buff_size=1 << 27)
        rospy.Timer(rospy.Duration(0.05), lambda _: self.tick())

    def set_mode(self, mode):
        with self.lock:
            self.mode = mode
            self.small_steps = 0

    def on_features(self, raw):
        _, secs, nsecs = struct.unpack_from('<III', raw._buff, 0)  # the Header leads the message
        with self.lock:
            self.features.add(secs * 1000000000 + nsecs)
            if len(self.features) > 2000:
                self.features = set(sorted(self.features)[-1000:])

    def on_image(self, m):
        with self.lock:
            s = stamp_ns(m.header.stamp)
            if s in self.decided:  # its step came first (the topics travel on connections of their own)
                if not self.decided.pop(s):
                    self.image_pub.publish(m)
            else:
                self.images[s] = (m, rospy.get_time())

    def on_step(self, m):
        with self.lock:
            s = stamp_ns(m.header.stamp)
            probe_sized = m.dq_commanded and 1e-6 < max(abs(v) for v in m.dq_commanded) < 0.1
            if probe_sized:
                self.small_steps += 1
            drop = self.mode == 'drop' and probe_sized and self.small_steps == 3
            if drop:
                self.dropped.append(m.id)
            image = self.images.pop(s, None)
            if image is None:
                self.decided[s] = drop
                while len(self.decided) > 200:
                    self.decided.pop(min(self.decided))
            elif not drop:
                self.image_pub.publish(image[0])
            if self.mode in ('frame_first', 'swap'):
                self.steps.append((m, rospy.get_time()))
            else:
                self.step_pub.publish(m)

    def tick(self):
        with self.lock:
            now = rospy.get_time()
            for s in sorted(k for k, (_, t) in self.images.items() if now - t > 1.0):  # no step (a scene change)
                self.image_pub.publish(self.images.pop(s)[0])
            ready = lambda entry: stamp_ns(entry[0].header.stamp) in self.features or now - entry[1] > 10.0
            if self.mode == 'swap':
                while len(self.steps) >= 2 and ready(self.steps[0]) and ready(self.steps[1]):
                    first, second = self.steps.pop(0), self.steps.pop(0)
                    self.step_pub.publish(second[0])
                    self.step_pub.publish(first[0])
                    self.swapped += 1
                if len(self.steps) == 1 and now - self.steps[0][1] > 1.5 and ready(self.steps[0]):
                    self.step_pub.publish(self.steps.pop(0)[0])  # no partner came: the phase waits for it
            else:
                while self.steps and ready(self.steps[0]):
                    if stamp_ns(self.steps[0][0].header.stamp) in self.features:
                        self.after_features += 1
                    self.step_pub.publish(self.steps.pop(0)[0])


class FaultRelayTest(unittest.TestCase):
    relay = None

    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_fault_relay')
        cls.relay = Relay()

    def run_case(self, mode, in_flight):
        rospy.set_param('/experiment_driver/commands_in_flight', in_flight)
        self.relay.set_mode(mode)
        watch = RunWatch()
        try:
            run_driver(self, watch, RUN_TIMEOUT)
        finally:
            watch.close()
            self.relay.set_mode('pass')
        with watch.lock:
            return watch, list(watch.probes), set(watch.bodies), watch.final_phase

    def assert_every_probe_observed(self, watch, probes, bodies, final_phase):
        self.assertEqual(final_phase, 'done', 'the run did not finish: %s' % watch.warnings(''))
        self.assertEqual(len(probes), POSES, probes)
        self.assertEqual(sorted(set(probes) - bodies), [], 'probes without a body; warnings: %s' %
                         watch.warnings('no body'))
        self.assertEqual(watch.warnings('no body observation'), [])

    def test_a_dropped_frame_is_warned_about_and_counted(self):
        watch, probes, bodies, final_phase = self.run_case('drop', 4)
        self.assertEqual(len(self.relay.dropped), 1, 'the relay dropped no frame')
        lost = self.relay.dropped[0]
        self.assertEqual(final_phase, 'done', 'one dropped frame aborted the run: %s' % watch.warnings(''))
        self.assertIn(lost, probes, 'the dropped frame was no probe\'s (%s): the test is off' % probes)
        self.assertEqual(sorted(set(probes) - bodies), [lost], 'exactly the dropped probe goes without a body')
        self.assertTrue(watch.warnings('no body observation (body) for command %d within' % lost),
                        'no warning named the command and the topic: %s' % watch.warnings(''))
        self.assertTrue(watch.warnings('1 of %d probes got no body observation' % POSES),
                        'the phase did not say how many probes went without: %s' % watch.warnings(''))

    def test_b_a_burst_faster_than_sift_loses_no_probe(self):
        watch, probes, bodies, final_phase = self.run_case('pass', 8)
        self.assert_every_probe_observed(watch, probes, bodies, final_phase)

    def test_c_frames_before_their_steps_lose_no_probe(self):
        watch, probes, bodies, final_phase = self.run_case('frame_first', 4)
        self.assertGreater(self.relay.after_features, POSES, 'the relay held too few steps behind their features')
        self.assert_every_probe_observed(watch, probes, bodies, final_phase)

    swap_run = None

    def swap_case(self):
        """One run for both swap cases below."""
        if FaultRelayTest.swap_run is None:
            FaultRelayTest.swap_run = self.run_case('swap', 4)
        return FaultRelayTest.swap_run

    def test_d_steps_out_of_id_order_never_pass_unnoticed(self):
        watch, probes, bodies, final_phase = self.swap_case()
        self.assertGreater(self.relay.swapped, POSES // 2, 'the relay swapped too few steps')
        lost = sorted(set(probes) - bodies)
        if final_phase == 'done':
            for i in lost:
                self.assertTrue(watch.warnings('no body observation (body) for command %d within' % i), i)
            if lost:
                self.assertTrue(watch.warnings('%d of %d probes got no body observation' % (len(lost), POSES)))
        else:
            self.assertEqual(final_phase, 'aborted')
            self.assertTrue(watch.warnings('experiment aborted: phase body_acquisition: no body observation (body)'),
                            'the run ended without an error naming what was missing: %s' % watch.warnings(''))

    def test_e_steps_out_of_id_order_lose_no_probe(self):
        watch, probes, bodies, final_phase = self.swap_case()
        self.assert_every_probe_observed(watch, probes, bodies, final_phase)


if __name__ == '__main__':
    rostest.rosrun('visual_collision_learning', 'fault_relay', FaultRelayTest)
