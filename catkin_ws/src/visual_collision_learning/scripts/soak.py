#!/usr/bin/env python3
"""Soak benchmark: drives the simulator and the learners (one nodelet manager, launch/soak.launch) through
thousands of motor commands and checks that none is lost and that the manager's resident memory stays flat.

    roslaunch visual_collision_learning soak.launch commands:=3000 results_dir:=DIR   (make soak)
    rosrun visual_collision_learning soak.py --check DIR/soak.json   (exit 0 if the run passed)

Why a node of its own rather than the ExperimentDriver: the driver's phases have fixed plans (their sizes are the
paper's), give up at the first missing answer and count nothing per output; a soak needs a given number of
commands, every answer accounted for by command id, and the learners learning all along. This node plays the
driver's part (it may know the scene, to place a box; it never feeds ground truth to a learner) with RELATIVE
commands only, in the experiment's own steps (config/experiment.yaml, experiment_driver section). The set-up:
  1. body acquisition (a tenth of `commands`): small random commands, experiment/status in phase body_acquisition,
     so the body detector fills its noise store and the tracker learns its body model (built at the phase's end);
  2. the Jacobian sweep: every node's four tests as a tour of the estimator's grid, so every cell becomes valid
     and the online (Broyden) grid starts;
then the measured part, `commands` commands of cycles of [box at A, collision learning on, approaches and pushes
into it] -> [learning off, test approaches and postures near the box] -> [box removed, free small random commands].
The open-loop parts keep experiment_driver/commands_in_flight commands unanswered at most, the parts at the box
one (they read where the arm stopped), as the driver does.

Every command must be answered on arm/step and by each learner that answers per command: body (every small
command), body/tracked (every command once the body model exists), collision_state (every command), and
jacobian_estimator/predictions (every small command that moved the arm with the tracked body found). A command
whose answers are not all in within `timeout` seconds is lost, named with what was missing.

Memory: the manager's VmRSS (/proc/PID/status, PID from the ROS node API's getPid) is sampled every `sample_every`
commands, each time with every earlier command answered (a sample in the middle of a burst holds up to two SIFT
pyramids more or less, +-60 MB) and right after the manager's HeapTrim nodelet handed its free heap back
(heap_trim/trim; without it a sample says how long ago the last trim was, +-50 MB). `growth` is the mean of the
last tenth of the measured part's samples over that of its first tenth, less one: the gate. Reported beside it:
growth_untrimmed, the same from the readings just before each trim; growth_including_setup, the last tenth over the
first tenth of all samples, which fall in the set-up. That is the first definition (every sample, mid-burst, the
set-up included), kept because it is the one that failed (+45 %; +24 % with a fixed 128 KiB mmap threshold); it is
not the gate because before the body model, the online grid and the collision learner's searches exist, the
manager's working set is smaller by what the learned state and the running learners need, which is not growth.
Writes results_dir/soak.json; exits 1 if a command was lost or the growth is >= max_growth (0.05).
"""
import argparse
import json
import math
import os
import random
import sys
import threading
import time
import xmlrpc.client

STEP, BODY, TRACKED, COLLISION, PREDICTION = ('arm/step', 'body', 'body/tracked', 'collision_state',
                                              'jacobian_estimator/predictions')
OUTPUTS = (STEP, BODY, TRACKED, COLLISION, PREDICTION)
# The collision learner lets a small command wait for its body until this many later ones are paired
# (collision::StepAssembler's max_waiting): before the body model exists its states come that much later.
ASSEMBLER_WAITING = 4


def check(path):
    """--check: the verdict of a written soak.json."""
    try:
        with open(path) as f:
            r = json.load(f)
    except (OSError, ValueError) as e:
        print('soak: no readable result %s: %s' % (path, e), file=sys.stderr)
        return 1
    for line in r.get('failures', []):
        print('soak FAILED: ' + line, file=sys.stderr)
    if not r.get('passed', False):
        if not r.get('failures'):
            print('soak FAILED (no reason recorded)', file=sys.stderr)
        return 1
    print('soak passed: %d commands, 0 lost, manager RSS %+.2f %% (%.1f -> %.1f MB), %.0f s' %
          (r['commands'], 100 * r['growth'], r['rss_first_tenth_kb'] / 1024, r['rss_last_tenth_kb'] / 1024,
           r['wall_time_s']))
    return 0


class Record:
    """One command's answers: which are expected, which came."""

    def __init__(self, cid, sent, tracked, lagging, warmup):
        self.id = cid
        self.sent = sent
        self.deadline = None  # set by the ledger
        self.expect = {STEP}
        self.got = set()
        self.step = None
        self.tracked_expected = tracked
        self.lagging = lagging  # no body model yet: its collision_state waits for later commands
        self.due_from = None  # when a lagging collision_state became due
        self.warmup = warmup
        self.first = False
        self.tracked_found = False
        self.closed = False
        self.lost = []


