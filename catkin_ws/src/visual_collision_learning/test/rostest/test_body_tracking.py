#!/usr/bin/python3
"""After body_acquisition the body tracker follows one part of the arm: every body/tracked observation of the
Jacobian sweep is found (bar a few), lies on the arm in the simulator's label image, and always on the same
link; the Jacobian grid learnt from body/tracked is valid in every cell."""
import collections
import threading
import unittest

import rospy
import rostest
from sensor_msgs.msg import Image

from visual_collision_learning.msg import BodyObservation, ExperimentStatus, JacobianGrid
from launch_processes import TIME_SCALE

# Wall time on 2 cores: ~20 s to the end of body_acquisition (20 poses), ~32 s for the sweep; time-limit 150 s.
ACQUISITION_TIMEOUT = 60.0 * TIME_SCALE  # [s] from the test's start to the end of body_acquisition
SWEEP_TIMEOUT = 80.0 * TIME_SCALE  # [s] from there to experiment_done (3 x 3 sweep, 2 held-out, 2 sequential)
LINK_LABELS = (1, 2)         # ground_truth/labels: 0 background, 1 link 1, 2 link 2, 10+i obstacle i
MAX_NOT_FOUND_SHARE = 0.05
MIN_CHECKED = 40


class BodyTrackingTest(unittest.TestCase):
    def test_tracked_body_stays_on_one_link(self):
        rospy.init_node('test_body_tracking')
        lock = threading.Lock()
        acquired, done = threading.Event(), threading.Event()
        tracked = {}                 # command id -> BodyObservation
        labels = {}                  # stamp [ns] -> label image
        acquisition = {'last_probe': None}
        final = {}

        def on_status(m):
            with lock:
                if m.phase == 'body_acquisition' and m.probe_id:
                    acquisition['last_probe'] = m.probe_id
            if m.phase == 'body_acquisition' and m.phase_done:
                acquired.set()
            if m.experiment_done:
                final['phase'] = m.phase
                done.set()

        def on_tracked(m):
            with lock:
                tracked[m.id] = m

        def on_labels(m):
            with lock:
                labels[m.header.stamp.to_nsec()] = m

        rospy.Subscriber('experiment/status', ExperimentStatus, on_status, queue_size=100)
        rospy.Subscriber('body/tracked', BodyObservation, on_tracked, queue_size=200)
        rospy.Subscriber('ground_truth/labels', Image, on_labels, queue_size=50, buff_size=2 ** 24, tcp_nodelay=True)

        self.assertTrue(acquired.wait(ACQUISITION_TIMEOUT),
                        'body_acquisition did not end within %.0f s (experiment/status phase_done)' % ACQUISITION_TIMEOUT)
        self.assertTrue(done.wait(SWEEP_TIMEOUT),
                        'jacobian_learning did not end within %.0f s of body_acquisition (experiment/status '
                        'experiment_done)' % SWEEP_TIMEOUT)
        self.assertEqual(final['phase'], 'done', 'the driver aborted the run')
        # The driver waited for each probe's body/tracked; the last label image may still be on its way.
        rospy.sleep(0.5)

        with lock:
            last_probe = acquisition['last_probe']
            self.assertIsNotNone(last_probe, 'experiment/status named no body_acquisition probe')
            # The tracker has no model before body_acquisition ends: it stays silent until then.
            early = sorted(i for i in tracked if i <= last_probe)
            self.assertEqual(early, [], 'body/tracked before the model was built (last acquisition probe %d)' %
                             last_probe)
            checked = [tracked[i] for i in sorted(tracked)]
            label_of = {}
            for m in checked:
                stamp = m.header.stamp.to_nsec()
                self.assertIn(stamp, labels, 'no ground_truth/labels image with the stamp of command %d' % m.id)
                label_of[m.id] = labels[stamp]

        self.assertGreaterEqual(len(checked), MIN_CHECKED,
                                'only %d body/tracked observations after the model was built' % len(checked))
        for m in checked:
            self.assertTrue(0.0 <= m.confidence <= 1.0, 'command %d: confidence %g' % (m.id, m.confidence))
        not_found = [m.id for m in checked if not m.found]
        self.assertLessEqual(len(not_found), MAX_NOT_FOUND_SHARE * len(checked),
                             'not found for %d of %d commands: %s (%s)' %
                             (len(not_found), len(checked), not_found,
                              '; '.join(sorted({m.reason for m in checked if not m.found}))))

        on_link = {}
        for m in checked:
            if not m.found:
                continue
            img = label_of[m.id]
            self.assertEqual(img.encoding, 'mono8')
            u, v = int(round(m.position.x)), int(round(m.position.y))
            self.assertTrue(0 <= u < img.width and 0 <= v < img.height,
                            'command %d: tracked point (%.1f, %.1f) outside the image' % (m.id, m.position.x, m.position.y))
            label = img.data[v * img.step + u]
            self.assertIn(label, LINK_LABELS, 'command %d: tracked point (%.1f, %.1f) has label %d, not on the arm' %
                          (m.id, m.position.x, m.position.y, label))
            on_link[m.id] = label
        counts = collections.Counter(on_link.values())
        rospy.loginfo('body/tracked: %d observations checked, %d not found %s, on link(s) %s', len(checked),
                      len(not_found), not_found, dict(counts))
        modal, _ = counts.most_common(1)[0]
        elsewhere = sorted(i for i, label in on_link.items() if label != modal)
        self.assertEqual(elsewhere, [], 'tracked on link %d, but on the other link for commands %s' % (modal, elsewhere))

        # The grid learnt from body/tracked (latched, so a late subscriber gets it). The estimator learns from the
        # same messages as the driver waits for, in its own callback queue: on a loaded machine its last cells may
        # come a moment after the driver is done.
        deadline = rospy.Time.now() + rospy.Duration(20)
        grid = rospy.wait_for_message('jacobian_grid', JacobianGrid, timeout=10)
        while list(grid.valid) != [1] * 9 and rospy.Time.now() < deadline:
            try:
                grid = rospy.wait_for_message('jacobian_grid', JacobianGrid, timeout=2)
            except rospy.ROSException:
                pass
        self.assertEqual((grid.n1, grid.n2), (3, 3))
        self.assertEqual(list(grid.valid), [1] * 9, 'invalid cells 20 s after the run: %s (samples %s)' %
                         (list(grid.valid), list(grid.samples)))


if __name__ == '__main__':
    rostest.rosrun('visual_collision_learning', 'body_tracking', BodyTrackingTest)
