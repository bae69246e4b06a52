#!/usr/bin/python3
"""Integration test of the Simulator nodelet: topics, blocking by obstacles, zero-copy transport."""
import math
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import Pose, Vector3
from sensor_msgs.msg import CameraInfo, Image, JointState
from std_msgs.msg import UInt64MultiArray
from visualization_msgs.msg import MarkerArray

from visual_collision_learning.msg import GroundTruthState, MotorCommand, Obstacle, StepResult
from visual_collision_learning.srv import SetObstacles
from launch_processes import TIME_SCALE

TIMEOUT = 20.0 * TIME_SCALE
TOPICS = {
    'stereo/left/image_raw': Image,
    'stereo/right/image_raw': Image,
    'stereo/left/camera_info': CameraInfo,
    'stereo/right/camera_info': CameraInfo,
    'stereo/depth/image_raw': Image,
    'ground_truth/labels': Image,
    'ground_truth/state': GroundTruthState,
    'joint_states': JointState,
    'arm/step': StepResult,
}


class Recorder:
    """Keeps the last message of every topic, keyed by stamp, and waits on a condition."""

    def __init__(self):
        self.cond = threading.Condition()
        self.by_stamp = {}
        self.steps = {}
        self.sim_addresses = set()
        self.probe_addresses = []
        self.topic_subs = [rospy.Subscriber(t, c, self.on_msg, t, queue_size=50) for t, c in TOPICS.items()]
        self.subs = list(self.topic_subs)
        self.subs.append(rospy.Subscriber('simulator/message_addresses', UInt64MultiArray, self.on_sim_addr, queue_size=50))
        self.subs.append(rospy.Subscriber('probe/received_addresses', UInt64MultiArray, self.on_probe_addr, queue_size=50))

    def on_msg(self, msg, topic):
        with self.cond:
            stamp = msg.header.stamp
            self.by_stamp.setdefault(stamp.to_nsec(), {})[topic] = msg
            if topic == 'arm/step':
                self.steps[msg.id] = msg
            self.cond.notify_all()

    def on_sim_addr(self, msg):
        with self.cond:
            self.sim_addresses.update(msg.data)
            self.cond.notify_all()

    def on_probe_addr(self, msg):
        with self.cond:
            self.probe_addresses.extend(msg.data)
            self.cond.notify_all()

    def wait(self, predicate, timeout=TIMEOUT):
        deadline = rospy.get_time() + timeout
        with self.cond:
            while not predicate():
                remaining = deadline - rospy.get_time()
                if remaining <= 0 or rospy.is_shutdown():
                    return False
                self.cond.wait(min(remaining, 0.2))
            return True


class SimulatorTopicsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_simulator_topics')
        cls.rec = Recorder()
        cls.pub = rospy.Publisher('arm/command', MotorCommand, queue_size=10)
        rospy.wait_for_service('sim/set_obstacles', TIMEOUT)
        cls.set_obstacles = rospy.ServiceProxy('sim/set_obstacles', SetObstacles)
        cls.next_id = 100
        # Wait until the simulator sees our publisher and we see its topics, or the first command or its answer is
        # lost (on a loaded machine the subscriptions connect a while after the service is up).
        deadline = rospy.get_time() + TIMEOUT
        while rospy.get_time() < deadline and (cls.pub.get_num_connections() == 0 or
                                               any(s.get_num_connections() == 0 for s in cls.rec.topic_subs)):
            rospy.sleep(0.05)

    def command(self, q, mode=MotorCommand.RELATIVE):
        cls = type(self)
        cls.next_id += 1
        cmd = MotorCommand(id=cls.next_id, mode=mode, q=list(q))
        cmd.header.stamp = rospy.Time.now()
        self.pub.publish(cmd)
        ok = self.rec.wait(lambda: cmd.id in self.rec.steps)
        self.assertTrue(ok, 'no arm/step for command %d' % cmd.id)
        return self.rec.steps[cmd.id]

    def test_every_topic_arrives_with_size_encoding_and_one_stamp(self):
        self.command([math.radians(25), math.radians(100)], MotorCommand.ABSOLUTE)
        step = self.command([0.02, -0.03])
        self.assertTrue(step.accepted, step.reason)
        key = step.header.stamp.to_nsec()
        ok = self.rec.wait(lambda: len(self.rec.by_stamp.get(key, {})) == len(TOPICS))
        got = self.rec.by_stamp.get(key, {})
        self.assertTrue(ok, 'missing with the step stamp: %s' % sorted(set(TOPICS) - set(got)))
        for topic, enc in [('stereo/left/image_raw', 'rgb8'), ('stereo/right/image_raw', 'rgb8'),
                           ('stereo/depth/image_raw', '32FC1'), ('ground_truth/labels', 'mono8')]:
            img = got[topic]
            self.assertEqual((img.width, img.height, img.encoding), (640, 480, enc), topic)
            self.assertEqual(len(img.data), img.step * img.height, topic)
            self.assertEqual(img.header.frame_id, 'stereo_left_optical', topic)
        left, right = got['stereo/left/camera_info'], got['stereo/right/camera_info']
        self.assertEqual(left.header.frame_id, 'stereo_left_optical')
        self.assertEqual(right.header.frame_id, 'stereo_left_optical')
        self.assertEqual(left.P[3], 0.0)
        self.assertAlmostEqual(right.P[3], -600.0 * 0.10, places=6)
        self.assertEqual(list(got['joint_states'].name), ['joint1', 'joint2'])
        self.assertAlmostEqual(got['joint_states'].position[0], step.q_after[0], places=9)
        self.assertEqual(len(got['ground_truth/state'].q), 2)
        self.assertAlmostEqual(step.q_after[0] - step.q_before[0], 0.02, places=9)
        self.assertAlmostEqual(step.q_after[1] - step.q_before[1], -0.03, places=9)

    def test_obstacle_blocks_then_removal_frees(self):
        # Start at (50, 80) deg; moving q2 to 110 deg sweeps link 2 through the box placed on its path.
        start = self.command([math.radians(50), math.radians(80)], MotorCommand.ABSOLUTE)
        self.assertTrue(start.accepted, start.reason)
        box = Obstacle(name='box_test', size=Vector3(0.06, 0.06, 0.2))
        box.pose = Pose()
        box.pose.orientation.w = 1.0
        # Link 2 at q = (50, 105) deg points at 155 deg from joint 2 = 0.3 (cos 50, sin 50); at the start
        # (130 deg) the box is 0.2 sin(25 deg) = 8.5 cm off the link's axis, clear of it.
        j2 = (0.3 * math.cos(math.radians(50)), 0.3 * math.sin(math.radians(50)))
        box.pose.position.x = j2[0] + 0.2 * math.cos(math.radians(155))
        box.pose.position.y = j2[1] + 0.2 * math.sin(math.radians(155))
        box.pose.position.z = 0.04  # standing on the table (z = -0.06)
        res = self.set_obstacles([box])
        self.assertTrue(res.success, res.message)
        blocked = self.command([0.0, math.radians(30)])
        self.assertTrue(blocked.accepted, blocked.reason)
        # arm/step is what a real arm reports: the joints did not move; it names no obstacle and no link.
        self.assertEqual(list(blocked.q_after), list(blocked.q_before))
        self.assertNotIn('link', blocked.reason)
        self.assertNotIn('box_test', blocked.reason)
        self.assertFalse(blocked.clamped)
        # The contact itself is ground truth.
        stamp = blocked.header.stamp.to_nsec()
        with self.rec.cond:
            self.assertTrue(self.rec.cond.wait_for(
                lambda: 'ground_truth/state' in self.rec.by_stamp.get(stamp, {}), TIMEOUT),
                'no ground_truth/state with the blocked step\'s stamp')
            truth = self.rec.by_stamp[stamp]['ground_truth/state']
        self.assertTrue(truth.blocked)
        self.assertEqual(truth.contact_link, 'link2')
        self.assertEqual(truth.contact_obstacle, 'box_test')
        res = self.set_obstacles([])
        self.assertTrue(res.success, res.message)
        moved = self.command([0.0, math.radians(30)])
        self.assertTrue(moved.accepted, moved.reason)
        self.assertAlmostEqual(moved.q_after[1] - moved.q_before[1], math.radians(30), places=9)

    def test_overlapping_obstacle_refused(self):
        step = self.command([math.radians(25), math.radians(100)], MotorCommand.ABSOLUTE)
        box = Obstacle(name='on_link1', size=Vector3(0.05, 0.05, 0.2))
        box.pose.orientation.w = 1.0
        box.pose.position.x = 0.15 * math.cos(step.q_after[0])
        box.pose.position.y = 0.15 * math.sin(step.q_after[0])
        box.pose.position.z = 0.04
        res = self.set_obstacles([box])
        self.assertFalse(res.success)
        self.assertIn('overlaps link1', res.message)

    def test_bad_commands_refused_and_nothing_moves(self):
        for q, why in [([float('nan'), 0.0], 'not finite'), ([0.1], 'expected 2'), ([0.0, float('inf')], 'not finite')]:
            step = self.command(q)
            self.assertFalse(step.accepted)
            self.assertIn(why, step.reason)
            self.assertEqual(list(step.q_after), list(step.q_before))

    def test_clamped_to_joint_limits(self):
        step = self.command([math.radians(80), math.radians(100)], MotorCommand.ABSOLUTE)
        self.assertTrue(step.accepted)
        self.assertIn('clamped', step.reason)
        self.assertTrue(step.clamped)
        self.assertAlmostEqual(step.q_after[0], 0.8726646, places=5)

    def test_images_cross_the_manager_without_copy(self):
        n_before = len(self.rec.probe_addresses)
        for _ in range(3):
            self.command([0.01, 0.01])
        ok = self.rec.wait(lambda: len(self.rec.probe_addresses) >= n_before + 3)
        self.assertTrue(ok, 'the probe nodelet received no images')
        received = self.rec.probe_addresses[n_before:]
        self.assertTrue(self.rec.wait(lambda: all(a in self.rec.sim_addresses for a in received), 5.0),
                        'the probe got images at addresses the simulator never published: a copy was made')


if __name__ == '__main__':
    rostest.rosrun('visual_collision_learning', 'simulator_topics', SimulatorTopicsTest)