class Ledger:
    """Every command by id and what answered it; received on the subscribers' threads."""

    def __init__(self, timeout, probe_step, sample_step):
        self.cond = threading.Condition()
        self.records = {}
        self.order = []  # ids, as sent
        self.open = []  # ids not yet closed
        self.timeout = timeout
        self.probe_step = probe_step  # body detector / collision learner: larger commands are no probes [rad]
        self.sample_step = sample_step  # Jacobian estimator: larger measured motions are no samples [rad]
        self.first = True  # the very first command has no frame before it: nobody pairs it
        self.unexpected = {o: 0 for o in OUTPUTS}
        self.duplicates = {o: 0 for o in OUTPUTS}
        self.unknown = {o: 0 for o in OUTPUTS}  # answers naming no command sent
        self.lost_by_output = {o: 0 for o in OUTPUTS}
        self.lost_ids = []
        self.last_stepped = 0
        self.messages = {}  # output -> list of messages kept for the learning summary (small fields only)
        self.consecutive_lost = 0
        self.stopped = lambda: False  # the node's shutdown: a wait gives up

    def add(self, cid, tracked, lagging, warmup):
        with self.cond:
            r = Record(cid, time.monotonic(), tracked, lagging, warmup)
            r.deadline = r.sent + self.timeout
            r.first = self.first
            self.first = False
            self.records[cid] = r
            self.order.append(cid)
            self.open.append(cid)
            return r

    def receive(self, output, msg):
        with self.cond:
            r = self.records.get(msg.id)
            if r is None:
                self.unknown[output] += 1
                return
            if output in r.got:
                self.duplicates[output] += 1
                return
            r.got.add(output)
            if output == STEP:
                r.step = msg
                self._expect_after_step(r)
                if msg.id > self.last_stepped:
                    self.last_stepped = msg.id
                    self._lagging_due()
            elif output == TRACKED:
                self._expect_prediction(r, msg)
            self.messages.setdefault(output, []).append(summary(output, msg))
            self.cond.notify_all()

    def _expect_after_step(self, r):
        s = r.step
        if r.warmup:
            return  # warm-up: only the step is checked; its body ends the warm-up
        if s.accepted and not r.first:
            r.expect.add(COLLISION)  # every command paired with its frames
            if max(abs(x) for x in s.dq_commanded) <= self.probe_step:
                r.expect.add(BODY)
        if r.tracked_expected and s.accepted:
            r.expect.add(TRACKED)  # every command, paired or not, once the model exists
            if TRACKED in r.got:
                self._expect_prediction(r, None)

    def _expect_prediction(self, r, msg):
        # JacobianEstimatorNodelet::learn: a found body of an accepted command whose measured motion is a sample.
        if msg is not None:
            r.tracked_found = msg.found
        if r.step is None:
            return  # decided when the step comes
        found = r.tracked_found
        dq = [a - b for a, b in zip(r.step.q_after, r.step.q_before)]
        moved = math.sqrt(sum(x * x for x in dq)) >= 1e-9 and max(abs(x) for x in dq) <= self.sample_step
        if found and r.step.accepted and moved:
            r.expect.add(PREDICTION)

    def _lagging_due(self):
        now = time.monotonic()
        for cid in self.open:
            r = self.records[cid]
            if r.lagging and r.due_from is None and self.last_stepped - cid >= ASSEMBLER_WAITING:
                r.due_from = now
                r.deadline = max(r.deadline, now + self.timeout)

    def required(self, r, final=False):
        """What must be in before the window moves on (final: everything)."""
        need = set(r.expect)
        if r.lagging and r.due_from is None and not final:
            need.discard(COLLISION)
        return need

    def _settle(self, r, final):
        """True when r is closed (answered, or lost at its deadline)."""
        if r.closed:
            return True
        if STEP in r.got and r.expect <= r.got:
            r.closed = True
            self.consecutive_lost = 0
            return True
        if r.lagging and r.due_from is None:
            if not final:
                return False  # its collision_state is not due yet
            r.due_from = time.monotonic()
            r.deadline = max(r.deadline, r.due_from + self.timeout)
        if time.monotonic() < r.deadline:
            return False
        missing = sorted(self.required(r, True) - r.got) if STEP in r.got else [STEP]
        if not missing:
            return False
        r.closed = True
        r.lost = missing
        if r.warmup:
            return True
        self.lost_ids.append(r.id)
        self.consecutive_lost += 1
        for o in missing:
            self.lost_by_output[o] += 1
        print('[soak] LOST command %d: no %s within %.0f s' % (r.id, ', no '.join(missing), self.timeout), flush=True)
        return True

    def wait_window(self, depth, final=False, lagging_too=False):
        """Blocks until fewer than `depth` commands miss a required answer (depth 0: none)."""
        with self.cond:
            while True:
                now_open = []
                for cid in self.open:
                    r = self.records[cid]
                    if not self._settle(r, final or lagging_too):
                        now_open.append(cid)
                self.open = now_open
                waiting = sum(1 for cid in self.open
                              if STEP not in self.records[cid].got
                              or not self.required(self.records[cid], final or lagging_too) <= self.records[cid].got)
                if waiting < depth or waiting == 0:
                    return
                if self.stopped():
                    raise RuntimeError('shutting down')
                self.cond.wait(0.2)

    def step_of(self, cid):
        with self.cond:
            return self.records[cid].step


