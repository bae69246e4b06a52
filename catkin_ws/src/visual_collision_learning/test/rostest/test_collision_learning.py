#!/usr/bin/python3
"""Driving link 2 into a box makes the collision learner memorise features and recognise them at the box."""
import os
import threading
import unittest

import rospy
import rostest

from visual_collision_learning.msg import CollisionState, ExperimentStatus, GroundTruthState

CONTACT_M = 0.01


def summary(states):
    """What the learner made of the learning steps, for the failure messages."""
    learned = [s for s in states if s.blocked and s.responsible_model > 0]
    return ('%d collision_state, %d with the joints stopped, %d blocked with the static model responsible; in those '
            '%d features emerged, %d filtered, %d memorised (%d of them where the joints moved as commanded)' %
            (len(states), sum(not s.joints_moved for s in states), len(learned), sum(s.emerged for s in learned),
             sum(s.noise_filtered for s in learned), sum(s.memorised for s in learned),
             sum(s.memorised for s in learned if s.joints_moved)))


class CollisionLearningTest(unittest.TestCase):
    def test_memorises_at_contact_and_recognises_at_the_box(self):
        rospy.init_node('test_collision_learning')
        memory_path = rospy.get_param('~memory_path')
        if os.path.exists(memory_path):
            os.remove(memory_path)
        lock = threading.Lock()
        done = threading.Event()
        states, distances, sets = {}, {}, {}

        def on_status(m):
            with lock:
                if m.probe_id:
                    sets[m.probe_id] = m.phase
            if m.experiment_done:
                done.set()

        def on_state(m):
            with lock:
                states[m.id] = m

        def on_truth(m):
            with lock:
                if m.obstacle_distances:
                    distances[m.id] = min(m.obstacle_distances)

        rospy.Subscriber('experiment/status', ExperimentStatus, on_status, queue_size=100)
        rospy.Subscriber('collision_state', CollisionState, on_state, queue_size=100)
        rospy.Subscriber('ground_truth/state', GroundTruthState, on_truth, queue_size=100)
        self.assertTrue(done.wait(380), 'the driver did not finish jacobian_learning and collision_learning')
        rospy.sleep(1.0)  # the last collision_state and ground truth
        with lock:
            learning = [states[i] for i, s in sets.items() if s == 'collision_learning' and i in states]
            test = [i for i, s in sets.items() if s == 'collision_test_a']
            self.assertGreater(len(learning), 10, 'too few collision_state messages while learning')
            # The static model (Eq. 6) was created and became responsible at a contact, and features were memorised.
            self.assertTrue(any(len(s.model_names) == 2 for s in learning), 'the static model was never created')
            memorised = sum(s.memorised for s in learning)
            self.assertGreater(memorised, 0, 'no feature memorised while pushing into the box (%s)' % summary(learning))
            # At a push the box stopped (the joints did not move as commanded), not in a free move misread as one.
            self.assertTrue(any(s.memorised and not s.joints_moved for s in learning),
                            'features memorised only where the arm moved freely (%s)' % summary(learning))
            self.assertTrue(all(i in states for i in test), 'a test image got no collision_state')
            contact = [i for i in test if distances.get(i, 1.0) <= CONTACT_M]
            self.assertGreater(len(contact), 0, 'the test set has no contact image')
            recognised = [i for i in contact if states[i].collision]
            self.assertGreater(len(recognised), 0, 'no contact image of the test set was recognised as a collision')
            for i in recognised:
                self.assertGreater(len(states[i].collision_features), 0)
        # The memory was written when learning was switched off, checked and whole.
        self.assertTrue(os.path.exists(memory_path), memory_path)
        with open(memory_path) as f:
            text = f.read()
        self.assertIn('format: vcl_collision_features', text)
        self.assertTrue(text.rstrip().splitlines()[-1].startswith('checksum_fnv1a64: '))


if __name__ == '__main__':
    rostest.rosrun('visual_collision_learning', 'collision_learning', CollisionLearningTest)
