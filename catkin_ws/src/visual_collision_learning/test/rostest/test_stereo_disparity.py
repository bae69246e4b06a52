#!/usr/bin/python3
"""stereo_image_proc's disparity on the simulator's stereo pair agrees with the simulator's depth."""
import threading
import unittest

import numpy as np
import rospy
import rostest
from sensor_msgs.msg import CameraInfo, Image
from stereo_msgs.msg import DisparityImage

from visual_collision_learning.msg import MotorCommand, StepResult


def image_to_array(msg, dtype, channels=1):
    a = np.frombuffer(msg.data, dtype=dtype)
    return a.reshape(msg.height, msg.width, channels) if channels > 1 else a.reshape(msg.height, msg.width)


class StereoDisparityTest(unittest.TestCase):
    def test_disparity_matches_depth(self):
        rospy.init_node('test_stereo_disparity')
        cond = threading.Condition()
        got = {}

        def keep(name):
            def cb(msg):
                with cond:
                    got.setdefault(name, {})[msg.header.stamp.to_nsec()] = msg
                    cond.notify_all()
            return cb

        subs = [rospy.Subscriber('disparity', DisparityImage, keep('disparity'), queue_size=5),
                rospy.Subscriber('stereo/depth/image_raw', Image, keep('depth'), queue_size=5),
                rospy.Subscriber('stereo/right/camera_info', CameraInfo, keep('info'), queue_size=5)]
        pub = rospy.Publisher('arm/command', MotorCommand, queue_size=5)
        deadline = rospy.get_time() + 30
        while (pub.get_num_connections() == 0 or subs[0].get_num_connections() == 0) and rospy.get_time() < deadline:
            rospy.sleep(0.05)
        # Commands until one frame has disparity, depth and camera_info with the same stamp.
        common = set()
        for i in range(20):
            pub.publish(MotorCommand(id=i + 1, mode=MotorCommand.RELATIVE, q=[0.01, 0.0]))
            with cond:
                cond.wait_for(lambda: set(got.get('disparity', {})) & set(got.get('depth', {})) & set(got.get('info', {})), 3.0)
                common = set(got.get('disparity', {})) & set(got.get('depth', {})) & set(got.get('info', {}))
            if common:
                break
        self.assertTrue(common, 'no disparity image arrived with the depth of the same frame')
        stamp = sorted(common)[-1]
        disp_msg, depth_msg, info = got['disparity'][stamp], got['depth'][stamp], got['info'][stamp]
        fx, baseline = info.P[0], -info.P[3] / info.P[0]
        self.assertAlmostEqual(disp_msg.f, fx, places=6)
        self.assertAlmostEqual(disp_msg.T, baseline, places=6)

        disparity = image_to_array(disp_msg.image, np.float32)
        depth = image_to_array(depth_msg, np.float32)
        valid = np.isfinite(depth) & (disparity > disp_msg.min_disparity) & (disparity < disp_msg.max_disparity)
        self.assertGreater(valid.mean(), 0.3, 'stereo_image_proc matched too few pixels: %.2f' % valid.mean())
        expected = fx * baseline / depth[valid]
        error = np.abs(disparity[valid] - expected)
        # Block matching is accurate to a pixel on texture; it errs near depth edges.
        self.assertLess(np.median(error), 0.5, 'median disparity error %.2f px' % np.median(error))
        self.assertGreater((error < 1.0).mean(), 0.9, 'only %.2f of pixels within 1 px' % (error < 1.0).mean())


if __name__ == '__main__':
    rostest.rosrun('visual_collision_learning', 'stereo_image_proc', StereoDisparityTest)
