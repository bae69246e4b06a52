#!/usr/bin/python3
"""rviz for real: a short run recorded by experiment.launch record:=true, played by replay.launch into rviz on a
virtual X server (Xvfb). rviz must subscribe to every topic its config names (a display that failed to load never
subscribes), print no ERROR about displays or plugins, and a screenshot must show the bag's images in the image
panels and the scene markers' colours in the 3D view.

The bag's topics decide what is checked beyond that: an image display is compared with the last image of its topic
in the bag, the 3D view with the colours of every marker topic in the bag; a topic the bag lacks is only required to
be subscribed to (the recorded list grows). Set VCL_KEEP_TMP=1 to keep the bag, logs and screenshot; for a hand
run, VCL_REPLAY_BAG=<bag> replays that bag instead of recording one, VCL_RVIZ_CONFIG=<file> shows it with another
rviz config than config/vcl.rviz."""
import atexit
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import numpy as np
import rosbag
import rosgraph
import rospkg
import rostest
import yaml
from PIL import Image

from launch_processes import TIME_SCALE, run_launch, small_config, start, stop, tail

PKG = 'visual_collision_learning'
POSES = 10                 # body_acquisition probes of the short run (~15 s; the full config has 116)
RECORD_TIMEOUT = 100.0 * TIME_SCALE  # [s] the short run, start to end of its launch
SUBSCRIBE_TIMEOUT = 60.0 * TIME_SCALE  # [s] rviz up and subscribed to every display topic
PLAY_SECONDS = 20.0        # [s] a longer bag is played faster
PLAY_TIMEOUT = 60.0 * TIME_SCALE  # [s] rosbag play through the bag
SCREEN = (1280, 1024)
VIEW_BACKGROUND = (48, 48, 48)   # vcl.rviz Global Options/Background Color: finds the 3D view in the screenshot
MIN_IMAGE_STDDEV = 10.0          # grey levels: an image panel showing a picture, not a flat one
MIN_IMAGE_CORRELATION = 0.8      # the panel against the bag's last image of its topic, resized to the panel
MIN_SCENE_MARKER_PIXELS = 200    # the scene markers (two links, big cubes) in the 3D view
MIN_OTHER_MARKER_PIXELS = 10     # the other marker topics' colours (thin lines and small cells on the image plane)
COLOUR_TOLERANCE = 0.05          # on chromaticity r/(r+g+b) etc.: shading changes brightness, not these
ERROR_LINE = re.compile(r'\[ERROR\]|\bfailed to load\b|PluginlibFactory|\bcould not load\b', re.IGNORECASE)


def resolve(topic):
    return topic if topic.startswith('/') else '/' + topic


def display_topics(displays):
    """Topic -> display name, for every enabled display of an rviz config that subscribes."""
    topics = {}
    for d in displays:
        if not d.get('Enabled', True):
            continue
        cls = d.get('Class', '')
        if cls == 'rviz/Group':
            topics.update(display_topics(d.get('Displays', [])))
        elif cls == 'rviz/TF':
            topics['/tf'] = topics['/tf_static'] = d['Name']
        for key in ('Marker Topic', 'Image Topic', 'Topic'):
            if d.get(key):
                topics[resolve(d[key])] = d['Name']
    return topics


def image_displays(displays):
    return {resolve(d['Image Topic']): d['Name'] for d in displays
            if d.get('Class') == 'rviz/Image' and d.get('Enabled', True)}


def to_rgb(msg):
    channels = {'rgb8': 3, 'bgr8': 3, 'rgba8': 4, 'bgra8': 4, 'mono8': 1}
    if msg.encoding not in channels:
        return None
    ch = channels[msg.encoding]
    a = np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.step)[:, :msg.width * ch]
    a = a.reshape(msg.height, msg.width, ch)
    if ch == 1:
        a = np.repeat(a, 3, axis=2)
    if msg.encoding.startswith('bgr'):
        a = a[:, :, 2::-1]
    return np.ascontiguousarray(a[:, :, :3])


