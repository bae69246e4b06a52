#!/usr/bin/python3
"""Writes results_dir/report.md (the paper's figures beside ours) and figures/*.png once the evaluator
has written metrics.json, prints the tables, and exits, which ends the experiment's launch."""
import json
import os
import sys
import threading

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import rospy  # noqa: E402
from sensor_msgs.msg import Image  # noqa: E402
from std_msgs.msg import String  # noqa: E402

from visual_collision_learning.msg import BodyObservation, CollisionState  # noqa: E402

# The paper's results (Sec. 4.2 and Table 2).
PAPER = {
    'body_extraction': {'poses': 116, 'around_link_rate': 1.0, 'on_link_rate': 0.905},
    'sift_matching': {'avg_features': 30.0, 'success_rate': 0.487, 'no_match_rate': 0.340, 'wrong_match_rate': 0.173},
    # Table 1: 294 images, 21 with collision; recognised 15 / 21 and 4 false alarms of 273.
    'collision_detection': {'images': 294, 'collision_images': 21, 'tp': 15, 'fn': 6, 'fp': 4, 'tn': 269},
}
COLLISION_TARGETS = {'tpr': 0.95, 'fpr': 0.01}
DEBUG_FIGURES = 3


def pct(v):
    return '—' if v is None else '%.1f %%' % (100.0 * v)


def num(v, fmt='%.1f'):
    return '—' if v is None else fmt % v


def body_table(m):
    be = m.get('body_extraction')
    if not be:
        return []
    default = be['matcher']
    others = [k for k in be['by_matcher'] if k != default]
    cols = [default] + others
    head = '| body extraction (Sec. 4.2) | paper | ' + ' | '.join('ours, %s%s' % (c, ' (default)' if c == default else '')
                                                           for c in cols) + ' |'
    rows = [head, '|' + '---|' * (2 + len(cols))]
    p = PAPER['body_extraction']
    rows.append('| poses | %d | ' % p['poses'] + ' | '.join('%d' % be['by_matcher'][c]['poses'] for c in cols) + ' |')
    rows.append('| body found | — | ' + ' | '.join(pct(be['by_matcher'][c]['found_rate']) for c in cols) + ' |')
    rows.append('| around the link (≤ 15 px) | %s | ' % pct(p['around_link_rate']) +
                ' | '.join(pct(be['by_matcher'][c]['around_link_rate']) for c in cols) + ' |')
    rows.append('| on the link | %s | ' % pct(p['on_link_rate']) +
                ' | '.join(pct(be['by_matcher'][c]['on_link_rate']) for c in cols) + ' |')
    return rows


def matching_table(m):
    sm = m.get('sift_matching')
    if not sm:
        return []
    default = sm['matcher']
    cols = [default] + [k for k in sm['by_matcher'] if k != default]
    p = PAPER['sift_matching']
    rows = ['| SIFT matching on the hand (Table 2) | paper | ' +
            ' | '.join('ours, %s%s' % (c, ' (default)' if c == default else '') for c in cols) + ' |',
            '|' + '---|' * (2 + len(cols))]
    rows.append('| avg. features on the hand per pair | %s | ' % num(p['avg_features']) +
                ' | '.join(num(sm['by_matcher'][c]['avg_features']) for c in cols) + ' |')
    for key, label in [('success_rate', 'success (within %.0f px)' % sm.get('tolerance_px', 3)),
                       ('no_match_rate', 'failure 1: no match'), ('wrong_match_rate', 'failure 2: wrong match')]:
        rows.append('| %s | %s | ' % (label, pct(p[key])) + ' | '.join(pct(sm['by_matcher'][c][key]) for c in cols) + ' |')
    rows.append('| ceiling: SIFT re-detected the point (within the tolerance) | — | ' +
                ' | '.join(pct(sm['by_matcher'][c].get('repeatable_rate')) for c in cols) + ' |')
    rows.append('| success among re-detected points | — | ' +
                ' | '.join(pct(sm['by_matcher'][c].get('success_of_repeatable_rate')) for c in cols) + ' |')
    return rows


