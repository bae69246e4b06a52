#!/usr/bin/python3
"""A burst of distinct frames published as fast as possible reaches the FeatureExtractor (two SIFT workers) and
comes back as exactly one FeatureFrame each, in stamp order; workers and image_scale out of range fail the load
with an error that names the parameter."""
import threading
import unittest

import numpy as np
import rospy
import rostest
from nodelet.srv import NodeletLoad
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import Image

from visual_collision_learning.msg import FeatureFrame
from launch_processes import TIME_SCALE

MANAGER = '/vcl_manager'
FRAMES = 12
TIMEOUT = 60.0 * TIME_SCALE
WIDTH, HEIGHT = 640, 480


def textured_frame(seed, stamp):
    """Random 8x8-pixel blocks over a smooth random gradient: blob and corner texture, different for each seed."""
    rng = np.random.default_rng(seed)
    blocks = rng.integers(0, 256, size=(HEIGHT // 8, WIDTH // 8, 3), dtype=np.uint8)
    pixels = np.kron(blocks, np.ones((8, 8, 1), dtype=np.uint8))
    msg = Image(height=HEIGHT, width=WIDTH, encoding='rgb8', is_bigendian=0, step=3 * WIDTH, data=pixels.tobytes())
    msg.header.stamp = stamp
    msg.header.frame_id = 'left_camera_optical'
    return msg


def wait_until(predicate, timeout):
    deadline = rospy.get_time() + timeout
    while not predicate() and rospy.get_time() < deadline:
        rospy.sleep(0.05)
    return predicate()


class FeatureBurstTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_feature_burst')

    def test_a_burst_loses_no_frame_and_keeps_the_order(self):
        cond = threading.Condition()
        frames = []

        def keep(msg):
            with cond:
                frames.append(msg)
                cond.notify_all()

        # Big messages (~1 MB of descriptors each): a buffer for the whole burst.
        sub = rospy.Subscriber('features', FeatureFrame, keep, queue_size=50, buff_size=1 << 26)
        pub = rospy.Publisher('stereo/left/image_raw', Image, queue_size=FRAMES)
        self.assertTrue(wait_until(lambda: pub.get_num_connections() > 0 and sub.get_num_connections() > 0,
                                   TIMEOUT), 'the feature extractor did not connect')
        stamps = [rospy.Time(1000 + i, 5000 * i) for i in range(FRAMES)]
        burst = [textured_frame(seed, stamp) for seed, stamp in enumerate(stamps)]
        for msg in burst:  # as fast as the publisher takes them
            pub.publish(msg)
        with cond:
            cond.wait_for(lambda: len(frames) >= FRAMES, TIMEOUT)
            got = list(frames)
        sub.unregister()
        self.assertEqual(len(got), FRAMES, 'features for %d of %d frames' % (len(got), FRAMES))
        self.assertEqual([f.header.stamp for f in got], stamps, 'not one frame each, in stamp order')
        for f in got:
            self.assertEqual(f.workers, 2)
            self.assertEqual((f.image_width, f.image_height), (WIDTH, HEIGHT))
            self.assertEqual(f.header.frame_id, 'left_camera_optical')
            self.assertGreater(len(f.keypoints), 100)
            self.assertEqual(len(f.descriptors), 128 * len(f.keypoints))
            self.assertGreater(f.sift_ms, 0.0)
            self.assertGreaterEqual(f.processing_ms, f.sift_ms)
        counts = [len(f.keypoints) for f in got]
        self.assertGreater(len(set(counts)), 1, 'distinct frames gave the very same features: %s' % counts)

    def test_workers_or_scale_out_of_range_fail_the_load_naming_the_parameter(self):
        seen = []
        log_sub = rospy.Subscriber('/rosout', Log, lambda m: seen.append(m.msg), queue_size=100)
        self.assertTrue(wait_until(lambda: log_sub.get_num_connections() > 0, 10.0))
        rospy.wait_for_service(MANAGER + '/load_nodelet', TIMEOUT)
        load = rospy.ServiceProxy(MANAGER + '/load_nodelet', NodeletLoad)
        cases = [('bad_workers', 'workers', -1), ('bad_scale', 'image_scale', 1.5), ('bad_pending', 'max_pending', -2)]
        for name, key, value in cases:
            rospy.set_param('/%s/%s' % (name, key), value)
            try:
                ok = load(name='/' + name, type='visual_collision_learning/FeatureExtractor', remap_source_args=[],
                          remap_target_args=[], my_argv=[], bond_id='').success
            except rospy.ServiceException:
                ok = False  # Debian's manager rethrows the nodelet's exception after unregistering it
            self.assertFalse(ok, '%s = %s loaded' % (key, value))
        expected = ['/%s/%s' % (name, key) for name, key, _ in cases]
        wait_until(lambda: all(any(e in m for m in seen) for e in expected), 10.0)
        log_sub.unregister()
        missing = [e for e in expected if not any(e in m for m in seen)]
        self.assertFalse(missing, 'errors that did not name their parameter: %s; last log lines: %s' %
                         (missing, seen[-5:]))


if __name__ == '__main__':
    rostest.rosrun('visual_collision_learning', 'feature_burst', FeatureBurstTest)
