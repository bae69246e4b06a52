#!/usr/bin/python3
"""Plays a recorded run's inputs to the learners at the pace the learners set (offline.launch).

rosbag play keeps the bag's clock, whatever the learners' pace: where the re-run is slower than the live run was
(SIFT on a busy machine), frames queue up, drop, and the metrics differ. Live, the driver waited for the learners'
outputs before it sent the next command; this player waits in the same places. Before publishing an input, it waits
until the learners have published as many outputs (body, body/tracked, collision_state) as the bag holds before that
input, so each input reaches the learners after what it followed live. The bag's stamps drive /clock.

Private params: ~bag (required), ~inputs (the topics to play), ~outputs (the topics that pace it), ~timeout [s] for
one output (then it says which and goes on), ~ready (topics whose publishers must be up before playing: the learners
and the evaluator), ~wait_subscribers [s] for them and for every input to have a subscriber.
"""
import sys
import threading
import time

import rosbag
import roslib.message
import rospy
from rosgraph_msgs.msg import Clock

INPUTS = ['stereo/left/image_raw', 'stereo/left/camera_info', 'stereo/depth/image_raw', 'arm/command', 'arm/step',
          'experiment/status', 'reach/goal', 'reach/result', 'collision_learner/learning', 'ground_truth/labels',
          'ground_truth/state']
OUTPUTS = ['body', 'body/tracked', 'collision_state']
# Advertised by each learner and the evaluator in the same onInit that subscribes them: once all are, nobody misses
# the first frames. (Nodelets in one manager share its connections, so a connected topic says nothing about them.)
READY = ['features', 'body', 'body/tracked', 'jacobian_grid', 'collision_state', 'evaluation/written']
# The live learning switches arrive where the re-run's own learner publishes them: replayed under another name.
RENAMED = {'collision_learner/learning': 'collision_learner/recorded_learning'}


class Pace:
    """Counts the re-run's outputs per topic and waits for a count."""

    def __init__(self, topics):
        self.seen = {t: 0 for t in topics}
        self.lock = threading.Lock()
        self.subs = [rospy.Subscriber(t, rospy.AnyMsg, self._count, callback_args=t, queue_size=1000) for t in topics]

    def _count(self, _msg, topic):
        with self.lock:  # one thread per publisher connection
            self.seen[topic] += 1

    def wait(self, topic, count, timeout):
        deadline = time.monotonic() + timeout
        while self.seen[topic] < count:
            if rospy.is_shutdown():
                return False
            if time.monotonic() > deadline:
                return False
            time.sleep(0.002)
        return True


def main():
    rospy.init_node('offline_player')
    path = rospy.get_param('~bag')
    inputs = rospy.get_param('~inputs', INPUTS)
    outputs = rospy.get_param('~outputs', OUTPUTS)
    ready = [rospy.resolve_name(t) for t in rospy.get_param('~ready', READY)]
    timeout = float(rospy.get_param('~timeout', 20.0))
    wait_subscribers = float(rospy.get_param('~wait_subscribers', 60.0))
    if timeout <= 0 or wait_subscribers <= 0:
        rospy.logfatal('offline_player: ~timeout and ~wait_subscribers must be > 0 s (got %s, %s)', timeout,
                       wait_subscribers)
        sys.exit(2)
    try:
        bag = rosbag.Bag(path)
    except (OSError, rosbag.ROSBagException) as e:
        rospy.logfatal('offline_player: cannot read the bag %s: %s', path, e)
        sys.exit(1)
    info = bag.get_type_and_topic_info().topics
    absent = [t for t in inputs if t not in info]
    if 'stereo/left/image_raw' not in info or 'arm/step' not in info:
        rospy.logfatal('offline_player: %s has no stereo/left/image_raw or arm/step: not a recorded run '
                       '(experiment.launch record:=true)', path)
        sys.exit(1)
    if absent:
        rospy.loginfo('offline_player: not in the bag (skipped): %s', ', '.join(absent))
    played = [t for t in inputs if t in info]
    # The installed message classes, by the bag's type names (reading a message of each would decompress the bag up
    # to the reaching phase's first goal: 6 s for make demo's). rospy publishes the bag's messages through them.
    types = {t: roslib.message.get_message_class(info[t].msg_type) for t in played}
    unknown = ['%s (%s)' % (t, info[t].msg_type) for t, c in types.items() if c is None]
    if unknown:
        rospy.logfatal('offline_player: no message package for %s: is the workspace sourced?', ', '.join(unknown))
        sys.exit(1)
    clock = rospy.Publisher('/clock', Clock, queue_size=10)
    pubs = {t: rospy.Publisher(RENAMED.get(t, t), types[t], queue_size=1000, latch=(t == 'experiment/status'))
            for t in played}
    pace = Pace([t for t in outputs if t in info])

    deadline = time.monotonic() + wait_subscribers
    while True:
        advertised = {topic for topic, _ in rospy.get_published_topics()}
        lonely = [RENAMED.get(t, t) for t, p in pubs.items() if p.get_num_connections() == 0] + \
            [t + ' (no publisher)' for t in ready if t not in advertised] + \
            [s.name + ' (not connected to the pace)' for s in pace.subs if s.get_num_connections() == 0]
        if not lonely:
            break
        if time.monotonic() > deadline or rospy.is_shutdown():
            rospy.logfatal('offline_player: no subscriber within %.0f s on %s: are the learners and the evaluator '
                           'running?', wait_subscribers, ', '.join(lonely))
            sys.exit(1)
        time.sleep(0.1)
    time.sleep(1.0)  # the last onInit's subscriptions follow its advertisements

    total = sum(info[t].message_count for t in played)
    recorded = {t: 0 for t in pace.seen}  # outputs the bag holds so far
    late, sent, started, done = 0, 0, time.monotonic(), False
    for topic, msg, t in bag.read_messages(topics=played + list(pace.seen)):
        if rospy.is_shutdown():
            return
        if topic in recorded:
            recorded[topic] += 1
            continue
        for out, count in recorded.items():
            if not pace.wait(out, count, timeout):
                if rospy.is_shutdown():
                    return
                late += 1
                rospy.logwarn_throttle(5.0, 'offline_player: the re-run has %d %s where the bag has %d by %.3f s into '
                                       'it: going on (the metrics may differ from the live run\'s)',
                                       pace.seen[out], out, count, t.to_sec() - bag.get_start_time())
                recorded[out] = pace.seen[out]  # wait no longer for the ones that did not come
        clock.publish(Clock(clock=t))
        pubs[topic].publish(msg)
        done = done or (topic == 'experiment/status' and msg.experiment_done)
        sent += 1
        if sent % 1000 == 0:
            rospy.loginfo('offline_player: %d/%d messages, %.0f s', sent, total, time.monotonic() - started)
    for out, count in recorded.items():
        if not pace.wait(out, count, timeout) and not rospy.is_shutdown():
            late += 1
            rospy.logwarn('offline_player: the re-run ends with %d %s where the bag has %d', pace.seen[out], out, count)
    rospy.loginfo('offline_player: played %d messages of %s in %.0f s; %s', sent, path, time.monotonic() - started,
                  'every output came as recorded' if late == 0 else '%d waits timed out' % late)
    if not done:
        # An interrupted live run: the evaluator waits for experiment_done for ever, and so would the report.
        rospy.logfatal('offline_player: %s holds no experiment/status with experiment_done (an interrupted run?): '
                       'no metrics will be written', path)
        sys.exit(1)
    # The evaluator writes on its own timer after the driver's last status; keep the clock and the node alive until
    # the launch ends (the report node is required).
    rospy.spin()


if __name__ == '__main__':
    main()