def collision_tables(m):
    """Table 1 of the paper in its layout, at the learning place (A) and at the moved place (B), per recogniser."""
    rows = []
    p = PAPER['collision_detection']
    for key, title in [('collision_detection', 'place A, where collision was learned'),
                       ('collision_detection_moved', 'place B, 0.2 m away, never seen while learning')]:
        c = m.get(key)
        if not c:
            continue
        default = c['recognizer']
        cols = [default] + [k for k in c.get('by_recognizer', {}) if k != default]
        rows += ['**Collision detection (Table 1), %s**: %d images, %d with the arm within %.0f mm of the box%s.' %
                 (title, c['images'], c['collision_images'], 1000 * c['contact_distance_m'],
                  '; %d without a verdict (counted as no collision)' % c['missing'] if c.get('missing') else ''), '']
        head = '| recognised as | paper: collision | paper: no collision | ' + ' | '.join(
            'ours, %s%s: collision | no collision' % (r, ' (default)' if r == default else '') for r in cols) + ' |'
        rows += [head, '|' + '---|' * (3 + 2 * len(cols))]

        def cell(part, whole):
            return '%d / %d [%s]' % (part, whole, pct(part / whole) if whole else '—')
        free_p = p['fp'] + p['tn']
        line_c = '| collision | %s | %s | ' % (cell(p['tp'], p['collision_images']), cell(p['fp'], free_p))
        line_n = '| no collision | %s | %s | ' % (cell(p['fn'], p['collision_images']), cell(p['tn'], free_p))
        for r in cols:
            t = c['by_recognizer'][r]
            free = t['fp'] + t['tn']
            line_c += '%s | %s | ' % (cell(t['tp'], t['collision_images']), cell(t['fp'], free))
            line_n += '%s | %s | ' % (cell(t['fn'], t['collision_images']), cell(t['tn'], free))
        rows += [line_c.rstrip(' '), line_n.rstrip(' '), '']
        d = c['by_recognizer'][default]
        rows += ['Targets (default recogniser): recognised in ≥ %s of the collision images: %s (%s); false alarms ≤ %s: %s (%s).' %
                 (pct(COLLISION_TARGETS['tpr']), pct(d.get('tpr')), target_met_at_least(d.get('tpr'), COLLISION_TARGETS['tpr']),
                  pct(COLLISION_TARGETS['fpr']), pct(d.get('fpr')), target_met(d.get('fpr'), COLLISION_TARGETS['fpr'])), '']
    return rows


def target_met_at_least(value, limit):
    if value is None:
        return 'not measured'
    return 'met' if value >= limit else '**missed**'


def target_met(value, limit):
    """Whether a Jacobian error meets its target (an upper limit)."""
    if value is None:
        return 'not measured'
    return 'met' if value <= limit else '**missed**'


NO_TARGET = 'reported, no target yet'


def jacobian_table(m):
    j = m.get('jacobian')
    if not j:
        return []
    # metrics.json before the held_out block: `held_out` was the estimator's own count, now `held_out_count`.
    held = j.get('held_out') if isinstance(j.get('held_out'), dict) else {}
    count = j.get('held_out_count', j.get('held_out') if not held else 0) or 0
    seq, fixed = j.get('sequential') or {}, j.get('fixed_point') or {}
    rows = ['| image-Jacobian grid (Sec. 3.2) | paper | target | ours, batch | ours, batch + Broyden | target met? |',
            '|---|---|---|---|---|---|']
    rows.append('| cells valid | 11 x 11 grid, no figure | all | %d / %d | | %s |' %
                (j['valid_cells'], j['cells'], 'met' if j['valid_cells'] == j['cells'] else '**missed**'))
    rows.append('| median relative error vs the true Jacobian | — | ≤ 10 %% | %s | | %s |' %
                (pct(j.get('median_rel_error')), target_met(j.get('median_rel_error'), 0.10)))
    rows.append('| 90th percentile relative error | — | ≤ 25 %% | %s | | %s |' %
                (pct(j.get('p90_rel_error')), target_met(j.get('p90_rel_error'), 0.25)))
    rows.append('| held-out prediction J(q) dq, median relative error, as the estimator saw it (%d commands) '
                '| — | ≤ 15 %% | %s | %s | %s |' %
                (count, pct(j.get('prediction_median_rel_error')), pct(j.get('online_prediction_median_rel_error')),
                 target_met(j.get('prediction_median_rel_error'), 0.15)))
    if held:
        rows.append('| held-out commands used (body found, prediction made) / planned | — | | %d / %d | | %s |' %
                    (held.get('used', 0), held.get('planned', 0), NO_TARGET))
        rows.append('| held-out, median relative error of J(q) dq | — | ≤ 15 %% | %s | | %s |' %
                    (pct(held.get('median_rel_error')), target_met(held.get('median_rel_error'), 0.15)))
        rows.append('| held-out, 90th percentile relative error | — | — | %s | | %s |' %
                    (pct(held.get('p90_rel_error')), NO_TARGET))
        rows.append('| held-out, median absolute error | — | — | %s px | | %s |' %
                    (num(held.get('median_abs_error_px')), NO_TARGET))
    if seq:
        rows.append('| sequential x(k-1) + J dq, median relative error (%d of %d commands) | — | — | %s | | %s |' %
                    (seq.get('used', 0), seq.get('commands', 0), pct(seq.get('median_rel_error')), NO_TARGET))
        rows.append('| sequential, 90th percentile relative error | — | — | %s | | %s |' %
                    (pct(seq.get('p90_rel_error')), NO_TARGET))
    if fixed:
        rows.append('| fixed point (tool tip) vs the cell\'s J, median relative error | — | — | %s | | %s |' %
                    (pct(fixed.get('median_rel_error')), NO_TARGET))
        rows.append('| fixed point (tool tip), 90th percentile relative error | — | — | %s | | %s |' %
                    (pct(fixed.get('p90_rel_error')), NO_TARGET))
    return rows