class MT19937:
    """std::mt19937, so that body acquisition draws the postures experiment::makeBodyAcquisitionPlan draws."""

    def __init__(self, seed):
        self.mt = [seed & 0xffffffff]
        for i in range(1, 624):
            self.mt.append((1812433253 * (self.mt[-1] ^ (self.mt[-1] >> 30)) + i) & 0xffffffff)
        self.index = 624

    def __call__(self):
        if self.index >= 624:
            for i in range(624):
                y = (self.mt[i] & 0x80000000) | (self.mt[(i + 1) % 624] & 0x7fffffff)
                self.mt[i] = self.mt[(i + 397) % 624] ^ (y >> 1) ^ (0x9908b0df if y & 1 else 0)
            self.index = 0
        y = self.mt[self.index]
        self.index += 1
        y ^= y >> 11
        y ^= (y << 7) & 0x9d2c5680
        y ^= (y << 15) & 0xefc60000
        return (y ^ (y >> 18)) & 0xffffffff


def body_acquisition_plan(poses, q_min, q_max, min_step, max_step, seed):
    """experiment::makeBodyAcquisitionPlan: random postures, one small random command at each."""
    rng = MT19937(seed)
    unit = lambda: rng() / 4294967296.0  # noqa: E731
    plan = []
    for _ in range(poses):
        posture = [q_min[i] + max_step + unit() * (q_max[i] - q_min[i] - 2 * max_step) for i in range(2)]
        angle = 2.0 * math.pi * unit()
        length = min_step + unit() * (max_step - min_step)
        plan.append((posture, (math.cos(angle) * length, math.sin(angle) * length)))
    return plan


def summary(output, m):
    if output == STEP:
        return None
    if output in (BODY, TRACKED):
        return {'found': m.found}
    if output == COLLISION:
        return {'assessed': m.assessed, 'blocked': m.blocked, 'memorised': m.memorised, 'memory': m.memory_size,
                'collision': m.collision, 'responsible': m.responsible_model}
    return {'online': all(math.isfinite(x) for x in m.dx_online), 'batch': all(math.isfinite(x) for x in m.dx_batch),
            'assigned': m.assigned}


