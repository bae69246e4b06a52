#!/usr/bin/python3
"""Bad input on every topic and service of every nodelet (bad_input.test): each kind is published beside the real
publishers and must be refused with a throttled error naming the nodelet, the topic and what is wrong (read back
from /rosout), produce nothing (no features, no frame, no command), and leave the manager running with every nodelet
loaded and answering good input."""
import copy
import io
import threading
import time
import unittest

import actionlib
import rospy
import rostest
from geometry_msgs.msg import Vector3
from nodelet.srv import NodeletList
from rosgraph_msgs.msg import Log
from PIL import Image as PilImage
from sensor_msgs.msg import CameraInfo, CompressedImage, Image

from visual_collision_learning.msg import (BodyObservation, FeatureFrame, JacobianGrid, Keypoint, MotorCommand,
                                           Obstacle, ReachAction, ReachGoal, StepResult)
from visual_collision_learning.srv import SetObstacles
from launch_processes import TIME_SCALE

TIMEOUT = 30.0 * TIME_SCALE
NAN = float('nan')
NODELETS = ['/simulator', '/feature_extractor', '/body_detector', '/body_tracker', '/jacobian_estimator',
            '/collision_learner', '/planner', '/evaluator', '/camera_decoder']
# A refusal is throttled per call site (1 s): bad messages of one call site are sent farther apart than that.
THROTTLE_GAP = 1.3


class Recorder:
    """What the stack says and publishes: /rosout lines, features by stamp, steps and bodies by id, images."""

    def __init__(self):
        self.cond = threading.Condition()
        self.log = []
        self.feature_stamps = set()
        self.steps = {}
        self.bodies = {}
        self.images = []
        self.commands = []
        self.last_image = None
        self.subs = [
            rospy.Subscriber('/rosout', Log, self.on_log, queue_size=1000),
            rospy.Subscriber('features', FeatureFrame, self.on_features, queue_size=50),
            rospy.Subscriber('arm/step', StepResult, lambda m: self.put(self.steps, m.id, m), queue_size=50),
            rospy.Subscriber('body', BodyObservation, lambda m: self.put(self.bodies, m.id, m), queue_size=50),
            rospy.Subscriber('stereo/left/image_raw', Image, self.on_image, queue_size=20),
            rospy.Subscriber('arm/command', MotorCommand, self.on_command, queue_size=50),
        ]

    def put(self, table, key, value):
        with self.cond:
            table[key] = value
            self.cond.notify_all()

    def on_log(self, m):
        with self.cond:
            self.log.append(m.msg)
            self.cond.notify_all()

    def on_features(self, m):
        with self.cond:
            self.feature_stamps.add(m.header.stamp.to_nsec())
            self.cond.notify_all()

    def on_image(self, m):
        with self.cond:
            self.images.append(m.header.stamp.to_nsec())
            if m.width > 0 and m.encoding == 'rgb8' and len(m.data) == m.step * m.height:
                self.last_image = m
            self.cond.notify_all()

    def on_command(self, m):
        with self.cond:
            self.commands.append(m.id)
            self.cond.notify_all()

    def wait(self, predicate, timeout=TIMEOUT):
        deadline = time.time() + timeout
        with self.cond:
            while not predicate():
                remaining = deadline - time.time()
                if remaining <= 0 or rospy.is_shutdown():
                    return False
                self.cond.wait(min(remaining, 0.2))
            return True

    def logged(self, *parts):
        with self.cond:
            return any(all(p in line for p in parts) for line in self.log)