def jacobian_figure(m, path):
    j = m.get('jacobian')
    if not j or not j.get('cell_rel_error'):
        return False
    err = np.array([[np.nan if v is None else v for v in row] for row in j['cell_rel_error']], dtype=float)
    fig, ax = plt.subplots(figsize=(6, 5))
    im = ax.imshow(err.T, origin='lower', cmap='magma_r', vmin=0, vmax=max(0.3, np.nanmax(err) if np.isfinite(err).any() else 0.3))
    ax.set_xlabel('q1 node i')
    ax.set_ylabel('q2 node j')
    ax.set_title('|J_est - J_true|_F / |J_true|_F per cell')
    fig.colorbar(im, ax=ax)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return True


def timing_table(m):
    t = m.get('timing', {})
    rows = ['| timing | value |', '|---|---|']
    rows.append('| wall time of the run | %s s |' % num(t.get('wall_s')))
    rows.append('| frames | %d |' % (t.get('frames') or 0))
    for phase, v in t.get('phases', {}).items():
        rows.append('| phase %s | %s s, %d commands |' % (phase, num(v.get('wall_s')), v.get('commands', 0)))
    rows.append('| feature extraction (SIFT + message), median | %s ms |' % num(t.get('feature_extraction_ms')))
    rows.append('| body detection (match + mean shift + select), median | %s ms |' % num(t.get('body_detection_ms')))
    rows.append('| OpenCV bare SIFT detect+compute, same frames, median | %s ms |' % num(t.get('bare_sift_ms')))
    rows.append('| pipeline / bare SIFT | %s (target ≤ 1.2) |' % num(t.get('pipeline_to_sift_ratio'), '%.2f'))
    return rows


def bar_figure(m, path):
    be, sm = m.get('body_extraction'), m.get('sift_matching')
    if not be or not sm:
        return False
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    labels = ['around link', 'on link']
    series = [('paper', [PAPER['body_extraction']['around_link_rate'], PAPER['body_extraction']['on_link_rate']])]
    for c, v in be['by_matcher'].items():
        series.append((c, [v['around_link_rate'] or 0, v['on_link_rate'] or 0]))
    x = np.arange(len(labels))
    w = 0.8 / len(series)
    for i, (name, vals) in enumerate(series):
        ax[0].bar(x + i * w, vals, w, label=name)
    ax[0].set_xticks(x + 0.4 - w / 2, labels)
    ax[0].set_ylim(0, 1.05)
    ax[0].set_title('body extraction, %d poses' % be['poses'])
    ax[0].legend()
    labels = ['success', 'no match', 'wrong']
    keys = ['success_rate', 'no_match_rate', 'wrong_match_rate']
    series = [('paper', [PAPER['sift_matching'][k] for k in keys])]
    for c, v in sm['by_matcher'].items():
        series.append((c, [v[k] or 0 for k in keys]))
    x = np.arange(len(labels))
    w = 0.8 / len(series)
    for i, (name, vals) in enumerate(series):
        ax[1].bar(x + i * w, vals, w, label=name)
    ax[1].set_xticks(x + 0.4 - w / 2, labels)
    ax[1].set_ylim(0, 1.05)
    ax[1].set_title('SIFT matching on the hand (Table 2)')
    ax[1].legend()
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return True


