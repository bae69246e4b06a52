#!/usr/bin/python3
"""The simulator as a real arm's drivers show it (test/rostest/real_arm.test): a JointGroupPositionController
(Float64MultiArray targets on arm_controller/command, sent on as the simulator's MotorCommand ABSOLUTE), a joint
state driver (joint_states at a steady 50 Hz) and a streaming camera (camera/image_raw and camera/camera_info at
15 Hz, each stamped when sent). The simulator lives under ~sim_ns; it renders once per command, so what goes out is
its latest image and joint reading of the same render, never an image older than the readings. The readings carry
encoder noise (~encoder_noise rad, seeded), as a real arm's do: two readings of a resting arm are never equal.
With ~compressed the camera streams only sensor_msgs/CompressedImage on camera/image_raw/compressed, JPEG at quality
80 in compressed_image_transport's format ("rgb8; jpeg compressed bgr8"), as a camera on another machine would."""
import io
import random
import threading

import rospy
from PIL import Image as PilImage
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, JointState
from std_msgs.msg import Float64MultiArray

from visual_collision_learning.msg import MotorCommand


class PositionControllerShim:
    def __init__(self):
        sim = rospy.get_param('~sim_ns', 'hidden_sim')
        self.lock = threading.Lock()
        self.parts = {}  # render stamp -> {'joints': ..., 'image': ..., 'info': ...}
        self.current = None  # the latest complete render
        self.next_id = 1
        self.noise = rospy.get_param('~encoder_noise', 0.0003)
        self.rng = random.Random(rospy.get_param('~seed', 5))
        self.command_pub = rospy.Publisher(sim + '/arm/command', MotorCommand, queue_size=10)
        self.joint_pub = rospy.Publisher('joint_states', JointState, queue_size=10)
        self.compressed = rospy.get_param('~compressed', False)
        self.encoded = None  # (the render's image, its JPEG)
        if self.compressed:
            self.image_pub = rospy.Publisher('camera/image_raw/compressed', CompressedImage, queue_size=2)
        else:
            self.image_pub = rospy.Publisher('camera/image_raw', Image, queue_size=2)
        self.info_pub = rospy.Publisher('camera/camera_info', CameraInfo, queue_size=2)
        rospy.Subscriber(sim + '/joint_states', JointState, self.part('joints'), queue_size=10)
        rospy.Subscriber(sim + '/stereo/left/image_raw', Image, self.part('image'), queue_size=10)
        rospy.Subscriber(sim + '/stereo/left/camera_info', CameraInfo, self.part('info'), queue_size=10)
        rospy.Subscriber('arm_controller/command', Float64MultiArray, self.on_target, queue_size=10)
        rospy.Timer(rospy.Duration(1.0 / 50), self.publish_joints)
        rospy.Timer(rospy.Duration(1.0 / 15), self.publish_image)

    def part(self, kind):
        def cb(m):
            with self.lock:
                render = self.parts.setdefault(m.header.stamp, {})
                render[kind] = m
                if len(render) == 3:
                    self.current = render
                    for stamp in [s for s in self.parts if s <= m.header.stamp]:
                        del self.parts[stamp]
        return cb

    def send(self, mode, q):
        with self.lock:
            m = MotorCommand(id=self.next_id, mode=mode, q=list(q))
            self.next_id += 1
        m.header.stamp = rospy.Time.now()
        self.command_pub.publish(m)

    def on_target(self, m):
        self.send(MotorCommand.ABSOLUTE, m.data)

    def publish_joints(self, _):
        with self.lock:
            if self.current is None:
                return
            j = self.current['joints']
            out = JointState(name=j.name, position=[p + self.rng.uniform(-self.noise, self.noise) for p in j.position])
            out.header.stamp = rospy.Time.now()
        self.publish(self.joint_pub, out)

    @staticmethod
    def publish(pub, msg):
        try:
            pub.publish(msg)
        except rospy.ROSException:  # the timers may fire once more while the node shuts down
            pass

    def publish_image(self, _):
        with self.lock:
            if self.current is None:
                return
            i, c = self.current['image'], self.current['info']
            stamp = rospy.Time.now()
        if self.compressed:
            if self.encoded is None or self.encoded[0] is not i:  # once per render, not per tick
                self.encoded = (i, self.jpeg(i))
            e = self.encoded[1]
            image = CompressedImage(format=e.format, data=e.data)
        else:
            image = Image(height=i.height, width=i.width, encoding=i.encoding, is_bigendian=i.is_bigendian,
                          step=i.step, data=i.data)
        image.header.stamp, image.header.frame_id = stamp, 'camera_optical'
        info = CameraInfo(height=c.height, width=c.width, distortion_model=c.distortion_model, D=c.D, K=c.K, R=c.R,
                          P=c.P)
        info.header = image.header
        self.publish(self.info_pub, info)
        self.publish(self.image_pub, image)

    @staticmethod
    def jpeg(i):
        if i.encoding != 'rgb8' or i.step != 3 * i.width:
            raise ValueError('the shim compresses packed rgb8 only, got ' + i.encoding)
        out = io.BytesIO()
        PilImage.frombytes('RGB', (i.width, i.height), bytes(i.data)).save(out, format='JPEG', quality=80)
        return CompressedImage(format='rgb8; jpeg compressed bgr8', data=out.getvalue())


def main():
    rospy.init_node('position_controller_shim')
    shim = PositionControllerShim()
    # The simulator renders once at start, maybe before these subscriptions: a zero move makes it render again.
    while not rospy.is_shutdown():
        with shim.lock:
            if shim.current is not None:
                break
        shim.send(MotorCommand.RELATIVE, [0.0, 0.0])
        rospy.sleep(1.0)
    rospy.spin()


if __name__ == '__main__':
    main()
