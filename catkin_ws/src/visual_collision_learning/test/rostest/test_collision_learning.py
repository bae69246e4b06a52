#!/usr/bin/python3
"""Driving link 2 into a box makes the collision learner memorise features and recognise them at the box."""
import os
import threading
import unittest

import rospy
import rostest

from visual_collision_learning.msg import CollisionState, ExperimentStatus, GroundTruthState

CONTACT_M = 0.01
CLEAR_M = 0.02  # an image this far from the box is no contact by any reading (the body 3 cm or more off the locus)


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
        geometry_path = rospy.get_param('~geometry_path')
        for path in (memory_path, geometry_path):
            if os.path.exists(path):
                os.remove(path)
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
            # The memorised features, by the consistent recogniser (the default is the geometric one).
            names = list(states[test[0]].recognizer_names)
            self.assertIn('consistent', names)
            consistent = names.index('consistent')
            recognised = [i for i in contact if states[i].recognizer_collision[consistent]]
            self.assertGreater(len(recognised), 0, 'no contact image of the test set was recognised as a collision by '
                                                   'the memorised features (consistent recogniser)')
            # The default recogniser's verdict comes with where it saw the collision.
            for i in test:
                if states[i].collision:
                    self.assertGreater(len(states[i].collision_features), 0)
            # The geometric recogniser: the body where pushes were blocked, relative to the box.
            self.assertIn('geometric', names)
            geometric = {i: states[i].recognizer_collision[names.index('geometric')] for i in test}
            self.assertTrue(any(geometric[i] for i in contact),
                            'the geometric recogniser recognised none of %d contact images' % len(contact))
            clear = [i for i in test if distances.get(i, 0.0) > CLEAR_M]
            fired = [(i, round(distances[i], 3)) for i in clear if geometric[i]]
            self.assertEqual(fired, [], 'the geometric recogniser fired on images well away from the box')
        # The memory was written when learning was switched off, checked and whole.
        self.assertTrue(os.path.exists(memory_path), memory_path)
        with open(memory_path) as f:
            text = f.read()
        self.assertIn('format: vcl_collision_features', text)
        self.assertTrue(text.rstrip().splitlines()[-1].startswith('checksum_fnv1a64: '))
        # And the contact geometry: the box's features and the contact postures.
        self.assertTrue(os.path.exists(geometry_path), geometry_path)
        with open(geometry_path) as f:
            text = f.read()
        self.assertIn('format: vcl_contact_geometry', text)
        counts = dict(line.split(': ') for line in text.splitlines() if line.split(': ')[0] in ('obstacle_count', 'locus_count'))
        self.assertGreater(int(counts['obstacle_count']), 3, 'too few obstacle features learnt')
        self.assertGreater(int(counts['locus_count']), 0, 'no contact posture learnt')


if __name__ == '__main__':
    rostest.rosrun('visual_collision_learning', 'collision_learning', CollisionLearningTest)
