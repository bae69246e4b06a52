#!/usr/bin/python3
"""Live parameters (dynamic_reconfigure under <nodelet>/live): they start from the YAML, a valid change reaches the
nodelet's own parameter and is applied, and a value the nodelet's YAML validation refuses (inside the .cfg's slider
range) is refused: the old value stays in the reply, on the parameter server and in the nodelet, which runs on."""
import sys
import time
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from rosgraph_msgs.msg import Log

PKG = 'visual_collision_learning'


class LiveParamsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_live_params')
        cls.logs = []
        rospy.Subscriber('/rosout', Log, lambda m: cls.logs.append(m.msg), queue_size=100)
        cls.detector = dynamic_reconfigure.client.Client('/body_detector/live', timeout=30)
        cls.planner = dynamic_reconfigure.client.Client('/planner/live', timeout=30)
        cls.learner = dynamic_reconfigure.client.Client('/collision_learner/live', timeout=30)

    def said(self, text, timeout=5.0):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if any(text in line for line in self.logs):
                return True
            time.sleep(0.05)
        return False

    def test_1_live_values_start_from_the_yaml(self):
        config = self.detector.get_configuration(timeout=10)
        self.assertAlmostEqual(config['matching__ratio'], 0.7, msg='the .cfg default (0.8) instead of the YAML value')
        self.assertAlmostEqual(config['mean_shift__position_bandwidth_px'],
                               rospy.get_param('/body_detector/mean_shift/position_bandwidth_px'))
        self.assertAlmostEqual(self.planner.get_configuration(timeout=10)['value_iteration__gamma'],
                               rospy.get_param('/planner/value_iteration/gamma'))

    def test_2_a_valid_change_reaches_the_nodelet(self):
        reply = self.detector.update_configuration({'matching__ratio': 0.75, 'min_cluster_size': 7})
        self.assertAlmostEqual(reply['matching__ratio'], 0.75)
        self.assertAlmostEqual(rospy.get_param('/body_detector/matching/ratio'), 0.75)
        self.assertEqual(rospy.get_param('/body_detector/min_cluster_size'), 7)
        self.assertTrue(self.said('/body_detector/live: live parameters applied'), self.logs[-5:])
        reply = self.learner.update_configuration({'switcher__sigma_px': 4.0, 'consistent__min_matches': 5})
        self.assertAlmostEqual(reply['switcher__sigma_px'], 4.0)
        self.assertAlmostEqual(rospy.get_param('/collision_learner/switcher/sigma_px'), 4.0)
        self.assertEqual(rospy.get_param('/collision_learner/consistent/min_matches'), 5)
        self.assertTrue(self.said('/collision_learner/live: live parameters applied'), self.logs[-5:])
        reply = self.planner.update_configuration({'value_iteration__gamma': 0.5})
        self.assertAlmostEqual(reply['value_iteration__gamma'], 0.5)
        self.assertAlmostEqual(rospy.get_param('/planner/value_iteration/gamma'), 0.5)

    def test_3_a_value_the_yaml_refuses_is_refused(self):
        before = self.detector.get_configuration(timeout=10)['matching__ratio']
        reply = self.detector.update_configuration({'matching__ratio': 0.0})  # the slider allows 0; (0, 1] does not
        self.assertAlmostEqual(reply['matching__ratio'], before)
        self.assertAlmostEqual(rospy.get_param('/body_detector/matching/ratio'), before)
        self.assertTrue(self.said('matching.ratio'), 'no error naming matching.ratio: %s' % self.logs[-5:])
        gamma = self.planner.get_configuration(timeout=10)['value_iteration__gamma']
        reply = self.planner.update_configuration({'value_iteration__gamma': 1.0})  # gamma in (0, 1)
        self.assertAlmostEqual(reply['value_iteration__gamma'], gamma)
        self.assertAlmostEqual(rospy.get_param('/planner/value_iteration/gamma'), gamma)
        self.assertTrue(self.said('value_iteration.gamma'), 'no error naming gamma: %s' % self.logs[-5:])
        sigma = self.learner.get_configuration(timeout=10)['switcher__sigma_px']
        reply = self.learner.update_configuration({'switcher__sigma_px': 0.0})  # sigma in (0, 1e4]
        self.assertAlmostEqual(reply['switcher__sigma_px'], sigma)
        self.assertAlmostEqual(rospy.get_param('/collision_learner/switcher/sigma_px'), sigma)
        self.assertTrue(self.said('switcher.sigma_px'), 'no error naming sigma_px: %s' % self.logs[-5:])
        # The nodelets run on: they answer again.
        self.assertAlmostEqual(self.detector.update_configuration({'matching__ratio': 0.8})['matching__ratio'], 0.8)


if __name__ == '__main__':
    rostest.rosrun(PKG, 'live_params', LiveParamsTest, sys.argv)
