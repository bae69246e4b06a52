#!/usr/bin/python3
"""Drives the simulator through a scripted, seeded sweep and writes what it saw to results_dir:
stereo images, depth and labels of a few postures, a blocked command against an obstacle, and a summary
(summary.json, summary.md) with the command round-trip times."""
import json
import math
import os
import random
import threading
import time

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import rospy  # noqa: E402
from geometry_msgs.msg import Vector3  # noqa: E402
from sensor_msgs.msg import Image  # noqa: E402

from visual_collision_learning.msg import MotorCommand, Obstacle, StepResult  # noqa: E402
from visual_collision_learning.srv import SetObstacles  # noqa: E402

TIMEOUT = 20.0


def to_array(msg):
    if msg.encoding == 'rgb8':
        return np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.width, 3)
    if msg.encoding == '32FC1':
        return np.frombuffer(msg.data, np.float32).reshape(msg.height, msg.width)
    return np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.width)


class Sweep:
    def __init__(self):
        self.results_dir = rospy.get_param('~results_dir')
        self.rng = random.Random(rospy.get_param('~seed', 42))
        os.makedirs(os.path.join(self.results_dir, 'figures'), exist_ok=True)
        self.cond = threading.Condition()
        self.steps, self.frames = {}, {}
        self.latest = {}
        self.next_id = 0
        self.round_trips = []
        topics = ['stereo/left/image_raw', 'stereo/right/image_raw', 'stereo/depth/image_raw', 'ground_truth/labels']
        self.subs = [rospy.Subscriber(t, Image, self.on_image, t, queue_size=4, buff_size=2 ** 24) for t in topics]
        self.subs.append(rospy.Subscriber('arm/step', StepResult, self.on_step, queue_size=50))
        self.pub = rospy.Publisher('arm/command', MotorCommand, queue_size=10)
        rospy.wait_for_service('sim/set_obstacles', TIMEOUT)
        self.set_obstacles = rospy.ServiceProxy('sim/set_obstacles', SetObstacles)
        deadline = time.time() + TIMEOUT
        while self.pub.get_num_connections() == 0 and time.time() < deadline:
            rospy.sleep(0.05)

    def on_image(self, msg, topic):
        with self.cond:
            self.latest[topic] = msg
            self.cond.notify_all()

    def on_step(self, msg):
        with self.cond:
            self.steps[msg.id] = (msg, time.time())
            self.cond.notify_all()

    def command(self, q, mode=MotorCommand.RELATIVE):
        self.next_id += 1
        cmd = MotorCommand(id=self.next_id, mode=mode, q=list(q))
        cmd.header.stamp = rospy.Time.now()
        sent = time.time()
        self.pub.publish(cmd)
        with self.cond:
            if not self.cond.wait_for(lambda: cmd.id in self.steps, TIMEOUT):
                raise RuntimeError('no arm/step for command %d within %.0f s' % (cmd.id, TIMEOUT))
            step, received = self.steps[cmd.id]
        self.round_trips.append(1000.0 * (received - sent))
        return step

    def frame_of(self, step):
        stamp = step.header.stamp
        with self.cond:
            self.cond.wait_for(lambda: all(m.header.stamp == stamp for m in self.latest.values()) and len(self.latest) == 4,
                               TIMEOUT)
            return dict(self.latest)

    def save_figure(self, step, name, title):
        f = self.frame_of(step)
        left, right = to_array(f['stereo/left/image_raw']), to_array(f['stereo/right/image_raw'])
        depth, labels = to_array(f['stereo/depth/image_raw']), to_array(f['ground_truth/labels'])
        fig, ax = plt.subplots(2, 2, figsize=(12.8, 9.6))
        ax[0, 0].imshow(left)
        ax[0, 0].set_title('stereo/left/image_raw')
        ax[0, 1].imshow(right)
        ax[0, 1].set_title('stereo/right/image_raw')
        im = ax[1, 0].imshow(depth, cmap='viridis')
        ax[1, 0].set_title('stereo/depth/image_raw [m]')
        fig.colorbar(im, ax=ax[1, 0], fraction=0.035)
        ax[1, 1].imshow(labels, cmap='tab20', vmin=0, vmax=19, interpolation='nearest')
        ax[1, 1].set_title('ground_truth/labels (1 link1, 2 link2, 10 obstacle)')
        for a in ax.flat:
            a.axis('off')
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(os.path.join(self.results_dir, 'figures', name + '.png'), dpi=80)
        plt.close(fig)
        plt.imsave(os.path.join(self.results_dir, name + '_left.png'), left)

    def run(self):
        summary = {'seed': rospy.get_param('~seed', 42), 'commands': 0, 'accepted': 0, 'blocked': 0}
        deg = math.radians
        # 1. A 5 x 5 grid of postures over the paper's joint range, with a small random move at each.
        start = self.command([deg(25), deg(100)], MotorCommand.ABSOLUTE)
        self.save_figure(start, 'posture_start', 'start posture q = (25, 100) deg')
        for i, q1 in enumerate(np.linspace(0, 50, 5)):
            for j, q2 in enumerate(np.linspace(50, 150, 5)):
                self.command([deg(q1), deg(q2)], MotorCommand.ABSOLUTE)
                step = self.command([deg(self.rng.uniform(-3, 3)), deg(self.rng.uniform(-3, 3))])
                summary['accepted'] += int(step.accepted)
                rospy.loginfo('sweep %2d/25: q = (%.1f, %.1f) deg', 5 * i + j + 1,
                              math.degrees(step.q_after[0]), math.degrees(step.q_after[1]))
        # 2. An obstacle on link 2's path: the command is blocked and the arm stays (paper Eq. 6).
        self.command([deg(50), deg(60)], MotorCommand.ABSOLUTE)
        box = Obstacle(name='box_a', size=Vector3(0.08, 0.08, 0.16))
        box.pose.position.x, box.pose.position.y, box.pose.position.z = 0.02, 0.40, 0.04
        box.pose.orientation.w = 1.0
        res = self.set_obstacles([box])
        if not res.success:
            raise RuntimeError('sim/set_obstacles refused the demo box: ' + res.message)
        blocked = self.command([0.0, deg(60)])
        summary['blocked_command'] = {'reason': blocked.reason, 'q_before': list(blocked.q_before),
                                      'q_after': list(blocked.q_after)}
        summary['blocked'] += int(list(blocked.q_after) == list(blocked.q_before))  # arm/step names no contact
        self.save_figure(blocked, 'blocked_by_obstacle', 'q2 +60 deg into box_a: blocked, q unchanged')
        # 3. The same command once the obstacle is gone.
        self.set_obstacles([])
        freed = self.command([0.0, deg(60)])
        summary['freed_command'] = {'reason': freed.reason, 'q_before': list(freed.q_before),
                                    'q_after': list(freed.q_after)}
        self.save_figure(freed, 'after_removal', 'the same command without the box')

        rt = np.array(self.round_trips)
        summary.update(commands=len(rt), round_trip_ms={'median': float(np.median(rt)), 'p90': float(np.percentile(rt, 90)),
                                                       'max': float(rt.max())})
        with open(os.path.join(self.results_dir, 'summary.json'), 'w') as f:
            json.dump(summary, f, indent=2)
        with open(os.path.join(self.results_dir, 'summary.md'), 'w') as f:
            f.write('# Simulator sweep (seed %d)\n\n' % summary['seed'])
            f.write('| figure | value |\n|---|---|\n')
            f.write('| commands | %d |\n' % summary['commands'])
            f.write('| blocked by the obstacle | %s |\n' % ('yes, q unchanged' if blocked.q_after == blocked.q_before else 'NO'))
            f.write('| same command after removal moved q2 by | %.1f deg |\n' %
                    math.degrees(freed.q_after[1] - freed.q_before[1]))
            f.write('| command round trip (render + publish), median / p90 | %.1f / %.1f ms |\n' %
                    (summary['round_trip_ms']['median'], summary['round_trip_ms']['p90']))
            f.write('\nFigures: figures/posture_start.png, figures/blocked_by_obstacle.png, figures/after_removal.png\n')
        rospy.loginfo('sim sweep done: %s', os.path.join(self.results_dir, 'summary.md'))


if __name__ == '__main__':
    rospy.init_node('sim_sweep')
    try:
        Sweep().run()
    except Exception as e:  # noqa: BLE001 - report and let roslaunch shut down (required node)
        rospy.logfatal('sim sweep failed: %s', e)
        raise