def main():
    rospy.init_node('report')
    results_dir = rospy.get_param('~results_dir')
    timeout = rospy.get_param('~timeout', 1800.0)
    figures = os.path.join(results_dir, 'figures')
    os.makedirs(figures, exist_ok=True)
    written = threading.Event()
    saved = []

    found_stamps = set()  # only frames whose body was found are worth a figure (not the warm-up moves)

    def on_body(msg):
        if msg.found:
            found_stamps.add(msg.header.stamp.to_nsec())

    def on_debug(msg):
        if len(saved) >= DEBUG_FIGURES or msg.encoding != 'rgb8' or msg.header.stamp.to_nsec() not in found_stamps:
            return
        img = np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.width, 3)
        path = os.path.join(figures, 'body_detection_%d.png' % len(saved))
        plt.imsave(path, img)
        saved.append(os.path.basename(path))

    collision_saved = []
    memorised_stamps = set()  # the frames in which features were memorised: the paper's Figure 4

    def on_state(msg):
        if msg.memorised > 0:
            memorised_stamps.add(msg.header.stamp.to_nsec())

    def on_collision_debug(msg):
        if len(collision_saved) >= DEBUG_FIGURES or msg.encoding != 'rgb8' or \
                msg.header.stamp.to_nsec() not in memorised_stamps:
            return
        img = np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.width, 3)
        path = os.path.join(figures, 'collision_features_%d.png' % len(collision_saved))
        plt.imsave(path, img)
        collision_saved.append(os.path.basename(path))

    rospy.Subscriber('collision_state', CollisionState, on_state, queue_size=50)
    rospy.Subscriber('collision_learner/debug_image', Image, on_collision_debug, queue_size=2, buff_size=2 ** 24)
    rospy.Subscriber('body', BodyObservation, on_body, queue_size=20)
    rospy.Subscriber('body_detector/debug_image', Image, on_debug, queue_size=2, buff_size=2 ** 24)
    rospy.Subscriber('evaluation/written', String, lambda m: written.set(), queue_size=1)
    if not written.wait(timeout):
        rospy.logfatal('report: no metrics.json within %.0f s', timeout)
        sys.exit(1)
    with open(os.path.join(results_dir, 'metrics.json')) as f:
        m = json.load(f)

    lines = ['# visual_collision_learning: results', '',
             'Seed %d; phases: %s.%s' % (m.get('seed', 0), ', '.join(m.get('phases', [])),
                                         ' **The run was aborted: see the console.**' if m.get('aborted') else ''), '']
    for table in (body_table(m), matching_table(m), jacobian_table(m), collision_tables(m), timing_table(m)):
        if table:
            lines += table + ['']
    if bar_figure(m, os.path.join(figures, 'paper_vs_ours.png')):
        lines += ['![paper vs ours](figures/paper_vs_ours.png)', '']
    if jacobian_figure(m, os.path.join(figures, 'jacobian_error.png')):
        lines += ['![Jacobian error over the grid](figures/jacobian_error.png)', '']
    for name in saved:
        lines += ['![body detection: matched blue, unmatched red, body cluster outlined](figures/%s)' % name]
    for name in collision_saved:
        lines += ['![collision: emerged red, dropped as noise grey, memorised yellow, recognised magenta](figures/%s)' % name]
    text = '\n'.join(lines) + '\n'
    with open(os.path.join(results_dir, 'report.md.tmp'), 'w') as f:
        f.write(text)
    os.replace(os.path.join(results_dir, 'report.md.tmp'), os.path.join(results_dir, 'report.md'))
    rospy.loginfo('report: wrote %s', os.path.join(results_dir, 'report.md'))


if __name__ == '__main__':
    main()
