#!/usr/bin/python3
"""Broken scene parameters make the Simulator's load fail with a message naming the parameter, while the
manager keeps running and still loads a good simulator afterwards. The HeapTrim housekeeping nodelet likewise
refuses a period that is not > 0."""
import glob
import os
import re
import unittest

import rospy
import rosparam
import rostest
from nodelet.srv import NodeletList, NodeletLoad, NodeletUnload

MANAGER = '/vcl_manager'

# (name, parameter overrides on top of the default scene, text the error must contain)
CASES = [
    ('negative_link', {'arm/link_length': [-0.3, 0.25]}, 'arm.link_length[0]'),
    ('empty_range', {'arm/q_max': [0.0, 2.6]}, 'arm.q_max[0]'),
    ('nan_focal', {'camera/fx': float('nan')}, 'camera.fx'),
    ('unknown_key', {'arm/link_lenght': [0.3, 0.25]}, 'link_lenght'),
    ('camera_away', {'camera/look_at': [0.12, 0.17, 2.0]}, 'camera'),
    ('zero_obstacle', {'obstacles': [{'name': 'flat', 'position': [0.5, 0.5, 0.0], 'size': [0.1, 0.0, 0.1]}]},
     'obstacles[0].size[1]'),
    ('wrong_type', {'camera/width': 'wide'}, 'camera/width'),
    ('bad_texture', {'textures/arm': 'shiny'}, 'textures/arm'),
    ('bad_obstacle_texture', {'textures/obstacles': 'glass'}, 'textures/obstacles'),
    ('test_box_turned_too_far', {'test_box/yaw': 3.0}, 'test_box.yaw'),
    ('test_box_flat', {'test_box/size': [0.08, 0.08, 0.0]}, 'test_box.size[2]'),
    ('test_box_place_outside', {'test_box/place_b': [0.5, 1.5]}, 'test_box.place_b[1]'),
    ('test_box_unknown_key', {'test_box/hieght': 0.1}, 'hieght'),
]


def listen_to_rosout():
    """The /rosout lines from now on (a list that fills) and the subscription. The nodelets log their ConfigError or
    ParamError at FATAL level; rostest starts no rosout node, so there is no /rosout_agg. Returns once connected, so
    that the logs of what comes next are not missed."""
    from rosgraph_msgs.msg import Log
    seen = []
    sub = rospy.Subscriber('/rosout', Log, lambda m: seen.append(m.msg), queue_size=100)
    deadline = rospy.get_time() + 10
    while sub.get_num_connections() == 0 and rospy.get_time() < deadline:
        rospy.sleep(0.05)
    return seen, sub


class BadParamsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_bad_params')
        rospy.wait_for_service(MANAGER + '/load_nodelet', 30)
        cls.load = rospy.ServiceProxy(MANAGER + '/load_nodelet', NodeletLoad)
        cls.list = rospy.ServiceProxy(MANAGER + '/list', NodeletList)
        cls.unload = rospy.ServiceProxy(MANAGER + '/unload_nodelet', NodeletUnload)
        scene_file = rospy.get_param('~default_scene')
        cls.scene = rosparam.load_file(scene_file)[0][0]

    def load_with(self, name, overrides, scene=None):
        ns = '/' + name
        rospy.set_param(ns, self.scene if scene is None else scene)
        for key, value in overrides.items():
            rospy.set_param(ns + '/' + key, value)
        try:
            return self.load(name=ns, type='visual_collision_learning/Simulator', remap_source_args=[],
                             remap_target_args=[], my_argv=[], bond_id='').success
        except rospy.ServiceException:
            # Debian's manager rethrows the nodelet's exception after unregistering it: the load failed.
            return False

    def test_each_bad_scene_fails_the_load_and_the_manager_survives(self):
        for name, overrides, _ in CASES:
            self.assertFalse(self.load_with(name, overrides), '%s: load succeeded with a broken scene' % name)
            names = self.list().nodelets  # the manager still answers
            self.assertNotIn('/' + name, names)
        self.assertTrue(self.load_with('good_simulator', {}), 'a valid scene did not load after the failures')
        self.assertIn('/good_simulator', self.list().nodelets)

    def test_every_shipped_scene_loads(self):
        # make eval runs all of config/scenes/: each must pass the simulator's validation (camera sees the arm, the
        # test box fits, every key known) before a run of minutes finds out.
        scenes = sorted(glob.glob(os.path.join(os.path.dirname(rospy.get_param('~default_scene')), '*.yaml')))
        self.assertGreaterEqual(len(scenes), 6, scenes)
        for path in scenes:
            name = 'scene_' + os.path.splitext(os.path.basename(path))[0]
            self.assertTrue(self.load_with(name, {}, rosparam.load_file(path)[0][0]), '%s did not load' % path)
            self.assertTrue(self.unload(name='/' + name).success, name)

    def test_error_names_the_parameter(self):
        seen, sub = listen_to_rosout()
        for name, overrides, text in CASES:
            self.load_with(name + '_log', overrides)
        deadline = rospy.get_time() + 10
        missing = [t for _, _, t in CASES]
        while missing and rospy.get_time() < deadline:
            missing = [t for t in missing if not any(t in m for m in seen)]
            rospy.sleep(0.1)
        sub.unregister()
        self.assertFalse(missing, 'errors that did not name their parameter: %s; %d log lines, last: %s' %
                         (missing, len(seen), seen[-5:]))

    def test_heap_trim_refuses_a_bad_period_and_loads_a_good_one(self):
        seen, sub = listen_to_rosout()

        def load(name, period):
            rospy.set_param('/%s/period' % name, period)
            try:
                return self.load(name='/' + name, type='visual_collision_learning/HeapTrim', remap_source_args=[],
                                 remap_target_args=[], my_argv=[], bond_id='').success
            except rospy.ServiceException:
                return False

        for name, period in (('trim_negative', -1.0), ('trim_zero', 0.0), ('trim_nan', float('nan'))):
            self.assertFalse(load(name, period), '%s: HeapTrim loaded with period %s' % (name, period))
            self.assertNotIn('/' + name, self.list().nodelets)
        self.assertTrue(load('trim_good', 0.5), 'HeapTrim did not load with period 0.5')
        from std_srvs.srv import Trigger
        rospy.wait_for_service('/trim_good/trim', 10)
        rospy.sleep(2.0)  # four periods
        answer = rospy.ServiceProxy('/trim_good/trim', Trigger)()
        self.assertTrue(answer.success, answer.message)
        m = re.match(r'resident (\d+) -> (\d+) kB \((\d+) periodic trims so far\)$', answer.message)
        self.assertIsNotNone(m, answer.message)
        self.assertGreater(int(m.group(2)), 0, answer.message)
        self.assertGreaterEqual(int(m.group(3)), 2, 'the timer did not trim: ' + answer.message)
        deadline = rospy.get_time() + 10
        while rospy.get_time() < deadline and not any('trim_negative/period: must be > 0' in m for m in seen):
            rospy.sleep(0.1)
        sub.unregister()
        self.assertTrue(any('trim_negative/period: must be > 0' in m for m in seen), seen[-5:])
        self.assertTrue(self.unload(name='/trim_good').success)

    def test_camera_transport_that_is_not_installed_is_refused_naming_the_parameter_and_the_way_round(self):
        seen, sub = listen_to_rosout()
        rospy.set_param('/adapter_bad_transport', {'joint_names': ['joint1', 'joint2'], 'image_transport': 'no_such_transport',
                                                   'arm': {'q_min': [0.0, 0.87], 'q_max': [0.87, 2.6]}})
        try:
            ok = self.load(name='/adapter_bad_transport', type='visual_collision_learning/PositionCommandAdapter',
                           remap_source_args=[], remap_target_args=[], my_argv=[], bond_id="").success
        except rospy.ServiceException:
            ok = False
        self.assertFalse(ok, 'the adapter loaded with an image transport that does not exist')
        want = "adapter_bad_transport/image_transport: the image transport 'no_such_transport' is not installed"
        deadline = rospy.get_time() + 10
        while rospy.get_time() < deadline and not any(want in m and 'camera_compressed:=true' in m for m in seen):
            rospy.sleep(0.1)
        sub.unregister()
        self.assertTrue(any(want in m and 'camera_compressed:=true' in m for m in seen), seen[-5:])
        self.assertNotIn('/adapter_bad_transport', self.list().nodelets)


if __name__ == '__main__':
    rostest.rosrun('visual_collision_learning', 'simulator_bad_params', BadParamsTest)