class BadInputTest(unittest.TestCase):
    stamp_counter = 0

    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_bad_input')
        cls.rec = Recorder()
        cls.pubs = {}
        cls.reach = actionlib.SimpleActionClient('reach', ReachAction)  # one client: a second would see the first's goals
        ok = cls.rec.wait(lambda: cls.rec.feature_stamps and cls.rec.last_image is not None, 60.0 * TIME_SCALE)
        assert ok, 'the stack never published features of the first frame'

    @classmethod
    def publisher(cls, topic, msg_class):
        """A publisher connected to the manager (the one subscriber node of every topic here but the test's own)."""
        if topic not in cls.pubs:
            pub = rospy.Publisher(topic, msg_class, queue_size=10)
            deadline = time.time() + TIMEOUT
            while pub.get_num_connections() < 1 and time.time() < deadline:
                time.sleep(0.05)
            time.sleep(0.3)  # every subscription of the manager to it, not just the first
            cls.pubs[topic] = pub
        return cls.pubs[topic]

    def fresh_stamp(self):
        BadInputTest.stamp_counter += 1
        return rospy.Time(2000000 + BadInputTest.stamp_counter, 0)

    def expect_refused(self, *parts):
        self.assertTrue(self.rec.wait(lambda: self.rec.logged(*parts)),
                        'no refusal logged containing %r; refusals seen:\n%s' % (
                            parts, '\n'.join(line for line in self.rec.log if 'refused' in line)))

    # ------------------------------------------------------------------------------------------------- images

    def test_1_bad_images_are_refused_and_give_no_features(self):
        # A frame now, so that the feature extractor holds the camera_info that comes with it (it is not latched).
        self.publisher('arm/command', MotorCommand).publish(MotorCommand(id=90000, mode=MotorCommand.RELATIVE, q=[0.0, 0.0]))
        self.assertTrue(self.rec.wait(lambda: 90000 in self.rec.steps))
        stamp = self.rec.steps[90000].header.stamp.to_nsec()
        self.assertTrue(self.rec.wait(lambda: stamp in self.rec.feature_stamps))
        good = self.rec.last_image
        pub = self.publisher('stereo/left/image_raw', Image)

        def image(width, height, encoding, step, size):
            m = Image(width=width, height=height, encoding=encoding, step=step)
            m.header.stamp = self.fresh_stamp()
            m.header.frame_id = good.header.frame_id
            m.data = bytes(size)
            return m

        w, h = good.width, good.height
        cases = [
            (image(0, 0, 'rgb8', 0, 0), 'empty image (0x0)'),
            (image(w, h, '32FC1', 4 * w, 4 * w * h), "encoding '32FC1' is not rgb8, bgr8 or mono8"),
            (image(w, h, 'no_such_encoding', 3 * w, 3 * w * h), "unknown encoding 'no_such_encoding'"),
            (image(w // 2, h // 2, 'rgb8', 3 * (w // 2), 3 * (w // 2) * (h // 2)),
             "size %dx%d differs from the camera_info's %dx%d" % (w // 2, h // 2, w, h)),
            (image(w, h, 'rgb8', 3 * w, 100), '100 data bytes, step x height = %d' % (3 * w * h)),
            (image(w, h, 'rgb8', 10, 10 * h), 'step 10 is less than a row'),
        ]
        for msg, why in cases:
            pub.publish(msg)
            self.expect_refused('/feature_extractor: ', 'image_raw refused: ', why)
            time.sleep(THROTTLE_GAP)
        time.sleep(1.0)
        with self.rec.cond:
            made = [m.header.stamp.to_nsec() for m, _ in cases if m.header.stamp.to_nsec() in self.rec.feature_stamps]
        self.assertEqual(made, [], 'features were published for refused images')
        # The same camera's image, well formed, is SIFTed as ever.
        ok = copy.deepcopy(good)
        ok.header.stamp = self.fresh_stamp()
        pub.publish(ok)
        self.assertTrue(self.rec.wait(lambda: ok.header.stamp.to_nsec() in self.rec.feature_stamps),
                        'a good image after the bad ones gave no features')

    def test_2_a_camera_info_without_size_or_focal_length_is_refused(self):
        pub = self.publisher('stereo/left/camera_info', CameraInfo)
        info = CameraInfo(width=0, height=480)
        info.header.stamp = self.fresh_stamp()
        pub.publish(info)
        self.expect_refused('/jacobian_estimator: ', 'camera_info refused: ', 'size 0x480 is empty')
        time.sleep(THROTTLE_GAP)
        info = CameraInfo(width=640, height=480, K=[NAN, 0, 320, 0, 600, 240, 0, 0, 1])
        pub.publish(info)
        self.expect_refused('/jacobian_estimator: ', 'camera_info refused: ', 'focal lengths')

    # ----------------------------------------------------------------------------------- steps and commands

    def test_3_steps_with_nan_are_refused_by_every_reader(self):
        pub = self.publisher('arm/step', StepResult)
        step = StepResult(id=90001, accepted=True, q_before=[0.5, 1.5], q_after=[0.5, NAN], dq_commanded=[0.0, 0.05])
        step.header.stamp = self.fresh_stamp()
        pub.publish(step)
        for reader in ['/body_detector', '/body_tracker', '/jacobian_estimator', '/collision_learner', 'reach',
                       '/evaluator']:
            self.expect_refused(reader + ': arm/step refused: command 90001: q_after[1] is nan')
        time.sleep(THROTTLE_GAP)
        step = StepResult(id=90002, accepted=True, q_before=[0.5], q_after=[0.5], dq_commanded=[])
        step.header.stamp = self.fresh_stamp()
        pub.publish(step)
        self.expect_refused('/body_detector: arm/step refused: command 90002: accepted with 1 + 1 joint readings')

    def test_4_a_command_with_nan_moves_nothing(self):
        pub = self.publisher('arm/command', MotorCommand)
        with self.rec.cond:
            frames_before = len(self.rec.images)
        pub.publish(MotorCommand(id=90003, mode=MotorCommand.RELATIVE, q=[NAN, 0.0]))
        self.assertTrue(self.rec.wait(lambda: 90003 in self.rec.steps), 'the simulator did not answer the command')
        step = self.rec.steps[90003]
        self.assertFalse(step.accepted)
        self.assertIn('not finite', step.reason)
        self.assertEqual(list(step.q_after), list(step.q_before))
        self.expect_refused('/evaluator: arm/command refused: command 90003: q[0] is nan')
        time.sleep(THROTTLE_GAP)
        pub.publish(MotorCommand(id=90004, mode=7, q=[0.0, 0.0]))
        self.assertTrue(self.rec.wait(lambda: 90004 in self.rec.steps))
        self.assertFalse(self.rec.steps[90004].accepted)
        self.expect_refused('/evaluator: arm/command refused: command 90004: unknown mode 7')
        with self.rec.cond:
            self.assertGreater(len(self.rec.images), frames_before)  # a refused command is still answered with a frame

    # ------------------------------------------------------------------------------------- bodies, features, grid

    def test_5_bodies_with_nan_are_refused(self):
        body = BodyObservation(id=90005, found=True)
        body.header.stamp = self.fresh_stamp()
        body.position.x = NAN
        self.publisher('body', BodyObservation).publish(body)
        for reader in ['/body_tracker', '/collision_learner', '/evaluator']:
            self.expect_refused(reader + ': body refused: command 90005: position.x is nan')
        tracked = BodyObservation(id=90006, found=True)
        tracked.header.stamp = self.fresh_stamp()
        tracked.displacement.y = float('inf')
        self.publisher('body/tracked', BodyObservation).publish(tracked)
        for reader in ['/jacobian_estimator', '/collision_learner', '/planner', 'reach', '/evaluator']:
            self.expect_refused(reader + ': body/tracked refused: command 90006: displacement.y is inf')

    def test_6_feature_frames_with_nan_or_missing_descriptors_are_refused(self):
        pub = self.publisher('features', FeatureFrame)
        frame = FeatureFrame(image_width=640, image_height=480, descriptor_size=128)
        frame.header.stamp = self.fresh_stamp()
        frame.keypoints = [Keypoint(x=NAN, y=1.0, size=2.0, angle=0.0, response=0.1, octave=1)]
        frame.descriptors = [0.0] * 128
        pub.publish(frame)
        for reader in ['/body_detector', '/body_tracker', '/collision_learner', '/evaluator']:
            self.expect_refused(reader + ': features refused: ', 'keypoint 0 holds a non-finite value')
        time.sleep(THROTTLE_GAP)
        frame.header.stamp = self.fresh_stamp()
        frame.keypoints[0].x = 1.0
        frame.descriptors = [0.0] * 100
        pub.publish(frame)
        self.expect_refused('/collision_learner: features refused: ', '100 descriptor values for 1 keypoints')

    def test_7_a_jacobian_grid_whose_arrays_do_not_fit_is_refused(self):
        grid = JacobianGrid(source='batch', n1=3, n2=3, q_min=[0.0, 0.9], q_max=[0.9, 2.6])
        grid.header.stamp = self.fresh_stamp()
        self.publisher('jacobian_grid', JacobianGrid).publish(grid)
        for reader in ['/collision_learner', '/planner', '/evaluator']:
            self.expect_refused(reader + ': jacobian_grid refused: ', 'arrays do not hold 9 cells')

    # ------------------------------------------------------------------------------------- services and actions

    def test_8_obstacles_with_nan_or_zero_size_are_refused_and_nothing_is_rendered(self):
        rospy.wait_for_service('sim/set_obstacles', TIMEOUT)
        set_obstacles = rospy.ServiceProxy('sim/set_obstacles', SetObstacles)
        nan_box = Obstacle(name='nan_box', size=Vector3(0.05, 0.05, 0.1))
        nan_box.pose.orientation.w = 1.0
        nan_box.pose.position.x = NAN
        nan_box.pose.position.z = 0.05
        flat_box = Obstacle(name='flat_box', size=Vector3(0.05, 0.0, 0.1))
        flat_box.pose.orientation.w = 1.0
        flat_box.pose.position.x = -0.3
        flat_box.pose.position.z = 0.05
        good_box = copy.deepcopy(flat_box)
        good_box.size.y = 0.05
        no_rotation = copy.deepcopy(good_box)
        no_rotation.pose.orientation.w = 0.5  # not a unit quaternion (a zero one means no rotation)
        for boxes, why in [([nan_box], 'obstacles[0].position'), ([good_box, flat_box], 'obstacles[1].size[1]'),
                           ([no_rotation], 'obstacles[0].orientation')]:
            with self.rec.cond:
                frames_before = len(self.rec.images)
            res = set_obstacles(boxes)
            self.assertFalse(res.success, why)
            self.assertIn(why, res.message)
            time.sleep(1.0)
            with self.rec.cond:
                self.assertEqual(len(self.rec.images), frames_before, 'a refused set_obstacles rendered a frame')

    def test_9_a_reach_goal_with_nan_is_aborted_and_sends_no_command(self):
        client = self.reach
        self.assertTrue(client.wait_for_server(rospy.Duration(TIMEOUT)))
        with self.rec.cond:
            commands_before = len(self.rec.commands)
        goal = ReachGoal()
        goal.target.x = NAN
        goal.target.y = 100.0
        client.send_goal(goal)
        self.assertTrue(client.wait_for_result(rospy.Duration(TIMEOUT)))
        self.assertEqual(client.get_state(), actionlib.GoalStatus.ABORTED)
        result = client.get_result()
        self.assertFalse(result.success)
        self.assertIn('is not a finite pixel', result.reason)
        self.assertEqual(result.steps, 0)
        with self.rec.cond:
            self.assertEqual(len(self.rec.commands), commands_before)

    # ----------------------------------------------------------------------------------------- compressed camera

    def test_9b_compressed_frames_that_do_not_decode_are_refused(self):
        decoded = []
        sub = rospy.Subscriber('camera/image_raw/decoded', Image, lambda m: decoded.append(m), queue_size=10)
        deadline = time.time() + TIMEOUT  # connected before anything is sent, or "nothing published" proves nothing
        while sub.get_num_connections() < 1 and time.time() < deadline:
            time.sleep(0.05)
        self.assertGreaterEqual(sub.get_num_connections(), 1, 'camera_decoder never published camera/image_raw/decoded')
        pub = self.publisher('camera/image_raw/compressed', CompressedImage)
        cases = [
            (CompressedImage(format='rgb8; jpeg compressed bgr8', data=bytes(100)), '100 bytes that do not decode as jpeg'),
            (CompressedImage(format='rgb8; jpeg compressed bgr8', data=b''), 'no data'),
            (CompressedImage(format='16UC1; compressedDepth png', data=bytes(10)), 'depth stream'),
            (CompressedImage(format='rgb8; theora', data=bytes(10)), 'names neither jpeg nor png'),
        ]
        for msg, why in cases:
            msg.header.stamp = self.fresh_stamp()
            pub.publish(msg)
            self.expect_refused('/camera_decoder: ', 'compressed refused: ', why)
            time.sleep(THROTTLE_GAP)
        self.assertEqual(decoded, [], 'an image was published for a refused frame')
        # The camera's own frame as compressed_image_transport sends it is decoded, in the camera's encoding.
        good = self.rec.last_image
        jpeg = io.BytesIO()
        PilImage.frombytes('RGB', (good.width, good.height), bytes(good.data)).save(jpeg, format='JPEG', quality=80)
        ok = CompressedImage(format='rgb8; jpeg compressed bgr8', data=jpeg.getvalue())
        ok.header.stamp = self.fresh_stamp()
        pub.publish(ok)
        self.assertTrue(self.rec.wait(lambda: any(m.header.stamp == ok.header.stamp for m in decoded)),
                        'a good JPEG after the bad ones was not decoded')
        m = [m for m in decoded if m.header.stamp == ok.header.stamp][0]
        self.assertEqual((m.width, m.height, m.encoding), (good.width, good.height, 'rgb8'))
        sub.unregister()

    # ---------------------------------------------------------------------------------------------- afterwards

    def test_z_the_manager_holds_every_nodelet_and_they_answer_good_input(self):
        rospy.wait_for_service('vcl_manager/list', TIMEOUT)
        loaded = rospy.ServiceProxy('vcl_manager/list', NodeletList)().nodelets
        for name in NODELETS:
            self.assertIn(name, loaded)
        # A probe command: the simulator moves, SIFT runs on its frame, the body detector pairs it with the frame
        # before and publishes a body for it (found or not).
        pub = self.publisher('arm/command', MotorCommand)
        pub.publish(MotorCommand(id=90010, mode=MotorCommand.RELATIVE, q=[0.02, 0.0]))
        self.assertTrue(self.rec.wait(lambda: 90010 in self.rec.steps))
        step = self.rec.steps[90010]
        self.assertTrue(step.accepted, step.reason)
        self.assertTrue(self.rec.wait(lambda: step.header.stamp.to_nsec() in self.rec.feature_stamps))
        self.assertTrue(self.rec.wait(lambda: 90010 in self.rec.bodies), 'the body detector did not answer')
        # The planner answers a good goal (it has no grid yet: nothing was learnt), with the reason.
        client = self.reach
        self.assertTrue(client.wait_for_server(rospy.Duration(TIMEOUT)))
        goal = ReachGoal()
        goal.target.x, goal.target.y = 300.0, 200.0
        client.send_goal(goal)
        self.assertTrue(client.wait_for_result(rospy.Duration(TIMEOUT)))
        reason = client.get_result().reason
        self.assertTrue('no grid yet' in reason or 'no jacobian_grid yet' in reason, reason)
        # A good obstacle, out of the arm's way, is taken.
        res = rospy.ServiceProxy('sim/set_obstacles', SetObstacles)([])
        self.assertTrue(res.success, res.message)


if __name__ == '__main__':
    rostest.rosrun('visual_collision_learning', 'bad_input', BadInputTest)