def last_messages(bag_path, topics):
    """Topic (absolute) -> its last message in the bag; the bag may name topics relative (rosbag record in /)."""
    last = {}
    if not topics:
        return last  # read_messages(topics=[]) would read every topic
    with rosbag.Bag(bag_path) as bag:
        for topic, msg, _ in bag.read_messages(topics=list(topics) + [t.lstrip('/') for t in topics]):
            last[resolve(topic)] = msg
    return last


def correlation(a, b):
    a = a.mean(axis=2).ravel()
    b = b.mean(axis=2).ravel()
    a = a - a.mean()
    b = b - b.mean()
    return float((a * b).sum() / np.sqrt((a * a).sum() * (b * b).sum() + 1e-9))


def find_view(shot):
    """The 3D view: rows and columns mostly of the view's background colour."""
    bg = np.all(shot == VIEW_BACKGROUND, axis=2)
    rows = np.where(bg.mean(axis=1) > 0.2)[0]
    cols = np.where(bg.mean(axis=0) > 0.2)[0]
    if len(rows) == 0 or len(cols) == 0:
        return None
    return rows[0], rows[-1] + 1, cols[0], cols[-1] + 1


def find_image_panels(shot, x_end):
    """Image panels in the dock left of the 3D view: rviz draws an image fitted into its panel between black bars
    (pillarbox, the panels are wide). Returns (y0, y1, x0, x1) of the picture between the bars."""
    black_edge = np.all(shot[:, 1, :] == 0, axis=1)
    runs, begin = [], None
    for y, b in enumerate(list(black_edge) + [False]):
        if b and begin is None:
            begin = y
        elif not b and begin is not None:
            if y - begin > 20:
                runs.append((begin, y))
            begin = None
    panels = []
    for y0, y1 in runs:
        col_black = np.all(shot[y0:y1, :x_end, :] == 0, axis=(0, 2))
        x0 = 1
        while x0 < x_end and col_black[x0]:
            x0 += 1
        black = np.where(col_black)[0]
        black = black[black > x0]
        if len(black) == 0:
            continue  # not a pillarboxed panel (e.g. the black screen below the window)
        x1 = black[-1]  # the right bar's right end; walk back over it
        while x1 > x0 and col_black[x1 - 1]:
            x1 -= 1
        if x1 - x0 > 20:
            panels.append((y0, y1, x0, x1))
    return panels


