"""What the studies read from a bag of the collision phase: per command, the SIFT of its after-image (the package's
parameters), its step, ground truth and collision_state, and the learning switches. Needs python3-opencv."""
import cv2
import numpy as np
import rosbag


def load(bag_path, cache=None):
    """extract(bag_path), kept in `cache` (a pickle) when given: SIFT over a whole phase takes minutes."""
    import os
    import pickle
    if cache and os.path.exists(cache):
        with open(cache, 'rb') as f:
            return pickle.load(f)
    rec = extract(bag_path)
    if cache:
        with open(cache, 'wb') as f:
            pickle.dump(rec, f)
    return rec


def extract(bag_path):
    """{command id: stamp, step (stamp, q_before, q_after, dq_commanded, accepted), truth (least obstacle distance,
    blocked, obstacle names), cs (collision_state fields), switches ({after_id: learning}), xy, size, de}."""
    bag = rosbag.Bag(bag_path)
    imgs, steps, truth, cs, status = {}, {}, {}, {}, {}
    for topic, m, t in bag.read_messages(topics=['stereo/left/image_raw', 'arm/step', 'ground_truth/state', 'collision_state', 'collision_learner/learning']):
        if topic == 'stereo/left/image_raw':
            a = np.frombuffer(m.data, np.uint8).reshape(m.height, m.width, -1)
            imgs[m.header.stamp.to_nsec()] = cv2.cvtColor(a, cv2.COLOR_RGB2GRAY)
        elif topic == 'arm/step': steps[m.id] = (m.header.stamp.to_nsec(), list(m.q_before), list(m.q_after), list(m.dq_commanded), m.accepted)
        elif topic == 'ground_truth/state': truth[m.id] = (min(m.obstacle_distances) if m.obstacle_distances else np.nan, m.blocked, tuple(m.obstacle_names))
        elif topic == 'collision_state': cs[m.id] = dict(blocked=m.blocked, assessed=m.assessed, body=(m.body_position.x, m.body_position.y),
                                                        obs=tuple(m.observed_motion_px), pred=tuple(m.predicted_motion_px), coll=m.collision)
        else: status[m.after_id] = m.learning
    sift = cv2.SIFT_create(0, 3, 0.04, 10.0, 1.6)
    rec = {}
    for i in sorted(steps):
        st = steps[i][0]
        if st not in imgs: continue
        kp, de = sift.detectAndCompute(imgs[st], None)
        rec[i] = dict(stamp=st, step=steps[i], truth=truth.get(i), cs=cs.get(i), switches=status,
                      xy=np.array([k.pt for k in kp], np.float32), size=np.array([k.size for k in kp], np.float32), de=de)
        if len(rec) % 100 == 0: print(len(rec), file=sys.stderr)
    return rec

