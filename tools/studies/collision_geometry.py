#!/usr/bin/python3
"""Study (issue 8): a geometric contact recogniser, from vision and depth, on a bag of the collision phase.

What it does, as a learner could on a real arm (nothing of ground_truth/ is used but to score):
 1. the table plane from the depth of a frame before the box was placed (least squares, refit on the majority);
 2. the obstacle's features at place A: keypoints at the same pixel with the same descriptor in at least 80 % of the
    learning frames (static), absent from the frame before the box, and 5 cm or more above the table (not the arm);
 3. the contact locus: the tracked body point in 3-D (depth) at every learning posture from which the next push was
    blocked (collision_state.blocked, from vision);
 4. for a test image: the obstacle's pose against A by RANSAC over its matched features in 3-D (rigid, 5 mm), the
    body point carried into A's obstacle frame, and a collision when it lies within eps of the locus.
Prints TPR / FPR at A and B (ground truth: within 1 cm) for several eps, and the true distances of the errors.
The depth here is the simulator's rendered depth, so this is an upper bound for stereo depth. Needs python3-opencv.

    python3 tools/studies/collision_geometry.py RUN/experiment.bag [cache.pkl]   # in a sourced workspace
The bag: experiment.launch phases:=collision_learning record:=true (models_dir:= an earlier run's models).
"""
import os
import sys

import cv2
import numpy as np
import rosbag

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_bag  # noqa: E402


bag_path = sys.argv[1]
cache = sys.argv[2] if len(sys.argv) > 2 else None
rec = study_bag.load(bag_path, cache)
bag = rosbag.Bag(bag_path)
depth, K = {}, None
for topic, m, t in bag.read_messages(topics=['stereo/depth/image_raw', 'stereo/left/camera_info']):
    if topic == 'stereo/left/camera_info':
        K = np.array(m.K).reshape(3, 3)
    else:
        depth[m.header.stamp.to_nsec()] = np.frombuffer(m.data, np.float32).reshape(m.height, m.width)
fx, fy, cx, cy = K[0, 0], K[1, 1], K[0, 2], K[1, 2]
ids = sorted(rec)
sw = rec[ids[0]]['switches']
if not any(sw.values()) or all(sw.values()):
    sys.exit('the bag holds no learning switch on and off (collision_learner/learning): not a collision_learning run')
on = min(k for k, v in sw.items() if v)
off = min((k for k, v in sw.items() if not v and k > on), default=None)
if off is None:
    sys.exit('learning was switched on and never off again: an interrupted collision_learning run')
def truth(i): return rec[i]['truth']
L = [i for i in ids if on < i <= off and truth(i) and not np.isnan(truth(i)[0])]
A = [i for i in ids if i > off and truth(i) and not np.isnan(truth(i)[0]) and 'box_a' in truth(i)[2]]
B = [i for i in ids if i > off and truth(i) and not np.isnan(truth(i)[0]) and 'box_b' in truth(i)[2]]
pre = [i for i in ids if i <= on]  # frames before the box (the first steps of the phase)
if not pre:
    sys.exit('no frame before the learning switch: the table cannot be seen without the box')
print('L', len(L), 'A', len(A), 'B', len(B), 'pre-box frames', pre)

def is_push(i):
    """A push towards the box (config/experiment.yaml collision_learning: push 2..4 deg in q2, q1 within 1 deg), not
    the repositioning that starts the next approach (it backs off: dq2 < 0)."""
    dq = rec[i]['step'][3]
    return len(dq) == 2 and 0.0 < dq[1] <= 0.075 and abs(dq[0]) <= 0.02

def back(i, xy):
    d = depth[rec[i]['stamp']]
    u = np.clip(np.round(xy[:, 0]).astype(int), 0, d.shape[1] - 1); v = np.clip(np.round(xy[:, 1]).astype(int), 0, d.shape[0] - 1)
    z = d[v, u]  # NaN where nothing was drawn
    return np.stack([(xy[:, 0] - cx) / fx * z, (xy[:, 1] - cy) / fy * z, z], axis=1)

# Obstacle features at A: keypoints at (nearly) the same pixel with (nearly) the same descriptor in most learning
# frames, and absent from the frame(s) before the box was placed.
bf = cv2.BFMatcher(cv2.NORM_L2)
ref = rec[L[0]]
count = np.zeros(len(ref['xy']))
for i in L[1:]:
    r = rec[i]
    for j, m in enumerate(bf.knnMatch(ref['de'], r['de'], k=1)):
        if m and m[0].distance < 100 and np.linalg.norm(r['xy'][m[0].trainIdx] - ref['xy'][j]) < 1.5: count[j] += 1
static = count >= 0.8 * (len(L) - 1)
before_box = rec[pre[-1]] if pre else None
new = np.ones(len(ref['xy']), bool)
if before_box is not None:
    for j, m in enumerate(bf.knnMatch(ref['de'], before_box['de'], k=1)):
        if m and m[0].distance < 100 and np.linalg.norm(before_box['xy'][m[0].trainIdx] - ref['xy'][j]) < 1.5: new[j] = False