def marker_colours(msg):
    colours = set()
    for m in msg.markers:
        if m.action != 0:  # ADD/MODIFY only
            continue
        for c in [m.color] + list(m.colors[::max(1, len(m.colors) // 50)]):
            if c.a > 0.1 and c.r + c.g + c.b > 0.3:
                colours.add((round(c.r, 2), round(c.g, 2), round(c.b, 2)))
    return sorted(colours)


def colour_pixels(view, colours):
    v = view.astype(float)
    s = v.sum(axis=2)
    chroma = v / (s[..., None] + 1e-9)
    hit = np.zeros(s.shape, bool)
    for c in colours:
        c = np.array(c) / sum(c)
        hit |= (np.abs(chroma - c).max(axis=2) < COLOUR_TOLERANCE) & (s > 120)
    return int(hit.sum())


class RvizReplayTest(unittest.TestCase):
    procs = {}
    missing = None       # display topics rviz had not subscribed to when the wait ended
    shot = None          # the screenshot, taken once
    shot_error = None    # or why there is none

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='vcl_rviz_replay_')
        cls.pkg_dir = rospkg.RosPack().get_path(PKG)
        cls.rviz_config = os.environ.get('VCL_RVIZ_CONFIG') or os.path.join(cls.pkg_dir, 'config', 'vcl.rviz')
        with open(cls.rviz_config) as f:
            rviz_config = yaml.safe_load(f)
        cls.displays = rviz_config['Visualization Manager']['Displays']
        cls.topics = display_topics(cls.displays)
        env = dict(os.environ)
        env['PATH'] = '/usr/bin:' + env.get('PATH', '')  # Debian's python3 and tools first
        cls.env = env
        # rostest ends a test over its time-limit with SIGINT (KeyboardInterrupt: atexit runs) or SIGTERM.
        atexit.register(cls.stop_all)
        signal.signal(signal.SIGTERM, lambda *_: sys.exit(1))
        try:
            cls.record(env)
            # Xvfb, rosbag play and rviz run none of the package's code: make sanitize's preloaded ASan runtime only
            # slows them (rviz did not subscribe within 180 s under it).
            plain = {k: v for k, v in env.items() if k != 'LD_PRELOAD'}
            cls.start_x(plain)
            cls.procs['replay'] = start(['roslaunch', PKG, 'replay.launch', 'bag:=' + cls.bag, 'delay:=2', 'rate:=%g' % cls.rate,
                                         'rviz_config:=' + cls.rviz_config],
                                        os.path.join(cls.tmp, 'replay.log'), dict(plain, DISPLAY=cls.display))
            cls.replay_log = os.path.join(cls.tmp, 'replay.log')
        except BaseException:
            cls.tearDownClass()
            raise

    @classmethod
    def record(cls, env):
        if os.environ.get('VCL_REPLAY_BAG'):
            cls.bag = os.environ['VCL_REPLAY_BAG']
        else:
            cls.record_run(env)
        with rosbag.Bag(cls.bag) as bag:
            info = bag.get_type_and_topic_info().topics
            duration = bag.get_end_time() - bag.get_start_time()
        cls.rate = max(1.0, duration / PLAY_SECONDS)
        cls.bag_topics = {resolve(t): info[t].message_count for t in info}

    @classmethod
    def record_run(cls, env):
        small = small_config(cls.pkg_dir, os.path.join(cls.tmp, 'small.yaml'),
                             lambda c: c['experiment_driver']['body_acquisition'].update(poses=POSES))
        results = os.path.join(cls.tmp, 'results')
        log = os.path.join(cls.tmp, 'experiment.log')
        code, took = run_launch([PKG, 'experiment.launch', 'phases:=body_acquisition', 'record:=true',
                                 'results_dir:=' + results, 'config:=' + small], log, env, RECORD_TIMEOUT, 'the short run')
        print('short run recorded in %.1f s' % took, file=sys.stderr)
        cls.bag = os.path.join(results, 'experiment.bag')
        if not os.path.exists(cls.bag):
            raise AssertionError('the short run wrote no %s (exit code %s); %s:\n%s' %
                                 (cls.bag, code, log, tail(log)))

    @classmethod
    def start_x(cls, env):
        for n in range(90, 160):
            if os.path.exists('/tmp/.X%d-lock' % n) or os.path.exists('/tmp/.X11-unix/X%d' % n):
                continue
            proc = start(['/usr/bin/Xvfb', ':%d' % n, '-screen', '0', '%dx%dx24' % SCREEN, '-nolisten', 'tcp'],
                         os.path.join(cls.tmp, 'xvfb.log'), env)
            deadline = time.time() + 10.0
            while time.time() < deadline and proc.poll() is None and not os.path.exists('/tmp/.X11-unix/X%d' % n):
                time.sleep(0.1)
            if proc.poll() is None and os.path.exists('/tmp/.X11-unix/X%d' % n):
                cls.procs['xvfb'] = proc
                cls.display = ':%d' % n
                return
            stop(proc)
        raise AssertionError('no Xvfb display could be started: %s' % tail(os.path.join(cls.tmp, 'xvfb.log')))

    @classmethod
    def stop_all(cls):
        for name in ('replay', 'experiment', 'xvfb'):
            stop(cls.procs.pop(name, None))

    @classmethod
    def tearDownClass(cls):
        cls.stop_all()
        if os.environ.get('VCL_KEEP_TMP'):
            print('kept %s' % cls.tmp, file=sys.stderr)
        else:
            shutil.rmtree(cls.tmp, ignore_errors=True)

    # --- helpers -----------------------------------------------------------------------------------------------
    def replay_alive(self):
        proc = self.procs.get('replay')
        self.assertIsNotNone(proc, 'replay.launch was not started')
        self.assertIsNone(proc.poll(), 'replay.launch ended (exit code %s); %s:\n%s' %
                          (proc.poll(), self.replay_log, tail(self.replay_log)))

    def missing_subscriptions(self):
        state = rosgraph.Master('/test_rviz_replay').getSystemState()
        subscribed = {topic for topic, nodes in state[1] if '/rviz' in nodes}
        return sorted(set(self.topics) - subscribed)

    def wait_subscribed(self):
        """Once: until rviz has subscribed to every display topic, or SUBSCRIBE_TIMEOUT."""
        if type(self).missing is None:
            deadline = time.time() + SUBSCRIBE_TIMEOUT
            missing = self.missing_subscriptions()
            while missing and time.time() < deadline:
                self.replay_alive()
                time.sleep(0.5)
                missing = self.missing_subscriptions()
            type(self).missing = missing
        return type(self).missing

    def wait_played(self):
        """Until rosbag play has played the whole bag and left (it publishes /clock while it plays)."""
        deadline = time.time() + PLAY_TIMEOUT
        while time.time() < deadline:
            self.replay_alive()
            with open(self.replay_log, errors='replace') as f:
                log = f.read()
            self.assertNotRegex(log, r'\[play-\d+\] process has died', 'rosbag play failed; %s:\n%s' %
                                (self.replay_log, tail(self.replay_log)))
            if re.search(r'\[play-\d+\] process has finished cleanly', log):
                state = rosgraph.Master('/test_rviz_replay').getSystemState()
                if not any(topic == '/clock' and '/play' in nodes for topic, nodes in state[0]):
                    return True
            time.sleep(0.5)
        return False

    def screenshot(self):
        """Once, after the whole bag has been played: the last messages are on the screen."""
        cls = type(self)
        if cls.shot is None and cls.shot_error is None:
            try:
                cls.shot = self.take_screenshot()
            except AssertionError as e:
                cls.shot_error = str(e)
        if cls.shot_error is not None:
            self.fail('no screenshot: ' + cls.shot_error)
        return cls.shot

    def take_screenshot(self):
        self.wait_subscribed()  # test_2 judges the subscriptions; the screenshot shows what there is
        self.assertTrue(self.wait_played(), 'rosbag play did not play the bag through within %.0f s; %s:\n%s' %
                        (PLAY_TIMEOUT, self.replay_log, tail(self.replay_log)))
        time.sleep(3.0)  # the last messages rendered
        path = os.path.join(self.tmp, 'rviz_replay.png')
        subprocess.run(['/usr/bin/import', '-display', self.display, '-window', 'root', path], check=True,
                       timeout=30)
        shot = np.asarray(Image.open(path).convert('RGB')).astype(np.int32)
        self.assertEqual(shot.shape[:2], (SCREEN[1], SCREEN[0]), 'screenshot %s has the wrong size' % path)
        return shot

    # --- tests ---------------------------------------------------------------------------------------------------
    def test_1_bag_has_the_left_image(self):
        self.assertGreater(self.bag_topics.get('/stereo/left/image_raw', 0), 0,
                           'the recorded bag has no stereo/left/image_raw; its topics: %s' % self.bag_topics)

    def test_2_rviz_subscribes_every_display_topic(self):
        self.replay_alive()
        missing = self.wait_subscribed()
        self.assertFalse(missing, 'rviz did not subscribe within %.0f s to %s: the displays %s did not load '
                         '(or the config names another topic); %s:\n%s' %
                         (SUBSCRIBE_TIMEOUT, missing, sorted({self.topics[t] for t in missing}), self.replay_log,
                          tail(self.replay_log)))

    def test_3_rviz_prints_no_errors(self):
        try:
            self.screenshot()  # rviz has loaded and shown the whole bag by then
        except AssertionError:
            pass  # test_4 and test_5 say why; the output is judged all the same
        with open(self.replay_log, errors='replace') as f:
            errors = [line.rstrip() for line in f if ERROR_LINE.search(line)]
        self.assertFalse(errors, 'rviz (or rosbag play) printed errors (%s):\n%s' % (self.replay_log, '\n'.join(errors)))

    def test_4_image_panels_show_the_bag_images(self):
        shot = self.screenshot()
        view = find_view(shot)
        self.assertIsNotNone(view, 'no 3D view (background %s) in the screenshot' % (VIEW_BACKGROUND,))
        panels = find_image_panels(shot, view[2])
        images = image_displays(self.displays)
        expected = last_messages(self.bag, [t for t in images if self.bag_topics.get(t)])
        self.assertIn('/stereo/left/image_raw', expected, 'no image display of the config shows stereo/left/image_raw '
                      '(image displays: %s)' % images)
        self.assertGreaterEqual(len(panels), len(images),
                                'found %d image panels in the screenshot, the config has %d image displays' %
                                (len(panels), len(images)))
        scores = []  # (correlation, topic, panel): each image topic gets a panel of its own, best first
        for topic, msg in sorted(expected.items()):
            ref = to_rgb(msg)
            if ref is None:
                print('%s: encoding %s not compared' % (topic, msg.encoding), file=sys.stderr)
                continue
            for panel in panels:
                y0, y1, x0, x1 = panel
                resized = np.asarray(Image.fromarray(ref).resize((x1 - x0, y1 - y0), Image.BOX)).astype(np.int32)
                scores.append((correlation(shot[y0:y1, x0:x1], resized), topic, panel))
        assigned = {}
        for score, topic, panel in sorted(scores, reverse=True):
            if topic not in assigned and panel not in [p for _, p in assigned.values()]:
                assigned[topic] = (score, panel)
        for topic in sorted({t for _, t, _ in scores}):
            self.assertIn(topic, assigned, 'display "%s": no image panel left for %s (panels: %s)' %
                          (images[topic], topic, panels))
            score, (y0, y1, x0, x1) = assigned[topic]
            region = shot[y0:y1, x0:x1]
            stddev = float(region.std())
            white = float(np.mean(np.all(region == 255, axis=2)))
            print('%s: panel %s correlation %.3f stddev %.1f' % (topic, (y0, y1, x0, x1), score, stddev),
                  file=sys.stderr)
            self.assertGreater(score, MIN_IMAGE_CORRELATION,
                               'display "%s": no image panel shows the last %s of the bag (best correlation %.2f, '
                               'panel %s; all: %s)' % (images[topic], topic, score, (y0, y1, x0, x1),
                                                       [(round(c, 2), t, p) for c, t, p in scores]))
            self.assertGreater(stddev, MIN_IMAGE_STDDEV, 'display "%s": the panel at %s is flat (stddev %.1f)' %
                               (images[topic], (y0, y1, x0, x1), stddev))
            self.assertLess(white, 0.5, 'display "%s": the panel at %s shows rviz\'s "No Image"' %
                            (images[topic], (y0, y1, x0, x1)))

    def test_5_markers_appear_in_the_3d_view(self):
        shot = self.screenshot()
        view = find_view(shot)
        self.assertIsNotNone(view, 'no 3D view (background %s) in the screenshot' % (VIEW_BACKGROUND,))
        y0, y1, x0, x1 = view
        self.assertGreater((y1 - y0) * (x1 - x0), 0.2 * SCREEN[0] * SCREEN[1], 'the 3D view is too small: %s' %
                           (view,))
        # Every marker topic of the bag that a MarkerArray display of the config names (enabled or not: a disabled
        # one draws nothing and fails here); the scene markers at least.
        displayed = {resolve(d['Marker Topic']) for d in self.displays if d.get('Class') == 'rviz/MarkerArray'}
        self.assertIn('/markers', displayed, 'no MarkerArray display in vcl.rviz shows the scene markers (markers)')
        last = {}
        with rosbag.Bag(self.bag) as bag:
            names = [t for t in displayed if self.bag_topics.get(t)]
            for topic, msg, _ in bag.read_messages(topics=names + [t.lstrip('/') for t in names]) if names else []:
                if marker_colours(msg):  # the last that draws something (not a DELETEALL alone)
                    last[resolve(topic)] = msg
        self.assertIn('/markers', last, 'the bag has no scene markers to look for (topics: %s)' % self.bag_topics)
        region = shot[y0:y1, x0:x1]
        for topic, msg in sorted(last.items()):
            colours = marker_colours(msg)
            count = colour_pixels(region, colours)
            need = MIN_SCENE_MARKER_PIXELS if topic == '/markers' else MIN_OTHER_MARKER_PIXELS
            print('%s: %d pixels of colours %s' % (topic, count, colours), file=sys.stderr)
            self.assertGreaterEqual(count, need, 'markers of %s (colours %s) cover only %d pixels of the 3D view, '
                                    'want %d' % (topic, colours, count, need))


if __name__ == '__main__':
    rostest.rosrun(PKG, 'rviz_replay', RvizReplayTest, sys.argv)
