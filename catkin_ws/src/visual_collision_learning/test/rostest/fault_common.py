"""Shared by the fault tests (test_fault_*.py): load and unload nodelets in the test's manager, run the driver once
and collect what it said (experiment/status, the body topic, /rosout)."""
import os
import threading
import time

import rospy
from nodelet.srv import NodeletLoad, NodeletUnload
from rosgraph_msgs.msg import Log

from visual_collision_learning.msg import BodyObservation, ExperimentStatus

MANAGER = 'vcl_manager'
DRIVER = '/experiment_driver'


def trace(line):
    """A line in $VCL_FAULT_TRACE (when set): where a hung fault test stood."""
    path = os.environ.get('VCL_FAULT_TRACE')
    if path:
        with open(path, 'a') as f:
            f.write('%.3f %s\n' % (time.time(), line))


def load(name, kind):
    rospy.wait_for_service(MANAGER + '/load_nodelet', 30)
    proxy = rospy.ServiceProxy(MANAGER + '/load_nodelet', NodeletLoad)
    trace('load ' + name)
    return proxy(name=name, type='visual_collision_learning/' + kind, remap_source_args=[], remap_target_args=[],
                 my_argv=[], bond_id='').success


def unload(name):
    rospy.wait_for_service(MANAGER + '/unload_nodelet', 30)
    trace('unload ' + name)
    return rospy.ServiceProxy(MANAGER + '/unload_nodelet', NodeletUnload)(name=name).success


class RunWatch:
    """What one driver run reports: probe ids (experiment/status), bodies (body), log lines (/rosout), its end."""

    def __init__(self):
        self.lock = threading.RLock()  # warnings() is called with it held, in the failure messages
        self.done = threading.Event()
        self.probes, self.bodies, self.logs = [], [], []
        self.final_phase = None
        self.subs = [rospy.Subscriber('experiment/status', ExperimentStatus, self._status, queue_size=1000),
                     rospy.Subscriber('body', BodyObservation, self._body, queue_size=1000),
                     rospy.Subscriber('/rosout', Log, self._log, queue_size=1000)]

    def _status(self, m):
        with self.lock:
            if m.probe_id:
                self.probes.append(m.probe_id)
            if m.experiment_done:
                self.final_phase = m.phase
        if m.experiment_done:
            self.done.set()

    def _body(self, m):
        with self.lock:
            self.bodies.append(m.id)

    def _log(self, m):
        with self.lock:
            self.logs.append((m.level, m.msg))

    def warnings(self, text):
        with self.lock:
            return [msg for level, msg in self.logs if level >= Log.WARN and text in msg]

    def close(self):
        for s in self.subs:
            s.unregister()


def run_driver(test, watch, timeout, during=None):
    """Loads the driver, runs `during()` (if given) while it runs, waits for its end, unloads it."""
    rospy.sleep(1.0)  # our subscriptions connect before the first status
    test.assertTrue(load(DRIVER, 'ExperimentDriver'), 'the driver did not load')
    try:
        if during:
            during()
        test.assertTrue(watch.done.wait(timeout), 'the driver did not end within %.0f s; last log lines: %s' %
                        (timeout, watch.logs[-8:]))
        rospy.sleep(1.0)  # the last bodies
    finally:
        unload(DRIVER)
        trace('driver unloaded')
