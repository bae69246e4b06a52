#!/usr/bin/python3
"""Study (issue 8): can SIFT descriptors alone tell contact from near-contact in this simulator?

Reads a bag of the collision_learning phase (experiment.launch phases:=collision_learning record:=true, e.g. with
models_dir:= an earlier run's models), runs OpenCV's SIFT (the package's parameters) on every after-image, and labels
each learning posture from vision as the learner does: a contact posture when the next push from it was blocked
(collision_state.blocked), a free one when it moved. Candidate contact features are the keypoints within 80 px of the
body at contact postures that lie farther than tau_neg (descriptor distance) from every keypoint near the body at a
free posture; a test image (places A and B) is a collision when k of its keypoints near the body match a candidate
closer than tau_m and closer than r times their nearest free keypoint. Prints TPR / FPR at A and B over a grid of
(tau_neg, tau_m, r, k), against ground_truth/state (within 1 cm). Needs python3-opencv (not installed by make).

    python3 tools/studies/collision_contrast.py RUN/experiment.bag [cache.pkl]   # in a sourced workspace
"""
import os
import sys

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_bag  # noqa: E402


bag_path = sys.argv[1]
cache = sys.argv[2] if len(sys.argv) > 2 else None
rec = study_bag.load(bag_path, cache)
ids = sorted(rec)
sw = rec[ids[0]]['switches']
if not any(sw.values()) or all(sw.values()):
    sys.exit('the bag holds no learning switch on and off (collision_learner/learning): not a collision_learning run')
on = min(k for k, v in sw.items() if v)  # the first learning period (the phase has one)
off = min((k for k, v in sw.items() if not v and k > on), default=None)
if off is None:
    sys.exit('learning was switched on and never off again: an interrupted collision_learning run')
def sets():
    L, A, B = [], [], []
    for i in ids:
        t = rec[i]['truth']
        if t is None or np.isnan(t[0]): continue
        if on < i <= off: L.append(i)
        elif i > off and 'box_a' in t[2]: A.append(i)
        elif i > off and 'box_b' in t[2]: B.append(i)
    return L, A, B
L, A, B = sets()
print('learning', len(L), 'A', len(A), 'B', len(B), 'collisions A', sum(rec[i]['truth'][0] <= 0.01 for i in A), 'B', sum(rec[i]['truth'][0] <= 0.01 for i in B))

def is_push(i):
    """A push towards the box (config/experiment.yaml collision_learning: push 2..4 deg in q2, q1 within 1 deg), not
    the repositioning that starts the next approach (it backs off: dq2 < 0)."""
    dq = rec[i]['step'][3]
    return len(dq) == 2 and 0.0 < dq[1] <= 0.075 and abs(dq[0]) <= 0.02

def near(r, c, rad):
    return np.where(np.linalg.norm(r['xy'] - np.array(c, np.float32), axis=1) <= rad)[0]

def rates(sc, S, k):
    tp = sum(1 for i in S if rec[i]['truth'][0] <= 0.01 and sc[i] >= k); P = sum(1 for i in S if rec[i]['truth'][0] <= 0.01)
    fp = sum(1 for i in S if rec[i]['truth'][0] > 0.01 and sc[i] >= k); N = len(S) - P
    return tp / max(P, 1), fp / max(N, 1)


R = 80
P, N = [], []
for a, b in zip(L, L[1:]):
    c = rec[b]['cs']
    # b must be the push right after posture a (not a repositioning, nor a step lost from the bag).
    if b != a + 1 or not is_push(b) or not c or not c['assessed'] or not rec[a]['cs']: continue
    (P if c['blocked'] else N).append(a)
def near_de(i):
    r = rec[i]
    if not r['cs']: return np.zeros((0, 128), np.float32)
    return r['de'][near(r, r['cs']['body'], R)]
neg = np.concatenate([near_de(i) for i in N]); pos = np.concatenate([near_de(i) for i in P])
print('P frames', len(P), 'N frames', len(N), 'pos', len(pos), 'neg', len(neg)); sys.stdout.flush()
bf = cv2.BFMatcher(cv2.NORM_L2)
dpn = np.array([m[0].distance for m in bf.knnMatch(pos, neg, k=1)])
K = 30
pre = {}
for i in A + B:
    de = near_de(i)
    if len(de) == 0: pre[i] = None; continue
    mm = bf.knnMatch(de, pos, k=K)
    di = np.array([[x.distance for x in m] + [1e9] * (K - len(m)) for m in mm]); ix = np.array([[x.trainIdx for x in m] + [0] * (K - len(m)) for m in mm])
    dn = np.array([m[0].distance for m in bf.knnMatch(de, neg, k=1)])
    pre[i] = (di, ix, dn)
print('precomputed'); sys.stdout.flush()
for tau_neg in [100, 150, 200, 250, 300]:
    keep = dpn > tau_neg
    for tau_m in [100, 150, 200]:
        for ratio in [0.7, 0.85, 1.0]:
            res = []
            for S in (A, B):
                sc = {}
                for i in S:
                    if pre[i] is None: sc[i] = 0; continue
                    di, ix, dn = pre[i]
                    ok = keep[ix]; dm = np.where(ok, di, 1e9).min(axis=1)
                    sc[i] = int(np.sum((dm < tau_m) & (dm < ratio * dn)))
                res.append(sc)
            best = []
            for k in [1, 2, 3, 5]:
                ta, fa = rates(res[0], A, k); tb, fb = rates(res[1], B, k)
                best.append(f'k{k} A {ta*100:3.0f}/{fa*100:4.1f} B {tb*100:3.0f}/{fb*100:4.1f}')
            print(f'tau_neg={tau_neg} mem={keep.sum()} tau_m={tau_m} r={ratio}', ' | '.join(best)); sys.stdout.flush()