# The table plane from the depth of a frame before the box (least squares over a grid of pixels, refit on the
# majority): the obstacle stands above it.
d0 = depth[rec[pre[-1]]['stamp']]
vv, uu = np.mgrid[0:d0.shape[0]:8, 0:d0.shape[1]:8]
pts = back(pre[-1], np.stack([uu.ravel(), vv.ravel()], 1).astype(np.float32))
pts = pts[np.isfinite(pts).all(1)]
keep = np.ones(len(pts), bool)
for _ in range(5):
    c = pts[keep].mean(0); U, S, Vt = np.linalg.svd(pts[keep] - c); nrm = Vt[2]
    res = (pts - c) @ nrm
    keep = np.abs(res) < 0.01
if nrm[2] > 0: nrm = -nrm  # towards the camera
height = lambda X: (X - c) @ nrm
Xref = back(L[0], ref['xy'])
high = height(Xref) > 0.05  # well above the table and above the arm (3 cm thick)
print('plane normal', nrm.round(3), 'inliers', keep.mean().round(3))
obst = np.where(static & new & high)[0]
print('static', static.sum(), 'obstacle features', len(obst))
O_de = ref['de'][obst]; O_xy = ref['xy'][obst]; O_X = back(L[0], O_xy)

# Contact locus at A: the body point (3-D) at every contact posture (the next push blocked).
P = []
for a, b in zip(L, L[1:]):
    c = rec[b]['cs']
    if b == a + 1 and is_push(b) and c and c['assessed'] and c['blocked'] and rec[a]['cs']: P.append(a)
def body3d(i):
    return back(i, np.array([rec[i]['cs']['body']], np.float32))[0]
C = np.array([body3d(i) for i in P])
print('contact postures', len(P))

def rigid(Xs, Ys):  # least-squares R, t with Ys ~ R Xs + t
    mx, my = Xs.mean(0), Ys.mean(0)
    U, S, Vt = np.linalg.svd((Xs - mx).T @ (Ys - my))
    D = np.diag([1, 1, np.sign(np.linalg.det(Vt.T @ U.T))])
    R = Vt.T @ D @ U.T
    return R, my - R @ mx

rng = np.random.default_rng(1)
def pose(i):
    """R, t mapping the A obstacle frame into frame i, by RANSAC over matched obstacle features."""
    r = rec[i]
    ms = bf.knnMatch(O_de, r['de'], k=2)
    pairs = [(q, m[0].trainIdx) for q, m in enumerate(ms) if len(m) == 2 and m[0].distance < 0.8 * m[1].distance]
    if len(pairs) < 4: return None, 0
    src = O_X[[p[0] for p in pairs]]; dst = back(i, r['xy'][[p[1] for p in pairs]])
    best, inl = None, np.zeros(len(pairs), bool)
    for _ in range(300):
        s = rng.choice(len(pairs), 3, replace=False)
        R, t = rigid(src[s], dst[s])
        e = np.linalg.norm((src @ R.T + t) - dst, axis=1)
        ok = e < 0.005
        if ok.sum() > inl.sum(): inl, best = ok, (R, t)
    if inl.sum() < 4: return None, int(inl.sum())
    R, t = rigid(src[inl], dst[inl])
    return (R, t), int(inl.sum())

def score(S):
    out = {}
    for i in S:
        T, n = pose(i)
        if T is None or not rec[i]['cs']: out[i] = (np.inf, n); continue
        R, t = T
        Xb = body3d(i)
        Xa = R.T @ (Xb - t)  # the body point in the A obstacle frame
        out[i] = (np.min(np.linalg.norm(C - Xa, axis=1)), n)
    return out
for name, S in (('A', A), ('B', B)):
    sc = score(S)
    d = np.array([sc[i][0] for i in S]); d[~np.isfinite(d)] = 9.9; gt = np.array([truth(i)[0] <= 0.01 for i in S]); n = np.array([sc[i][1] for i in S])
    print(name, 'inliers median', np.median(n), 'no pose', np.sum(~np.isfinite(d)))
    for eps in [0.002, 0.004, 0.006, 0.008, 0.010, 0.015]:
        det = d < eps
        print(f'  eps {eps*1000:4.0f} mm: TPR {det[gt].mean()*100:5.1f}%  FPR {det[~gt].mean()*100:5.1f}%')
    # how far the misses and false alarms are
    print('  contact images: distance to locus median %.1f mm, p90 %.1f' % (np.median(d[gt]) * 1000, np.percentile(d[gt], 90) * 1000))
    print('  others: p10 %.1f mm, median %.1f' % (np.percentile(d[~gt], 10) * 1000, np.median(d[~gt]) * 1000))
    true_d = np.array([truth(i)[0] for i in S])
    fa = (d < 0.006) & ~gt
    print('  false alarms at 6 mm: true distance [cm]', np.sort(true_d[fa] * 100).round(2))
    miss = (d >= 0.004) & gt
    print('  misses at 4 mm: true distance [cm]', np.sort(true_d[miss] * 100).round(2)[:20])