def euler_sweep(n1, n2, q_min, q_max, dq):
    """The postures of the Jacobian sweep, as experiment::makeJacobianSweep (chained): each node's four tests
    (+-dq per joint, halved inward at a limit) as a tour of the grid; tests that end between nodes are excursions
    out and back on the node's first visit. Returns [(posture, is_test)], the first a move onto the start node."""
    step = [(q_max[k] - q_min[k]) / (n - 1) for k, n in enumerate((n1, n2))]
    n = n1 * n2

    def posture(v):
        return (q_min[0] + (v // n2) * step[0], q_min[1] + (v % n2) * step[1])

    def node_at(q):
        f = [(q[k] - q_min[k]) / step[k] for k in range(2)]
        i, j = round(f[0]), round(f[1])
        if abs(f[0] - i) > 1e-6 or abs(f[1] - j) > 1e-6 or not (0 <= i < n1 and 0 <= j < n2):
            return None
        return i * n2 + j

    out = [[] for _ in range(n)]
    excursions = [[] for _ in range(n)]
    balance = [0] * n
    for v in range(n):
        p = posture(v)
        for t in ((dq[0], 0.0), (-dq[0], 0.0), (0.0, dq[1]), (0.0, -dq[1])):
            t = list(t)
            for a in range(2):
                to = p[a] + t[a]
                if to > q_max[a] + 1e-6 or to < q_min[a] - 1e-6:
                    t[a] *= -0.5
            to = node_at((p[0] + t[0], p[1] + t[1]))
            if to is None:
                excursions[v].append(t)
            else:
                out[v].append((to, False))
                balance[v] += 1
                balance[to] -= 1
    to = 0
    for frm in range(n):
        while balance[frm] < 0:
            while balance[to] <= 0:
                to += 1
            out[frm].append((to, True))
            balance[frm] += 1
            balance[to] -= 1
    moves, visited, nxt = [], [False] * n, [0] * n

    def arrive(v):
        if visited[v]:
            return
        visited[v] = True
        p = posture(v)
        for t in excursions[v]:
            moves.append(((p[0] + t[0], p[1] + t[1]), True))
            moves.append((p, False))

    for start in range(n):
        if nxt[start] == len(out[start]):
            if not visited[start] and excursions[start]:
                moves.append((posture(start), False))
                arrive(start)
            continue
        stack, via, circuit = [start], [None], []
        while stack:
            v = stack[-1]
            if nxt[v] < len(out[v]):
                e = out[v][nxt[v]]
                nxt[v] += 1
                stack.append(e[0])
                via.append(e)
            else:
                circuit.append((v, via[-1]))
                stack.pop()
                via.pop()
        moves.append((posture(start), False))
        arrive(start)
        for v, e in reversed(circuit[:-1]):
            moves.append((posture(e[0]), not e[1]))
            arrive(e[0])
    return moves


class Soak:
    def __init__(self, args):
        import rospy
        from std_srvs.srv import SetBool
        from visual_collision_learning.msg import (BodyObservation, CollisionState, ExperimentStatus,
                                                   JacobianGrid, JacobianPrediction, MotorCommand, StepResult)
        from visual_collision_learning.srv import SetObstacles, SetObstaclesRequest
        self.rospy = rospy
        self.MotorCommand, self.ExperimentStatus = MotorCommand, ExperimentStatus
        self.args = args
        p = lambda name, default: rospy.get_param(name, default)  # noqa: E731
        self.commands_total = int(p('~commands', 3000))
        self.seed = int(p('~seed', 1))
        self.results_dir = p('~results_dir', '')
        self.timeout = float(p('~timeout', 30.0))
        self.sample_every = int(p('~sample_every', 50))
        self.max_growth = float(p('~max_growth', 0.05))
        self.sweep = bool(p('~sweep', True))
        self.manager = p('~manager', 'vcl_manager')
        self.episodes = int(p('~episodes_per_cycle', 5))
        self.test_approaches = int(p('~test_approaches_per_cycle', 3))
        self.near_postures = int(p('~near_postures_per_cycle', 20))
        self.free_commands = int(p('~free_commands_per_cycle', 150))
        if self.commands_total < 100 or not self.results_dir or self.sample_every < 1 or self.timeout <= 0:
            raise ValueError('~commands must be >= 100, ~results_dir set, ~sample_every >= 1, ~timeout > 0')
        d = 'experiment_driver/'
        self.in_flight = int(p(d + 'commands_in_flight', 4))
        self.step_min = float(p(d + 'body_acquisition/min_step', 0.0349))
        self.step_max = float(p(d + 'body_acquisition/max_step', 0.0873))
        c = d + 'collision_learning/'
        self.box_size = [float(x) for x in p(c + 'box_size', [0.08, 0.08, 0.15])]
        self.place_a = [float(x) for x in p(c + 'place_a', [0.2, 0.25])]
        self.along = float(p(c + 'along', 0.7))
        self.gap = float(p(c + 'gap', 0.005))
        self.back_off = [float(x) for x in p(c + 'back_off', [0.035, 0.175])]
        self.spread = float(p(c + 'spread', 0.08))
        self.push = [float(x) for x in p(c + 'push', [0.035, 0.07])]
        self.push_q1 = float(p(c + 'push_q1', 0.017))
        self.max_pushes = int(p(c + 'max_pushes', 8))
        self.near = [float(x) for x in p(c + 'near', [0.07, 0.26])]
        self.sweep_dq = [float(x) for x in p(d + 'jacobian_learning/dq', [0.0872665, 0.1745329])]
        self.grid_n = (int(p('jacobian_estimator/grid/n1', 11)), int(p('jacobian_estimator/grid/n2', 11)))
        probe_step = min(float(p('body_detector/max_joint_step', 0.2)), float(p('collision_learner/max_joint_step', 0.2)))
        sample_step = float(p('jacobian_estimator/max_joint_step', 0.2))
        self.arm = p('~scene/arm', None)
        self.background_z = float(p('~scene/background/z', -0.06))
        if not self.arm:
            raise ValueError('~scene/arm: the scene is required (soak.launch loads it)')
        self.q_min, self.q_max = [float(x) for x in self.arm['q_min']], [float(x) for x in self.arm['q_max']]
        self.q = [float(x) for x in self.arm['q_start']]  # where the arm is (the last answered step says)
        self.rng = random.Random(self.seed)
        self.ledger = Ledger(self.timeout, probe_step, sample_step)
        self.ledger.stopped = rospy.is_shutdown
        self.next_id = 1
        self.sent = 0  # soak commands, warm-up excluded
        self.measuring = False  # the set-up done: commands count towards `commands`
        self.measured = 0
        self.setup_commands = 0
        self.sample_due = False
        self.tracker_ready = False
        self.learning_on = False
        self.box = False
        self.segment_counts = {}
        self.segment = ''
        self.rss = []
        self.valid_cells = None
        self.status_pub = rospy.Publisher('experiment/status', ExperimentStatus, queue_size=1000, latch=True)
        self.command_pub = rospy.Publisher('arm/command', MotorCommand, queue_size=50, tcp_nodelay=True)
        kw = dict(queue_size=1000, tcp_nodelay=True)
        rospy.Subscriber('arm/step', StepResult, lambda m: self.ledger.receive(STEP, m), **kw)
        rospy.Subscriber('body', BodyObservation, lambda m: self.ledger.receive(BODY, m), **kw)
        rospy.Subscriber('body/tracked', BodyObservation, lambda m: self.ledger.receive(TRACKED, m), **kw)
        rospy.Subscriber('collision_state', CollisionState, lambda m: self.ledger.receive(COLLISION, m), **kw)
        rospy.Subscriber('jacobian_estimator/predictions', JacobianPrediction,
                         lambda m: self.ledger.receive(PREDICTION, m), **kw)
        rospy.Subscriber('jacobian_grid', JacobianGrid, self.on_grid, queue_size=2)
        self.set_learning = rospy.ServiceProxy('collision_learner/set_learning', SetBool)
        self.set_obstacles = rospy.ServiceProxy('sim/set_obstacles', SetObstacles)
        from std_srvs.srv import Trigger
        self.heap_trim = rospy.ServiceProxy('heap_trim/trim', Trigger)
        self.SetObstaclesRequest = SetObstaclesRequest
        for service in (self.set_learning, self.set_obstacles):
            try:
                service.wait_for_service(30.0)
            except rospy.ROSException:
                raise RuntimeError('no %s service within 30 s' % service.resolved_name)
        try:  # absent with distributed:=true (no manager to trim): the samples are then untrimmed, and say so
            self.heap_trim.wait_for_service(10.0)
        except rospy.ROSException:
            rospy.logwarn('soak: no %s service: RSS samples are taken without a trim', self.heap_trim.resolved_name)
            self.heap_trim = None
        self.pid = self.manager_pid()

    # --- the manager's memory ---------------------------------------------------------------------------
    def manager_pid(self):
        import rosgraph
        name = self.rospy.resolve_name(self.manager)
        master = rosgraph.Master(self.rospy.get_name())
        deadline = time.monotonic() + 30
        while True:
            try:
                uri = master.lookupNode(name)
                code, _, pid = xmlrpc.client.ServerProxy(uri).getPid(self.rospy.get_name())
                if code == 1 and os.path.exists('/proc/%d/status' % pid):
                    return int(pid)
                raise RuntimeError('getPid of %s answered %s, %s (not a process of this machine?)' % (name, code, pid))
            except (rosgraph.MasterError, OSError) as e:
                if time.monotonic() > deadline:
                    raise RuntimeError('no nodelet manager %s at the master within 30 s: %s' % (name, e))
                time.sleep(0.5)

    def read_rss(self):
        fields = {}
        with open('/proc/%d/status' % self.pid) as f:
            for line in f:
                key, _, value = line.partition(':')
                if key in ('VmRSS', 'RssAnon', 'RssFile', 'VmHWM'):
                    fields[key] = int(value.split()[0])
        return fields

    def read_peak(self):
        try:
            return self.read_rss().get('VmHWM')
        except OSError:
            return None

    def sample_rss(self):
        untrimmed = self.read_rss()['VmRSS']
        if self.heap_trim is not None:
            r = self.heap_trim()
            if not r.success:
                raise RuntimeError('heap_trim/trim failed: ' + r.message)
        f = self.read_rss()
        self.rss.append({'command': self.sent, 't': round(time.monotonic() - self.start, 2), 'rss_kb': f['VmRSS'],
                         'rss_untrimmed_kb': untrimmed, 'anon_kb': f.get('RssAnon'), 'file_kb': f.get('RssFile'),
                         'segment': self.segment, 'measured': self.measuring, 'trimmed': self.heap_trim is not None})

    def on_grid(self, m):
        self.valid_cells = sum(1 for v in m.valid if v)

    # --- commands ---------------------------------------------------------------------------------------
    def status(self, phase, done=False):
        s = self.ExperimentStatus()
        s.header.stamp = self.rospy.Time.now()
        s.phases = ['body_acquisition', 'jacobian_learning', 'collision_learning', 'free_motion']
        s.phase = phase
        s.index = self.segment_counts.get(phase, 0)
        s.phase_done = done
        s.commands = self.segment_counts.get(phase, 0)
        s.seed = self.seed
        self.status_pub.publish(s)

    def begin(self, segment):
        self.segment = segment
        self.status(segment)

    def send(self, dq, depth, warmup=False):
        """Sends a RELATIVE command once fewer than `depth` earlier ones miss an answer; returns its id."""
        if self.rospy.is_shutdown():
            raise RuntimeError('shutting down')
        if self.sample_due:
            self.quiet_sample()
        self.ledger.wait_window(depth)
        if self.ledger.consecutive_lost >= 10:
            raise RuntimeError('10 commands in a row lost: the chain stopped answering')
        if not os.path.exists('/proc/%d' % self.pid):
            raise RuntimeError('the nodelet manager (pid %d) is gone' % self.pid)
        cid = self.next_id
        self.next_id += 1
        self.ledger.add(cid, self.tracker_ready, not self.tracker_ready, warmup)
        m = self.MotorCommand()
        m.header.stamp = self.rospy.Time.now()
        m.id = cid
        m.mode = self.MotorCommand.RELATIVE
        m.q = [float(dq[0]), float(dq[1])]
        self.command_pub.publish(m)
        self.q = [self.q[0] + dq[0], self.q[1] + dq[1]]  # planned; an answered step corrects it
        if not warmup:
            self.sent += 1
            self.measured += self.measuring
            self.segment_counts[self.segment] = self.segment_counts.get(self.segment, 0) + 1
            if self.sent % self.sample_every == 0:
                self.sample_due = True
            if self.sent % max(1, self.commands_total // 10) == 0:
                self.progress()
        return cid

    def send_closed(self, dq):
        """One command, waited for (the parts at the box read where the arm stopped)."""
        cid = self.send(dq, 1)
        self.ledger.wait_window(0)
        step = self.ledger.step_of(cid)
        if step is not None:
            self.q = list(step.q_after)
        return step

    def drain(self, lagging_too=False):
        self.ledger.wait_window(0, lagging_too=lagging_too)
        with self.ledger.cond:
            last = self.ledger.records.get(self.next_id - 1)
            if last is not None and last.step is not None:
                self.q = list(last.step.q_after)

    def room(self):
        return self.commands_total - self.measured if self.measuring else 1 << 30

    def quiet_sample(self):
        """An RSS sample with every command so far answered (but for the outputs that lag by design: waiting for
        those would wait for commands not yet sent)."""
        self.ledger.wait_window(0)
        self.sample_rss()
        self.sample_due = False

    def progress(self):
        elapsed = time.monotonic() - self.start
        rate = self.sent / elapsed if elapsed > 0 else 0.0
        rss = self.read_rss()['VmRSS']
        if self.measuring:
            left = self.room() / rate if rate > 0 else float('nan')
            done = '%d/%d measured commands (%.0f%%), ~%.0f s left' % (
                self.measured, self.commands_total, 100.0 * self.measured / self.commands_total, left)
        else:
            done = '%d set-up commands' % self.sent
        print('[soak] %s, %.2f commands/s, manager RSS %.1f MB, lost %d (%s)' %
              (done, rate, rss / 1024.0, len(self.ledger.lost_ids), self.segment), flush=True)

    def clamp(self, q, margin=0.0):
        return [min(max(q[k], self.q_min[k] + margin), self.q_max[k] - margin) for k in range(2)]

    def move_to(self, target, depth):
        return self.send([target[0] - self.q[0], target[1] - self.q[1]], depth)

    def random_small(self):
        """A small random command (body acquisition's sizes), reflected at the joint limits."""
        angle = self.rng.uniform(0, 2 * math.pi)
        length = self.rng.uniform(self.step_min, self.step_max)
        dq = [math.cos(angle) * length, math.sin(angle) * length]
        for k in range(2):
            if not (self.q_min[k] <= self.q[k] + dq[k] <= self.q_max[k]):
                dq[k] = -dq[k]
        return dq

    # --- the segments -----------------------------------------------------------------------------------
    def warm_up(self):
        """Zero moves until one comes back as a body observation: the chain is connected (as the driver)."""
        deadline = time.monotonic() + 30
        while self.command_pub.get_num_connections() == 0:
            if time.monotonic() > deadline:
                raise RuntimeError('nobody subscribes to arm/command: is the simulator running?')
            time.sleep(0.1)
        for _ in range(30):
            cid = self.send([0.0, 0.0], 1, warmup=True)
            end = time.monotonic() + 2.0
            while time.monotonic() < end:
                with self.ledger.cond:
                    seen = BODY in self.ledger.records[cid].got
                if seen:
                    self.warmup_commands = cid
                    self.ledger.wait_window(0)
                    return
                time.sleep(0.05)
        raise RuntimeError('no body observation for 30 warm-up commands: is the body detector running?')

    def body_acquisition(self, count):
        """The driver's body acquisition (its plan, its seed): a move to a random posture, then a small command."""
        self.begin('body_acquisition')
        plan = body_acquisition_plan(count // 2, self.q_min, self.q_max, self.step_min, self.step_max, self.seed)
        for posture, probe in plan:
            self.move_to(posture, self.in_flight)
            self.send(probe, self.in_flight)
        self.drain()
        self.status('body_acquisition', done=True)  # the tracker builds its model, the detector saves its store
        time.sleep(2.0)  # the status reaches the tracker before the next command's frames
        self.tracker_ready = True
        # The collision learner still holds the last small commands, which never got a tracked body, until this
        # many later ones are paired: open loop, so that they flush before anything waits for an answer.
        for _ in range(ASSEMBLER_WAITING):
            self.send(self.random_small(), self.in_flight)
        self.drain(lagging_too=True)

    def jacobian_sweep(self, budget):
        self.begin('jacobian_learning')
        moves = euler_sweep(self.grid_n[0], self.grid_n[1], self.q_min, self.q_max, self.sweep_dq)
        for target, _ in moves[:budget]:
            self.move_to(target, self.in_flight)
        self.drain(lagging_too=True)
        return len(moves)

    def box_at(self, touch):
        """experiment::boxBesideLink2: a box beside link 2 that it touches at posture `touch`."""
        l1, l2 = float(self.arm['link_length'][0]), float(self.arm['link_length'][1])
        heading = touch[0] + touch[1]
        ox, oy = l1 * math.cos(touch[0]), l1 * math.sin(touch[0])
        offset = 0.5 * float(self.arm['link_width'][1]) + self.gap + 0.5 * self.box_size[1]
        ax = self.along * l2
        from visual_collision_learning.msg import Obstacle
        o = Obstacle()
        o.name = 'box_a'
        o.pose.position.x = ox + math.cos(heading) * ax - math.sin(heading) * offset
        o.pose.position.y = oy + math.sin(heading) * ax + math.cos(heading) * offset
        o.pose.position.z = self.background_z + 0.5 * self.box_size[2]
        o.pose.orientation.z, o.pose.orientation.w = math.sin(heading / 2), math.cos(heading / 2)
        o.size.x, o.size.y, o.size.z = self.box_size
        return o

    def obstacles(self, boxes):
        req = self.SetObstaclesRequest()
        req.obstacles = boxes
        r = self.set_obstacles(req)
        if not r.success:
            raise RuntimeError('sim/set_obstacles refused: ' + r.message)
        self.box = bool(boxes)

    def learning(self, on):
        r = self.set_learning(on)
        if not r.success:
            raise RuntimeError('collision_learner/set_learning refused: ' + r.message)
        self.learning_on = on

    def approach(self, touch, push_again):
        if self.room() <= 0:
            return
        start = self.clamp([touch[0] + self.rng.uniform(-self.spread, self.spread),
                            touch[1] - self.rng.uniform(*self.back_off)])
        self.send_closed([start[0] - self.q[0], start[1] - self.q[1]])
        for _ in range(self.max_pushes):
            if self.room() <= 0:
                return
            dq = [self.rng.uniform(-self.push_q1, self.push_q1), self.rng.uniform(*self.push)]
            step = self.send_closed(dq)
            if step is None:
                continue
            moved = [a - b for a, b in zip(step.q_after, step.q_before)]
            short = math.sqrt(sum((m - c) ** 2 for m, c in zip(moved, step.dq_commanded))) > 1e-6
            if short or step.clamped:
                if push_again and self.room() > 0:
                    self.send_closed(dq)  # a push that cannot move at all: x(t + dt) = x(t)
                return

    def cycle(self):
        touch = [self.q_min[k] + self.place_a[k] * (self.q_max[k] - self.q_min[k]) for k in range(2)]
        self.begin('collision_learning')
        self.drain(lagging_too=True)
        self.obstacles([])
        self.send_closed([v - q for v, q in zip(self.clamp([touch[0], touch[1] - self.back_off[1]]), self.q)])
        self.obstacles([self.box_at(touch)])
        self.learning(True)
        for _ in range(self.episodes):
            self.approach(touch, True)
        self.learning(False)
        for _ in range(self.test_approaches):
            self.approach(touch, False)
        for _ in range(self.near_postures):
            if self.room() <= 0:
                break
            q = self.clamp([touch[0] + self.rng.uniform(-self.spread, self.spread),
                            touch[1] - self.rng.uniform(*self.near)])
            self.send_closed([q[0] - self.q[0], q[1] - self.q[1]])
        self.obstacles([])
        self.begin('free_motion')
        for _ in range(self.free_commands):
            if self.room() <= 0:
                break
            self.send(self.random_small(), self.in_flight)
        self.drain(lagging_too=True)

    def run(self):
        self.start = time.monotonic()
        self.warmup_commands = 0
        self.warm_up()
        self.start = time.monotonic()
        # Before any frame of the soak: the start-up figure, not a sample (the SIFT workers have not run yet).
        self.rss_start_kb = self.read_rss()['VmRSS']
        acquisition = max(50, self.commands_total // 10)
        self.body_acquisition(acquisition)
        sweep = 0
        if self.sweep:
            sweep = self.jacobian_sweep(self.room())
        self.quiet_sample()  # the set-up's last
        self.setup_commands = self.sent
        self.measuring = True
        print('[soak] set-up done after %d commands: %d measured commands follow' %
              (self.sent, self.commands_total), flush=True)
        while self.room() > 0:
            self.cycle()
        if self.learning_on:
            self.learning(False)
        if self.box:
            self.obstacles([])
        self.ledger.wait_window(0, final=True)
        self.status('free_motion', done=True)
        self.wall = time.monotonic() - self.start
        if self.sample_due or self.sent % self.sample_every:
            self.quiet_sample()
        return acquisition, sweep

    # --- the result -------------------------------------------------------------------------------------
    def result(self, acquisition, sweep, error=None):
        led = self.ledger
        measured = [s for s in self.rss if s['measured']]
        rss = [s['rss_kb'] for s in measured]
        tenth = max(1, len(rss) // 10)
        first = sum(rss[:tenth]) / tenth if rss else float('nan')
        last = sum(rss[-tenth:]) / tenth if rss else float('nan')
        growth = last / first - 1 if rss else float('nan')
        raw = [s['rss_untrimmed_kb'] for s in measured]
        growth_untrimmed = (sum(raw[-tenth:]) / sum(raw[:tenth]) - 1) if raw else float('nan')
        every = [s['rss_kb'] for s in self.rss]  # the first definition: set-up samples too
        tenth_all = max(1, len(every) // 10)
        first_all = sum(every[:tenth_all]) / tenth_all if every else float('nan')
        growth_setup = last / first_all - 1 if every and rss else float('nan')

        def anon(part):
            v = [s['anon_kb'] for s in part if s['anon_kb'] is not None]
            return sum(v) / len(v) if v else None

        lost = len(led.lost_ids)
        expected = {o: 0 for o in OUTPUTS}
        received = {o: 0 for o in OUTPUTS}
        for cid in led.order:
            r = led.records[cid]
            if r.warmup:
                continue
            for o in r.expect:
                expected[o] += 1
                received[o] += o in r.got
            for o in r.got - r.expect:
                led.unexpected[o] += 1
        msgs = led.messages
        coll = msgs.get(COLLISION, [])
        pred = msgs.get(PREDICTION, [])
        found = lambda ms: sum(1 for m in ms if m['found'])  # noqa: E731
        models = os.path.join(self.results_dir, 'models')
        files = {}
        if os.path.isdir(models):
            for name in sorted(os.listdir(models)):
                files[name] = os.path.getsize(os.path.join(models, name))
        failures = []
        if error:
            failures.append('the soak stopped early: %s' % error)
        if self.measured < self.commands_total:
            failures.append('only %d of %d measured commands sent' % (self.measured, self.commands_total))
        if lost:
            failures.append('%d command(s) lost (%s); first ids %s' % (
                lost, ', '.join('%s %d' % (o, n) for o, n in led.lost_by_output.items() if n), led.lost_ids[:10]))
        if not (growth < self.max_growth):
            failures.append('manager RSS grew %.2f %% (%.1f -> %.1f MB, mean of the first and last tenth of %d '
                            'measured samples): the limit is %.0f %%' % (100 * growth, first / 1024, last / 1024,
                                                                         len(rss), 100 * self.max_growth))
        return {
            'commands': self.measured,
            'commands_requested': self.commands_total,
            'setup_commands': self.setup_commands,
            'total_commands': self.sent,
            'lost': lost,
            'lost_by_output': led.lost_by_output,
            'lost_ids': led.lost_ids[:100],
            'rss_first_tenth_kb': round(first, 1),
            'rss_last_tenth_kb': round(last, 1),
            'growth': round(growth, 5),
            'growth_untrimmed': round(growth_untrimmed, 5),
            'growth_including_setup': round(growth_setup, 5),
            'rss_setup_first_tenth_kb': round(first_all, 1),
            'rss_peak_kb': self.read_peak(),
            'rss_start_kb': getattr(self, 'rss_start_kb', None),
            'anon_first_tenth_kb': anon(measured[:tenth]),
            'anon_last_tenth_kb': anon(measured[-tenth:]),
            'max_growth': self.max_growth,
            'passed': not failures,
            'failures': failures,
            'seed': self.seed,
            'wall_time_s': round(getattr(self, 'wall', time.monotonic() - self.start), 1),
            'commands_per_s': round(self.sent / max(getattr(self, 'wall', 1e-9), 1e-9), 3),
            'warmup_commands': self.warmup_commands,
            'timeout_s': self.timeout,
            'commands_in_flight': self.in_flight,
            'manager_pid': self.pid,
            'rss_samples': self.rss,
            'sample_every': self.sample_every,
            'segments': self.segment_counts,
            'answers': {'expected': expected, 'received': received, 'unexpected': led.unexpected,
                        'duplicates': led.duplicates, 'unknown_id': led.unknown},
            'exercised': {
                'body_acquisition_commands': acquisition,
                'body_found': found(msgs.get(BODY, [])), 'bodies': len(msgs.get(BODY, [])),
                'tracked_found': found(msgs.get(TRACKED, [])), 'tracked': len(msgs.get(TRACKED, [])),
                'jacobian_sweep_commands': sweep, 'jacobian_valid_cells': self.valid_cells,
                'predictions': len(pred), 'predictions_online': sum(1 for m in pred if m['online']),
                'predictions_assigned': sum(1 for m in pred if m['assigned']),
                'collision_states': len(coll), 'assessed': sum(1 for m in coll if m['assessed']),
                'blocked': sum(1 for m in coll if m['blocked']),
                'memorised': sum(m['memorised'] for m in coll),
                'collision_memory_size': coll[-1]['memory'] if coll else None,
                'collision_detected': sum(1 for m in coll if m['collision']),
                'static_model_responsible': sum(1 for m in coll if m['assessed'] and m['responsible'] > 0),
                'model_files_bytes': files,
            },
        }


def write_atomically(path, text):
    os.makedirs(os.path.dirname(path) or '.', exist_ok=True)
    tmp = '%s.tmp.%d' % (path, os.getpid())
    with open(tmp, 'w') as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--check', metavar='SOAK_JSON', help='print the verdict of a written result and exit')
    import rospy
    args = parser.parse_args(rospy.myargv()[1:])
    if args.check:
        return check(args.check)
    rospy.init_node('soak')
    try:
        soak = Soak(args)
    except (ValueError, RuntimeError, KeyError) as e:
        rospy.logfatal('soak: %s', e)
        return 2
    error = None
    acquisition = sweep = 0
    try:
        acquisition, sweep = soak.run()
    except Exception as e:  # report what was measured so far, and why it stopped
        error = '%s: %s' % (type(e).__name__, e)
        print('[soak] stopped: ' + error, flush=True)
    r = soak.result(acquisition, sweep, error)
    path = os.path.join(soak.results_dir, 'soak.json')
    write_atomically(path, json.dumps(r, indent=1) + '\n')
    print('[soak] %d measured commands (+%d set-up), %d lost, %.0f s, manager RSS %.1f -> %.1f MB (%+.2f %%; '
          '%+.2f %% from body acquisition); wrote %s' %
          (r['commands'], r['setup_commands'], r['lost'], r['wall_time_s'], r['rss_first_tenth_kb'] / 1024,
           r['rss_last_tenth_kb'] / 1024, 100 * r['growth'], 100 * r['growth_including_setup'], path), flush=True)
    return check(path)


if __name__ == '__main__':
    sys.exit(main())
