#!/usr/bin/python3
"""Writes results_dir/report.md (the paper's figures beside ours) and figures/*.png from metrics.json.

Two ways to run it:
  - as the experiment's `report` node (launch/experiment.launch): waits for the evaluator's metrics.json
    (evaluation/written), saves debug figures seen meanwhile, writes the report and exits, which ends the launch.
    Private params: ~results_dir (required), ~timeout [s], ~compare_results_dirs (comma-separated, may be empty).
  - by hand, no ROS master needed, on a finished run:
      make_report.py --results-dir DIR [--compare DIR[,DIR]]
Each compare dir (its metrics.json) adds a column "σ = <its camera_noise_stddev>" beside ours to the body
tracking, Jacobian, Table 2 and reaching/avoidance rows; a missing or unfinished one is said in the report.
figures/reaching.png and figures/avoidance.png are drawn over figures/{reaching,avoidance}_camera.png, the left
camera image the evaluator saves at each phase's demo (a blank image when it is missing).
"""
import argparse
import glob
import json
import os
import sys
import threading
import time

import matplotlib
matplotlib.use('Agg')
import matplotlib.collections  # noqa: E402
import matplotlib.lines  # noqa: E402
import matplotlib.patches  # noqa: E402
import matplotlib.patheffects  # noqa: E402
import matplotlib.ticker  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# The paper's results (Sec. 4.2 and Table 2).
PAPER = {
    'body_extraction': {'poses': 116, 'around_link_rate': 1.0, 'on_link_rate': 0.905},
    'sift_matching': {'avg_features': 30.0, 'success_rate': 0.487, 'no_match_rate': 0.340, 'wrong_match_rate': 0.173},
    # Table 1: 294 images, 21 with collision; recognised 15 / 21 and 4 false alarms of 273.
    'collision_detection': {'images': 294, 'collision_images': 21, 'tp': 15, 'fn': 6, 'fp': 4, 'tn': 269},
}
COLLISION_TARGETS = {'tpr': 0.95, 'fpr': 0.01}
# Body tracking: the tracked point stays on one material point of one link.
TRACKING_TARGETS = {'modal_link_rate': 0.99, 'spread_mm': 15.0}
# Jacobian: the grid against the tracked point's own exact Jacobian, and its predictions.
JACOBIAN_TARGETS = {'tracked_median': 0.08, 'tracked_p90': 0.20, 'held_out_median': 0.08, 'sequential_median': 0.10}
MATCHING_TARGETS = {'wrong_match_rate': 0.02}  # at the 3 px headline tolerance
DEBUG_FIGURES = 3


def pct(v):
    return '—' if v is None else '%.1f %%' % (100.0 * v)


def num(v, fmt='%.1f'):
    return '—' if v is None else fmt % v


def get(d, *path):
    """d[path[0]][path[1]]..., None where a level is missing or not an object (older metrics.json)."""
    for key in path:
        if not isinstance(d, dict):
            return None
        d = d.get(key)
    return d


def noise_label(m):
    """'σ = 4' from the run's camera_noise_stddev; None when its metrics.json predates the key."""
    v = m.get('camera_noise_stddev')
    return None if v is None else 'σ = %g' % v


def ours_label(m):
    label = noise_label(m)
    return 'ours' if label is None else 'ours, %s' % label


def limit_pct(limit):
    """A target as a percentage: 0.08 -> '8 %'."""
    return '%g %%' % (100.0 * limit)


def verdict(value, limit, at_least=False):
    """'met', '**missed**' or 'not measured' for one value against its target."""
    return target_met_at_least(value, limit) if at_least else target_met(value, limit)


def with_verdict(text, value, limit, at_least=False):
    """A compare run's cell: the value and whether it meets the target, e.g. '99.2 % (met)'."""
    if value is None:
        return 'not measured'
    return '%s (%s)' % (text, verdict(value, limit, at_least))


def load_compares(dirs):
    """[(column label, metrics)] of the compare runs that have a metrics.json, and a note per run for the report."""
    runs, notes = [], []
    labels = []
    for d in dirs:
        path = d if os.path.isfile(d) else os.path.join(d, 'metrics.json')
        try:
            with open(path) as f:
                cm = json.load(f)
        except FileNotFoundError:
            notes.append('Compare run `%s`: no metrics.json (missing or not finished): not compared.' % d)
            continue
        except (OSError, ValueError) as e:
            notes.append('Compare run `%s`: metrics.json unreadable (%s): not compared.' % (d, e))
            continue
        if not isinstance(cm, dict):
            notes.append('Compare run `%s`: metrics.json is not an object: not compared.' % d)
            continue
        label = noise_label(cm) or 'σ = ?'
        if label in labels:  # two runs at the same noise: keep the columns apart
            label = '%s [%d]' % (label, labels.count(label) + 1)
        labels.append(label)
        runs.append((label, cm))
        notes.append('Compare run `%s`: column "%s"%s%s.' % (
            d, label, '' if noise_label(cm) else ' (its metrics.json has no camera_noise_stddev)',
            '; **it was aborted**' if cm.get('aborted') else ''))
    return runs, notes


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


def tolerance_keys(*blocks):
    """The at_px keys of the given sift_matching blocks, in numeric order ('1', '2', '3')."""
    keys = set()
    for b in blocks:
        keys.update((get(b, 'at_px') or {}).keys())
    return sorted(keys, key=float)


def matching_table(m, compares=()):
    sm = m.get('sift_matching')
    if not sm:
        return ['**SIFT matching on the hand (Table 2)**: not measured (no `sift_matching` in metrics.json).']
    default = sm['matcher']
    cols = [default] + [k for k in sm['by_matcher'] if k != default]
    p = PAPER['sift_matching']
    # The compare runs: their primary matcher's figures (the top keys of their sift_matching block).
    others = [(label, cm.get('sift_matching')) for label, cm in compares]
    rows = ['| SIFT matching on the hand (Table 2) | paper | ' +
            ' | '.join('%s, %s%s' % (ours_label(m), c, ' (default)' if c == default else '') for c in cols) +
            ''.join(' | %s, %s' % (label, get(o, 'matcher') or '—') for label, o in others) + ' |',
            '|' + '---|' * (2 + len(cols) + len(others))]

    def line(label, paper, ours_of, other_of=None):
        other_of = other_of or ours_of
        return ('| %s | %s | ' % (label, paper) + ' | '.join(ours_of(sm['by_matcher'][c]) for c in cols) +
                ''.join(' | ' + (other_of(o) if o else 'not measured') for _, o in others) + ' |')

    rows.append(line('avg. features on the hand per pair', num(p['avg_features']),
                     lambda b: num(b.get('avg_features'))))
    for key, label in [('success_rate', 'success (within %g px, the headline)' % sm.get('tolerance_px', 3)),
                       ('no_match_rate', 'failure 1: no match'), ('wrong_match_rate', 'failure 2: wrong match')]:
        rows.append(line(label, pct(p[key]), lambda b, k=key: pct(b.get(k))))
    rows.append(line('ceiling: SIFT re-detected the point (within the tolerance)', '—',
                     lambda b: pct(b.get('repeatable_rate'))))
    rows.append(line('success among re-detected points', '—', lambda b: pct(b.get('success_of_repeatable_rate'))))
    keys = tolerance_keys(sm, *[o for _, o in others])
    if not keys:
        rows.append(line('at 1 / 2 / 3 px', '—', lambda b: 'not measured'))
    for t in keys:
        for key, label in [('success_rate', 'at %s px: success' % t), ('wrong_match_rate', 'at %s px: wrong match' % t),
                           ('repeatable_rate', 'at %s px: re-detected (ceiling)' % t)]:
            rows.append(line(label, '—', lambda b, t=t, k=key: pct(get(b, 'at_px', t, k)) if get(b, 'at_px', t) else
                             'not measured'))
    limit = MATCHING_TARGETS['wrong_match_rate']
    wrong = sm.get('wrong_match_rate')
    sentence = 'Target (%s, at the %g px headline): wrong matches ≤ %s: %s (%s)' % (
        default, sm.get('tolerance_px', 3), limit_pct(limit), pct(wrong), verdict(wrong, limit))
    for label, o in others:
        w = get(o, 'wrong_match_rate')
        sentence += '; %s: %s' % (label, with_verdict(pct(w), w, limit))
    rows += ['', sentence + '. The 3 px headline equals the body detector\'s guided-pass radius; the rates at 1 and '
             '2 px show how much of its success is the line drawn at that radius. No match does not depend on the '
             'tolerance.']
    return rows


def body_tracking_table(m, compares=()):
    """The tracked point (body/tracked) against the motion cluster (body, the baseline): does each stay on one
    material point of the arm?"""
    runs = [(ours_label(m), m)] + list(compares)
    if not any(r.get('body_tracking') or r.get('body_cluster') for _, r in runs):
        return ['**Body tracking**: not measured (no `body_tracking` or `body_cluster` in metrics.json).']
    rows = ['| body tracking: one material point of the arm? | target | ' + ' | '.join(label for label, _ in runs) +
            ' | target met? |', '|' + '---|' * (3 + len(runs))]
    rate_limit, spread_limit = TRACKING_TARGETS['modal_link_rate'], TRACKING_TARGETS['spread_mm']

    def rate_text(b):
        if b.get('modal_link_rate') is None:
            return '—'
        return '%s%s' % (pct(b.get('modal_link_rate')), ' (link %d)' % b['modal_link'] if b.get('modal_link') else '')

    def spread_text(b):
        return '—' if b.get('spread_mm') is None else '%.1f mm' % b['spread_mm']

    for key, name, targets in [('body_tracking', 'tracked point', True), ('body_cluster', 'motion cluster (baseline)',
                                                                           False)]:
        def line(label, target, text_of, value_of=None, limit=None, at_least=False):
            cells = []
            for i, (_, r) in enumerate(runs):
                b = r.get(key)
                if not b:
                    cells.append('not measured')
                elif limit is None or i == 0:
                    cells.append(text_of(b))
                else:
                    cells.append(with_verdict(text_of(b), value_of(b), limit, at_least))
            ours = m.get(key)
            met = NO_TARGET if limit is None else verdict(value_of(ours) if ours else None, limit, at_least)
            return '| %s | %s | %s | %s |' % (label, target, ' | '.join(cells), met)

        rows.append(line('%s: observations (found)' % name, '—',
                         lambda b: '%d (%d)' % (b.get('observations', 0), b.get('found', 0))))
        if targets:
            rows.append(line('%s: found ones on its modal link' % name, '≥ %s' % limit_pct(rate_limit), rate_text,
                             lambda b: b.get('modal_link_rate'), rate_limit, at_least=True))
            rows.append(line('%s: spread on the modal link (RMS)' % name, '≤ %.0f mm' % spread_limit, spread_text,
                             lambda b: b.get('spread_mm'), spread_limit))
        else:
            rows.append(line('%s: found ones on its modal link' % name, '—', rate_text))
            rows.append(line('%s: spread on the modal link (RMS)' % name, '—', spread_text))
    t = m.get('body_tracking') or {}
    mean, rate = t.get('mean_point_in_link_m'), t.get('modal_link_rate')
    rows += ['', 'Targets (tracked point): on the modal link ≥ %s: %s, %s; spread ≤ %.0f mm: %s, %s.%s' % (
        limit_pct(rate_limit), pct(rate), verdict(rate, rate_limit, at_least=True),
        spread_limit, spread_text(t) if t else '—', verdict(t.get('spread_mm'), spread_limit),
        ' Its mean material point: link %d, (%s) mm in the link\'s frame.' % (
            t['modal_link'], ', '.join('%.1f' % (1000 * v) for v in mean)) if mean and t.get('modal_link') else '')]
    return rows


# Where on the arm the points lie: one colour a series, the baseline drawn first (under the tracked point).
TRACKING_SERIES = [('body_cluster', 'motion cluster (baseline)', 'tab:orange'),
                   ('body_tracking', 'tracked point', 'tab:blue')]
TRACKING_FIGURE = 'body_tracking.png'


def arm_dimensions_mm(m):
    """{link: (length, width)} [mm] from metrics.json's arm block; None when it is missing or not two of each."""
    lengths, widths = get(m, 'arm', 'link_length_m'), get(m, 'arm', 'link_width_m')
    if not (isinstance(lengths, list) and isinstance(widths, list) and len(lengths) == len(widths) == 2):
        return None
    if not all(isinstance(v, (int, float)) and v > 0 for v in lengths + widths):
        return None
    return {k + 1: (1000.0 * lengths[k], 1000.0 * widths[k]) for k in range(2)}


def tracking_points(m):
    """[(block, label, colour, {link: Nx2 array [mm]})] of the series whose block has points_mm (even empty)."""
    series = []
    for key, label, colour in TRACKING_SERIES:
        rows = get(m, key, 'points_mm')
        if not isinstance(rows, list):
            continue
        by_link = {}
        for row in rows:
            if isinstance(row, list) and len(row) == 3 and row[0] in (1, 2) and None not in row:
                by_link.setdefault(int(row[0]), []).append(row[1:])
        series.append((m[key], label, colour, {k: np.array(v, dtype=float) for k, v in by_link.items()}))
    return series


def body_tracking_figure(m, path):
    """figures/body_tracking.png: each series' points on the links, top view in each link's frame [mm], one panel a
    link that has points, with the links' outlines (metrics.json's arm) and each series' mean on its modal link.
    Returns None when drawn, else why not (for the report)."""
    arm = arm_dimensions_mm(m)
    series = tracking_points(m)
    if arm is None or not series:
        return 'not measured (no `%s` in metrics.json)' % ('arm' if series else 'points_mm')
    links = sorted({k for *_, by_link in series for k in by_link})
    if not links:
        return 'nothing to draw: no found observation lies on the arm'
    # One scale for every panel: the links side by side in size, each its rendered box (half a width past each end).
    margin = 12.0
    half_w = max(arm[k][1] for k in links) / 2
    x_lim = (-half_w - margin, max(arm[k][0] + arm[k][1] / 2 for k in links) + margin)
    y_top = half_w + margin
    for *_, by_link in series:  # a point off its box (it should not be) still shows
        for pts in by_link.values():
            x_lim = (min(x_lim[0], pts[:, 0].min() - 5), max(x_lim[1], pts[:, 0].max() + 5))
            y_top = max(y_top, np.abs(pts[:, 1]).max() + 5)
    panel_h = 7.0 * 2 * y_top / (x_lim[1] - x_lim[0])  # equal aspect over about 7 in of axes width
    fig, axes = plt.subplots(len(links), 1, figsize=(8, 1.3 + len(links) * (panel_h + 0.55)), squeeze=False)
    ends = {1: ('joint 1', 'joint 2'), 2: ('joint 2', 'tip')}
    for ax, link in zip(axes[:, 0], links):
        length, width = arm[link]
        ax.add_patch(matplotlib.patches.Rectangle((-width / 2, -width / 2), length + width, width, facecolor='#eeeeee',
                                                  edgecolor='black', linewidth=1.0, zorder=0))
        ax.plot([0, length], [0, 0], color='grey', linewidth=0.6, linestyle='--', zorder=1)
        ax.plot([0, length], [0, 0], linestyle='none', marker='o', markersize=5, markerfacecolor='white',
                markeredgecolor='grey', zorder=1)
        for x, name in zip((0, length), ends[link]):
            ax.annotate(name, (x, -width / 2), xytext=(0, -3), textcoords='offset points', ha='center', va='top',
                        fontsize=8, color='dimgrey')
        for block, label, colour, by_link in series:
            pts = by_link.get(link)
            if pts is not None:
                ax.scatter(pts[:, 0], pts[:, 1], s=9, color=colour, alpha=0.45, linewidths=0, zorder=2)
            mean = block.get('mean_point_in_link_m')
            if block.get('modal_link') == link and isinstance(mean, list) and None not in mean[:2]:
                ax.plot(1000 * mean[0], 1000 * mean[1], marker='X', markersize=11, color=colour,
                        markeredgecolor='black', markeredgewidth=0.8, linestyle='none', zorder=3)
        ax.set_xlim(*x_lim)
        ax.set_ylim(-y_top, y_top)
        ax.set_aspect('equal')
        ax.set_title('link %d: %.0f mm joint to %s, %.0f mm wide' % (link, length, ends[link][1], width),
                     loc='left', fontsize=9)
        ax.set_ylabel('y across [mm]', fontsize=8)
        ax.tick_params(labelsize=8)
    axes[-1, 0].set_xlabel('x along the link [mm]', fontsize=9)
    handles, means = [], []  # two legend columns: the points, then the means
    for block, label, colour, by_link in series:
        n = sum(len(p) for p in by_link.values())
        spread = block.get('spread_mm')
        modal = block.get('modal_link')
        handles.append(matplotlib.lines.Line2D(
            [], [], linestyle='none', marker='o', markersize=5, color=colour, alpha=0.7,
            label='%s: %d of %d found, spread %s%s' % (label, n, block.get('found', 0),
                                                        '—' if spread is None else '%.1f mm' % spread,
                                                        ' (RMS, link %d)' % modal if modal else '')))
        if modal:
            means.append(matplotlib.lines.Line2D([], [], linestyle='none', marker='X', markersize=9, color=colour,
                                                 markeredgecolor='black', markeredgewidth=0.8,
                                                 label='%s: mean (link %d)' % (label.split(' (')[0], modal)))
    handles += means
    fig.suptitle('Where on the arm each found observation lies (top view, in its link\'s frame)', fontsize=10)
    fig.legend(handles=handles, loc='lower center', ncol=2 if means else 1, fontsize=8, frameon=False)
    rows = max(len(handles) - len(means), len(means))
    fig.tight_layout(rect=(0, (0.1 + 0.18 * rows) / fig.get_figheight(), 1, 1))
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return None


def body_tracking_figure_lines(m, figures):
    """The figure under the body tracking table and its caption, or why there is none; [] without either block."""
    if not (m.get('body_tracking') or m.get('body_cluster')):
        return []
    why_not = body_tracking_figure(m, os.path.join(figures, TRACKING_FIGURE))
    if why_not:
        return ['**Where on the arm the points lie** (figures/%s): %s.' % (TRACKING_FIGURE, why_not)]
    return ['![where on the arm the tracked point and the motion cluster lie](figures/%s)' % TRACKING_FIGURE, '',
            '*Each found observation\'s material point in its link\'s frame, seen from above: tracked point blue, '
            'motion cluster orange, × its mean on its modal link, grey the link (joint to joint and half a width '
            'beyond); at most 1000 points a series, evenly subsampled.*']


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


def jacobian_table(m, compares=()):
    j = m.get('jacobian')
    if not j:
        return ['**Image-Jacobian grid**: not measured (no `jacobian` in metrics.json).']
    others = [(label, cm.get('jacobian') or {}) for label, cm in compares]
    # metrics.json before the held_out block: `held_out` was the estimator's own count, now `held_out_count`.
    held = j.get('held_out') if isinstance(j.get('held_out'), dict) else {}
    count = j.get('held_out_count', j.get('held_out') if not held else 0) or 0
    seq, fixed = j.get('sequential') or {}, j.get('fixed_point') or {}
    tracked = j.get('tracked_point') if isinstance(j.get('tracked_point'), dict) else None
    rows = ['| image-Jacobian grid (Sec. 3.2) | paper | target | %s, batch | %s, batch + Broyden | ' %
            (ours_label(m), ours_label(m)) + ''.join('%s, batch | ' % label for label, _ in others) + 'target met? |',
            '|' + '---|' * (6 + len(others))]

    def line(label, paper, target, ours, broyden, met, other_of=lambda o: '', limit=None, value_of=None):
        cells = []
        for _, o in others:
            if not o:
                cells.append('not measured')
            elif limit is None:
                cells.append(other_of(o))
            else:
                cells.append(with_verdict(other_of(o), value_of(o), limit))
        return '| ' + ' | '.join([label, paper, target, ours, broyden] + cells + [met]).replace('|  |', '| |') + ' |'

    def error_line(label, path, limit=None):
        """One relative error at `path` in the jacobian block: ours, each compare run's, and the target."""
        value = get(j, *path)
        return line(label, '—', '≤ %s' % limit_pct(limit) if limit is not None else '—', pct(value), '',
                    verdict(value, limit) if limit is not None else NO_TARGET, lambda o: pct(get(o, *path)), limit,
                    lambda o: get(o, *path))

    rows.append(line('cells valid', '11 x 11 grid, no figure', 'all', '%d / %d' % (j['valid_cells'], j['cells']), '',
                     'met' if j['valid_cells'] == j['cells'] else '**missed**',
                     lambda o: '%d / %d' % (o.get('valid_cells', 0), o.get('cells', 0))))
    rows.append(error_line('median relative error vs the true Jacobian', ('median_rel_error',), 0.10))
    rows.append(error_line('90th percentile relative error', ('p90_rel_error',), 0.25))
    rows.append(line('held-out prediction J(q) dq, median relative error, as the estimator saw it (%d commands)' %
                     count, '—', '≤ 15 %', pct(j.get('prediction_median_rel_error')),
                     pct(j.get('online_prediction_median_rel_error')),
                     target_met(j.get('prediction_median_rel_error'), 0.15),
                     lambda o: pct(o.get('prediction_median_rel_error')), 0.15,
                     lambda o: o.get('prediction_median_rel_error')))
    if held:
        rows.append(line('held-out commands used (body found, prediction made) / planned', '—', '',
                         '%d / %d' % (held.get('used', 0), held.get('planned', 0)), '', NO_TARGET,
                         lambda o: '%d / %d' % (get(o, 'held_out', 'used') or 0, get(o, 'held_out', 'planned') or 0)))
        rows.append(error_line('held-out, median relative error of J(q) dq', ('held_out', 'median_rel_error'),
                               JACOBIAN_TARGETS['held_out_median']))
        rows.append(error_line('held-out, 90th percentile relative error', ('held_out', 'p90_rel_error')))
        abs_px = num(held.get('median_abs_error_px'))
        rows.append(line('held-out, median absolute error', '—', '—', '%s px' % abs_px, '', NO_TARGET,
                         lambda o: '%s px' % num(get(o, 'held_out', 'median_abs_error_px'))))
    if seq:
        rows.append(error_line('sequential x(k-1) + J dq, median relative error (%d of %d commands)' %
                               (seq.get('used', 0), seq.get('commands', 0)), ('sequential', 'median_rel_error'),
                               JACOBIAN_TARGETS['sequential_median']))
        rows.append(error_line('sequential, 90th percentile relative error', ('sequential', 'p90_rel_error')))
    if fixed:
        rows.append(error_line('fixed point (tool tip) vs the cell\'s J, median relative error',
                               ('fixed_point', 'median_rel_error')))
        rows.append(error_line('fixed point (tool tip), 90th percentile relative error',
                               ('fixed_point', 'p90_rel_error')))
    # Beside the tool tip: the point the tracker keeps to (body_tracking's modal link and mean material point).
    tracked_label = 'tracked point (body_tracking\'s mean material point) vs the cell\'s J'
    if tracked is not None:
        rows.append(error_line(tracked_label + ', median relative error', ('tracked_point', 'median_rel_error'),
                               JACOBIAN_TARGETS['tracked_median']))
        rows.append(error_line('tracked point, 90th percentile relative error', ('tracked_point', 'p90_rel_error'),
                               JACOBIAN_TARGETS['tracked_p90']))
    else:
        for label, key, limit in [(tracked_label + ', median relative error', 'median_rel_error', 'tracked_median'),
                                  ('tracked point, 90th percentile relative error', 'p90_rel_error', 'tracked_p90')]:
            def other(o, k=key):
                tracked_o = get(o, 'tracked_point')
                return pct(tracked_o.get(k)) if isinstance(tracked_o, dict) else 'not measured'
            rows.append(line(label, '—', '≤ %s' % limit_pct(JACOBIAN_TARGETS[limit]), 'not measured', '',
                             'not measured', other))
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


# Reaching and obstacle avoidance (Sec. 4.4): the paper shows one demo each (Figures 9, 10) and gives no rate.
REACH_PHASES = [('reaching', 'reaching', 'Fig. 9'), ('avoidance', 'obstacle avoidance', 'Fig. 10')]
REACH_TARGETS = {'reaching_success_rate': 0.95, 'reaching_path_ratio': 1.2, 'avoidance_success_rate': 0.90,
                 'avoidance_mean_contacts': 1.0}
STRETCH_NOT_MET = 'stretch: not yet'


def reach_goals(block):
    """The goals of a reaching/avoidance block that are objects, the demo first; [] when there are none."""
    goals = get(block, 'goals')
    return [g for g in goals if isinstance(g, dict)] if isinstance(goals, list) else []


def points_px(rows):
    """[[x, y], ...] -> Nx2 float array, NaN where a point is null or malformed (a line breaks there)."""
    out = []
    for row in rows if isinstance(rows, list) else []:
        ok = isinstance(row, list) and len(row) == 2 and all(isinstance(v, (int, float)) for v in row)
        out.append(row if ok else [np.nan, np.nan])
    return np.array(out, dtype=float).reshape(-1, 2)


def reach_rate_text(b):
    if not b.get('trials'):
        return 'no trials'
    return '%s (%d / %d)' % (pct(b.get('success_rate')), b.get('successes') or 0, b['trials'])


def reach_contacts_text(b):
    if not b.get('trials') or b.get('mean_contacts') is None:
        return '—'
    return '%.2f (%d in %d trials)' % (b['mean_contacts'], b.get('contacts') or 0, b['trials'])


def without_contact_text(b):
    if not b.get('trials') or b.get('trials_without_contact') is None:  # none, or a block from before the key
        return '—'
    return '%d / %d' % (b['trials_without_contact'], b['trials'])


def without_contact_fraction(b):
    trials, without = b.get('trials') or 0, b.get('trials_without_contact')
    return None if trials <= 0 or without is None else without / trials


def reach_verdict(value, limit, kind):
    if kind == 'stretch':
        return 'not measured' if value is None else ('met' if value >= limit else STRETCH_NOT_MET)
    return verdict(value, limit, at_least=kind == 'at_least')


def reach_table(m, compares=()):
    """Our trials' rates beside the paper's single demo per phase, with each compare run's."""
    runs = [(ours_label(m), m)] + list(compares)
    rows = ['| reaching and obstacle avoidance (Sec. 4.4) | paper | target | ' +
            ' | '.join(label for label, _ in runs) + ' | target met? |', '|' + '---|' * (4 + len(runs))]
    spec = [
        ('reaching', 'reaching: success rate (trials)', '1/1 (Fig. 9)', '≥ %s' % limit_pct(REACH_TARGETS['reaching_success_rate']),
         reach_rate_text,
         lambda b: b.get('success_rate'), REACH_TARGETS['reaching_success_rate'], 'at_least'),
        ('reaching', 'reaching: mean steps (successful trials)', '—', '—', lambda b: num(b.get('mean_steps')),
         None, None, None),
        ('reaching', 'reaching: mean path ratio, steps / shortest grid path (successful trials)', '—',
         '≤ %g' % REACH_TARGETS['reaching_path_ratio'],
         lambda b: num(b.get('mean_path_ratio'), '%.2f'), lambda b: b.get('mean_path_ratio'),
         REACH_TARGETS['reaching_path_ratio'], 'at_most'),
        ('avoidance', 'avoidance: success rate (trials)', '1/1 (Fig. 10)', '≥ %s' % limit_pct(REACH_TARGETS['avoidance_success_rate']),
         reach_rate_text,
         lambda b: b.get('success_rate'), REACH_TARGETS['avoidance_success_rate'], 'at_least'),
        ('avoidance', 'avoidance: contacts per trial (ground truth)', '—',
         '≤ %g' % REACH_TARGETS['avoidance_mean_contacts'], reach_contacts_text,
         lambda b: b.get('mean_contacts'), REACH_TARGETS['avoidance_mean_contacts'], 'at_most'),
        ('avoidance', 'avoidance: trials without contact', '—', 'stretch: all (0 contacts)', without_contact_text,
         without_contact_fraction, 1.0, 'stretch'),
    ]
    for phase, label, paper, target, text_of, value_of, limit, kind in spec:
        cells = []
        for i, (_, r) in enumerate(runs):
            b = r.get(phase)
            if not isinstance(b, dict):
                cells.append('not measured')
            elif limit is None or i == 0:
                cells.append(text_of(b))
            else:
                value = value_of(b)
                cells.append('not measured' if value is None else
                             '%s (%s)' % (text_of(b), reach_verdict(value, limit, kind)))
        ours = m.get(phase)
        if limit is None:
            met = NO_TARGET
        else:
            met = reach_verdict(value_of(ours) if isinstance(ours, dict) else None, limit, kind)
        rows.append('| %s | %s | %s | %s | %s |' % (label, paper, target, ' | '.join(cells), met))
    return rows


def demo_line(name, figure, b):
    """One sentence on a phase's demo (the paper's figure): did it reach, in how many steps, with how many contacts."""
    d = b.get('demo')
    if not isinstance(d, dict):
        return '- Demo of %s (%s): not measured.' % (name, figure)
    ratio = d.get('path_ratio')
    how = ('reached the target' if d.get('success') else
           '**failed** (%s)' % (d.get('reason') or 'no reason given'))
    shortest = d.get('shortest_steps') or 0
    return '- Demo of %s (%s): %s in %d steps, shortest %s%s; %d contacts; %d blocked (static model took over).' % (
        name, figure, how, d.get('steps') or 0, shortest or 'unknown',
        '' if ratio is None else ' (path ratio %.2f)' % ratio, d.get('contacts') or 0, d.get('blocked') or 0)


def failures_line(name, b):
    failures = b.get('failures') if isinstance(b.get('failures'), dict) else {}
    text = '; '.join('%s: %d' % (reason, count) for reason, count in
                     sorted(failures.items(), key=lambda kv: (-(kv[1] or 0), kv[0])))
    return '- Trials of %s that failed, by reason: %s.' % (name, text or 'none')


def reach_camera_image(figures, phase):
    """(the left camera image the evaluator saved at the phase's demo, None) or (None, why there is none)."""
    name = '%s_camera.png' % phase
    path = os.path.join(figures, name)
    if not os.path.isfile(path):
        return None, 'no %s' % name
    try:
        return plt.imread(path), None
    except (OSError, ValueError, SyntaxError) as e:
        return None, '%s unreadable (%s)' % (name, e)


def reach_figure(m, phase, name, figure, figures):
    """figures/<phase>.png drawn like the paper's Figures 9/10 over the demo's camera image (a blank one the size
    the points imply when it is missing): the demo's body positions green dots joined by a line, its start a square
    and its target a black circled cross; each trial's path a thin line, blue when it reached and red when not,
    and its target a small black x. Returns None when drawn, else why not."""
    b = m.get(phase)
    goals = reach_goals(b)
    if not goals:
        return 'no goals in metrics.json'
    image, why_blank = reach_camera_image(figures, phase)
    demo = goals[0] if goals[0].get('demo', True) else None
    trials = [g for g in goals if g is not demo]
    if image is None:
        pts = np.vstack([points_px(g.get('path_px')) for g in goals] + [points_px([g.get('target_px')]) for g in goals])
        pts = pts[np.isfinite(pts).all(axis=1)]
        if not len(pts):
            return 'no camera image and no finite point to draw'
        w, h = (int(np.ceil(max(1.0, v) * 1.05)) for v in pts.max(axis=0))
        image = np.ones((h, w, 3))
        source = '%s: drawn on a blank %d x %d image' % (why_blank, w, h)
    else:
        h, w = image.shape[:2]
        source = 'over the left camera image of the demo'
    # A textured camera image swallows thin dark marks: a halo keeps the black ones and the demo's path readable.
    halo = [matplotlib.patheffects.withStroke(linewidth=3, foreground='white')]
    fig, ax = plt.subplots(figsize=(8, 8.0 * h / w + 1.0))
    ax.imshow(image, cmap='gray' if image.ndim == 2 else None)
    for g in trials:
        colour = 'tab:blue' if g.get('success') else 'tab:red'
        path = points_px(g.get('path_px'))
        if len(path):
            ax.plot(path[:, 0], path[:, 1], color=colour, linewidth=1.2, alpha=0.6, zorder=2)
        target = points_px([g.get('target_px')])
        ax.plot(target[:, 0], target[:, 1], linestyle='none', marker='x', markersize=4, color='black', zorder=3,
                path_effects=halo)
    if demo is not None:
        path = points_px(demo.get('path_px'))
        if len(path):
            ax.plot(path[:, 0], path[:, 1], color='limegreen', linewidth=1.5, marker='o', markersize=3.5,
                    markeredgecolor='darkgreen', markeredgewidth=0.5, zorder=4,
                    path_effects=[matplotlib.patheffects.withStroke(linewidth=3, foreground='black')])
            ax.plot(path[0, 0], path[0, 1], linestyle='none', marker='s', markersize=9, color='limegreen',
                    markeredgecolor='black', zorder=5)
        target = points_px([demo.get('target_px')])
        ax.plot(target[:, 0], target[:, 1], linestyle='none', marker='o', markersize=13, markerfacecolor='none',
                markeredgecolor='black', markeredgewidth=1.6, zorder=5, path_effects=halo)
        ax.plot(target[:, 0], target[:, 1], linestyle='none', marker='x', markersize=9, color='black',
                markeredgewidth=1.6, zorder=5, path_effects=halo)
    ax.set_xlim(-0.5, w - 0.5)
    ax.set_ylim(h - 0.5, -0.5)
    ax.set_xlabel('u [px]', fontsize=8)
    ax.set_ylabel('v [px]', fontsize=8)
    ax.tick_params(labelsize=7)
    handles = [matplotlib.lines.Line2D([], [], color='limegreen', marker='o', markersize=4,
                                       markeredgecolor='darkgreen', label='demo: body positions'),
               matplotlib.lines.Line2D([], [], linestyle='none', marker='s', markersize=7, color='limegreen',
                                       markeredgecolor='black', label='demo: start'),
               matplotlib.lines.Line2D([], [], linestyle='none', marker='$\\otimes$', markersize=10, color='black',
                                       label='demo: target'),
               matplotlib.lines.Line2D([], [], color='tab:blue', alpha=0.6, label='trial reached'),
               matplotlib.lines.Line2D([], [], color='tab:red', alpha=0.6, label='trial failed'),
               matplotlib.lines.Line2D([], [], linestyle='none', marker='x', markersize=5, color='black',
                                       label='trial target')]
    ax.legend(handles=handles, loc='upper center', bbox_to_anchor=(0.5, -0.09), ncol=3, fontsize=7, frameon=False)
    d = b.get('demo') if isinstance(b.get('demo'), dict) else {}
    title = '%s (paper %s): demo %s; %s' % (
        name[0].upper() + name[1:], figure, 'reached' if d.get('success') else 'failed',
        'trials %s' % reach_rate_text(b) if b.get('trials') else 'no trials')
    if phase == 'avoidance':
        title += ', %s contacts per trial' % num(b.get('mean_contacts'), '%.2f')
    ax.set_title('%s\n(%s)' % (title, source), fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(figures, '%s.png' % phase), dpi=100)
    plt.close(fig)
    return None


def reach_section(m, compares, figures):
    """The reaching and avoidance table, a line per demo, the failures and figures/{reaching,avoidance}.png; [] for
    a run without either block (one from before the planner)."""
    if not any(isinstance(m.get(phase), dict) for phase, _, _ in REACH_PHASES):
        return []
    rows = ['## Reaching and obstacle avoidance (paper §4.4, Figures 9-10)', ''] + reach_table(m, compares) + ['']
    rows.append('The paper shows one demo per phase; ours is that demo (the first goal of the phase) and then the '
                'seeded trials, which the rates are over. Path ratio: the commands a goal took over the fewest grid '
                'steps from its start\'s cell to its target\'s. Contacts: commands whose motion hit an obstacle (the '
                'simulator\'s ground truth).')
    rows.append('')
    for phase, name, figure in REACH_PHASES:
        b = m.get(phase)
        if isinstance(b, dict):
            rows += [demo_line(name, figure, b), failures_line(name, b)]
    rows.append('')
    for phase, name, figure in REACH_PHASES:
        if not isinstance(m.get(phase), dict):
            continue
        why_not = reach_figure(m, phase, name, figure, figures)
        if why_not:
            rows += ['**%s (figures/%s.png)**: not drawn, %s.' % (name[0].upper() + name[1:], phase, why_not), '']
        else:
            rows += ['![%s: demo green, trials blue (reached) and red (failed)](figures/%s.png)' % (name, phase), '']
    return rows


# Speed: the whole run, the frame rate against bare SIFT's with every worker busy, one closed-loop step against
# one bare SIFT, and the perception pipeline's per-frame cost against bare SIFT.
TIMING_TARGETS = {'wall_s': 240.0, 'frame_rate_to_sift_floor': 0.8, 'latency_to_sift_ratio': 1.3,
                  'pipeline_to_sift_ratio': 1.2}


def timing_phase_rows(m, t):
    """The per-phase table, phases in the run's order (older metrics.json: no frames, shown as —)."""
    phases = t.get('phases')
    if not isinstance(phases, dict) or not phases:
        return []
    order = [p for p in m.get('phases', []) if p in phases] + sorted(p for p in phases if p not in m.get('phases', []))
    rows = ['| phase | wall time | commands | frames | frames / s |', '|---|---|---|---|---|']
    for phase in order:
        v = phases[phase] if isinstance(phases[phase], dict) else {}
        rows.append('| %s | %s s | %s | %s | %s |' % (phase, num(v.get('wall_s')), num(v.get('commands'), '%d'),
                                                   num(v.get('frames'), '%d'), num(v.get('frames_per_s'), '%.2f')))
    return rows


def timing_table(m):
    t = m.get('timing')
    if not isinstance(t, dict):
        return []
    cl = get(t, 'closed_loop') or {}
    rows = ['| timing | value |', '|---|---|']
    wall = t.get('wall_s')
    rows.append('| wall time of the run | %s s (target ≤ %g s: %s) |' % (
        num(wall), TIMING_TARGETS['wall_s'], target_met(wall, TIMING_TARGETS['wall_s'])))
    rows.append('| frames (SIFTed, whole run) | %s |' % num(t.get('frames'), '%d'))
    rows.append('| frame rate, frames / wall time | %s frames/s |' % num(t.get('frames_per_s'), '%.2f'))
    rows.append('| SIFT workers, usable cores | %s, %s |' % (num(t.get('workers'), '%d'), num(t.get('cores'), '%d')))
    rows.append('| SIFT floor: min(workers, cores) × 1000 / bare SIFT median | %s frames/s |' %
                num(t.get('sift_floor_frames_per_s'), '%.2f'))
    ratio = t.get('frame_rate_to_sift_floor')
    rows.append('| frame rate / SIFT floor | %s (target ≥ %g: %s) |' % (
        num(ratio, '%.2f'), TIMING_TARGETS['frame_rate_to_sift_floor'],
        target_met_at_least(ratio, TIMING_TARGETS['frame_rate_to_sift_floor'])))
    steps = cl.get('steps')
    rows.append('| closed-loop step (reaching, avoidance: command to next command of a goal), median / p90 | '
                '%s / %s ms over %s steps |' % (num(cl.get('median_ms'), '%.0f'), num(cl.get('p90_ms'), '%.0f'),
                                                num(steps, '%d')))
    rows.append('| bare SIFT in the closed-loop phases, median | %s ms |' % num(cl.get('bare_sift_ms')))
    ratio = cl.get('latency_to_sift_ratio')
    rows.append('| closed-loop step latency / bare SIFT | %s (target ≤ %g: %s) |' % (
        num(ratio, '%.2f'), TIMING_TARGETS['latency_to_sift_ratio'],
        target_met(ratio, TIMING_TARGETS['latency_to_sift_ratio'])))
    rows.append('| feature extraction (SIFT + message), median | %s ms |' % num(t.get('feature_extraction_ms')))
    rows.append('| body detection (match + mean shift + select), median | %s ms |' % num(t.get('body_detection_ms')))
    rows.append('| OpenCV bare SIFT detect+compute, same frames, median | %s ms |' % num(t.get('bare_sift_ms')))
    ratio = t.get('pipeline_to_sift_ratio')
    rows.append('| pipeline / bare SIFT, per frame | %s (target ≤ %g: %s) |' % (
        num(ratio, '%.2f'), TIMING_TARGETS['pipeline_to_sift_ratio'],
        target_met(ratio, TIMING_TARGETS['pipeline_to_sift_ratio'])))
    phase_rows = timing_phase_rows(m, t)
    if phase_rows:
        rows += [''] + phase_rows
    rows += ['', 'A phase\'s frames are those rendered between its first and its last status (its wall time). The '
             'SIFT floor uses the median bare SIFT of all frames: in the open-loop phases both workers SIFT at '
             'once, so it is measured with both cores busy. A closed-loop step runs from one planner command to '
             'the next of the same goal (the ABSOLUTE repositioning before each goal ends a goal).']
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


# Figures drawn from the models a run leaves (results_dir/models/*.yml), beside metrics.json. Each figure function
# returns None when it drew, else why not (a sentence for the report), and never raises on missing or bad input.
MODEL_FORMATS = {'planner.yml': 'vcl_planner_model', 'jacobian.yml': 'vcl_jacobian_grid',
                 'collision_features.yml': 'vcl_collision_features', 'contact_geometry.yml': 'vcl_contact_geometry'}
CONFUSION_FIGURE = 'collision_confusion.png'
VALUE_FIGURE = 'value_function.png'
JACOBIAN_GRID_FIGURE = 'jacobian_grid.png'
COLLISION_FEATURES_FIGURE = 'collision_features_all.png'
CONTACT_GEOMETRY_FIGURE = 'contact_geometry.png'
# The planner's discount: config/experiment.yaml's planner.value_iteration.gamma and the paper's (Sec. 4.4). The run
# does not record it; it changes only the colours of value_function.png, not the steps or the greedy actions.
PLANNER_GAMMA = 0.9
PLANNER_ACTIONS = ['up', 'down', 'left', 'right']  # the planner's order, which is also its tie-break


def load_model(results_dir, name):
    """(models/<name> parsed, None) or (None, why not): missing, no PyYAML, unreadable or not of its format."""
    path = os.path.join(results_dir, 'models', name)
    if not os.path.isfile(path):
        return None, 'no models/%s' % name
    try:
        import yaml
    except ImportError:
        return None, 'models/%s not read: no PyYAML (python3-yaml)' % name
    try:
        with open(path) as f:
            data = yaml.load(f, Loader=getattr(yaml, 'CSafeLoader', yaml.SafeLoader))
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as e:
        return None, 'models/%s unreadable (%s)' % (name, str(e).splitlines()[0] if str(e) else type(e).__name__)
    if not isinstance(data, dict) or data.get('format') != MODEL_FORMATS[name]:
        return None, 'models/%s is not a %s file' % (name, MODEL_FORMATS[name])
    return data, None


def finite_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v)


def confusion_panels(m):
    """[(title, tp, fn, fp, tn)]: the paper's Table 1, then each place that metrics.json has (default recogniser)."""
    p = PAPER['collision_detection']
    panels = [('paper, Table 1\n(real images, one place)', p['tp'], p['fn'], p['fp'], p['tn'])]
    for key, place in [('collision_detection', 'place A, where collision was learned'),
                       ('collision_detection_moved', 'place B, 0.2 m away (never seen)')]:
        c = m.get(key)
        if not isinstance(c, dict) or not all(isinstance(c.get(k), int) and c[k] >= 0 for k in ('tp', 'fn', 'fp', 'tn')):
            continue
        panels.append(('ours, %s\n%s recogniser' % (place, c.get('recognizer') or '?'),
                       c['tp'], c['fn'], c['fp'], c['tn']))
    return panels


def collision_confusion_figure(m, path):
    """figures/collision_confusion.png: Table 1's confusion matrix (recognised as x truth), the paper's beside ours
    at each obstacle place; each column (the truth) coloured by its fraction."""
    panels = confusion_panels(m)
    if len(panels) < 2:
        return 'not drawn: no `collision_detection` or `collision_detection_moved` counts in metrics.json'
    fig, axes = plt.subplots(1, len(panels), figsize=(3.6 * len(panels), 3.9), squeeze=False)
    for ax, (title, tp, fn, fp, tn) in zip(axes[0], panels):
        counts = np.array([[tp, fp], [fn, tn]], dtype=float)
        columns = counts.sum(axis=0)
        frac = np.divide(counts, columns, out=np.full_like(counts, np.nan), where=columns > 0)
        ax.imshow(np.nan_to_num(frac, nan=0.0), cmap='Blues', vmin=0, vmax=1)
        for r in range(2):
            for c in range(2):
                text = '%d / %d\n%s' % (counts[r, c], columns[c], '—' if np.isnan(frac[r, c]) else
                                        '%.1f %%' % (100 * frac[r, c]))
                ax.text(c, r, text, ha='center', va='center', fontsize=10,
                        color='white' if np.nan_to_num(frac[r, c]) > 0.6 else 'black')
        ax.set_xticks([0, 1], ['collision', 'no collision'])
        ax.set_yticks([0, 1], ['collision', 'no\ncollision'])
        ax.set_xlabel('truth (arm within contact distance)', fontsize=8)
        ax.set_ylabel('recognised as', fontsize=8)
        ax.tick_params(labelsize=8, length=0)
        tpr = tp / (tp + fn) if tp + fn else None
        fpr = fp / (fp + tn) if fp + tn else None
        ax.set_title('%s\nrecognised %s, false alarms %s' % (title, pct(tpr), pct(fpr)), fontsize=8)
    fig.suptitle('Collision detection (paper Table 1): recognised as (rows) against the truth (columns); '
                 'targets: recognised ≥ %s, false alarms ≤ %s' % (pct(COLLISION_TARGETS['tpr']),
                                                                  pct(COLLISION_TARGETS['fpr'])), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return None


def planner_grid(model):
    """(x_min, x_max, y_min, y_max, m1, m2) of a planner model, None when malformed."""
    g = model.get('grid') if isinstance(model, dict) else None
    if not isinstance(g, dict):
        return None
    x_min, x_max, y_min, y_max, m1, m2 = (g.get(k) for k in ('x_min', 'x_max', 'y_min', 'y_max', 'm1', 'm2'))
    if not all(finite_number(v) for v in (x_min, x_max, y_min, y_max)) or not (x_min < x_max and y_min < y_max):
        return None
    if not (isinstance(m1, int) and isinstance(m2, int) and 2 <= m1 <= 1024 and 2 <= m2 <= 1024):
        return None
    return float(x_min), float(x_max), float(y_min), float(y_max), m1, m2


def planner_neighbour(m1, m2, cell, action):
    """GridPlanner's neighbour(): cell i + m1 j, up is -y (the image's v), None at the border."""
    i, j = cell % m1, cell // m1
    di, dj = {'up': (0, -1), 'down': (0, 1), 'left': (-1, 0), 'right': (1, 0)}[action]
    if not (0 <= i + di < m1 and 0 <= j + dj < m2):
        return None
    return (i + di) + m1 * (j + dj)


def planner_steps(m1, m2, target, blocked):
    """The fewest steps from each cell to `target` over the transitions not in `blocked` (a set of (cell, action)),
    -1 where none leads there, and the greedy action of each cell (None at the target and where unreachable): what
    GridPlanner::solve() and greedy() give, V(s) = -(1 - gamma^d) / (1 - gamma)."""
    n = m1 * m2
    steps = np.full(n, -1, dtype=int)
    steps[target] = 0
    queue = [target]
    for to in queue:  # breadth-first back from the target
        for action in PLANNER_ACTIONS:
            # The cell from which `action` leads to `to`: the opposite neighbour of `to`.
            opposite = {'up': 'down', 'down': 'up', 'left': 'right', 'right': 'left'}[action]
            frm = planner_neighbour(m1, m2, to, opposite)
            if frm is None or steps[frm] >= 0 or (frm, action) in blocked:
                continue
            steps[frm] = steps[to] + 1
            queue.append(frm)
    greedy = [None] * n
    for c in range(n):
        if c == target or steps[c] < 0:
            continue
        best = None
        for action in PLANNER_ACTIONS:
            to = planner_neighbour(m1, m2, c, action)
            if to is None or (c, action) in blocked or steps[to] < 0:
                continue
            if best is None or steps[to] < steps[best[1]]:
                best = (action, to)
        greedy[c] = best[0] if best else None
    return steps, greedy


def planner_blocked(model, n):
    """{(cell, action)} of a planner model's blocked transitions and how many entries were malformed."""
    out, bad = set(), 0
    for b in model.get('blocked') or []:
        if isinstance(b, dict) and isinstance(b.get('cell'), int) and 0 <= b['cell'] < n and \
                b.get('action') in PLANNER_ACTIONS:
            out.add((b['cell'], b['action']))
        else:
            bad += 1
    return out, bad


def faded(image):
    """A camera image as a light grey background, so that colours drawn over it read."""
    img = np.asarray(image, dtype=float)
    if img.dtype.kind in 'ui' or img.max() > 1.0:
        img = img / 255.0
    grey = img if img.ndim == 2 else img[..., :3].mean(axis=2)
    return 0.45 + 0.5 * grey


def box_mean(mask, k):
    """The mean of `mask` over the (2k + 1)^2 window around each pixel (zero outside the image)."""
    c = np.pad(np.cumsum(np.cumsum(np.pad(mask.astype(float), k), axis=0), axis=1), ((1, 0), (1, 0)))
    n = 2 * k + 1
    return (c[n:, n:] - c[:-n, n:] - c[n:, :-n] + c[:-n, :-n]) / (n * n)


def obstacle_mask(figures):
    """(mask, None) of the pixels where the avoidance demo's camera image differs from the reaching demo's, or (None,
    why not). Both demos start at the same posture towards the same target, so what differs is the obstacle at
    place B (pixel noise, sparse, is smoothed away)."""
    images = []
    for phase in ('reaching', 'avoidance'):
        image, why = reach_camera_image(figures, phase)
        if image is None:
            return None, why
        img = np.asarray(image, dtype=float)
        images.append((img / 255.0 if img.max() > 1.0 else img)[..., :3] if img.ndim == 3 else img[..., None])
    a, b = images
    if a.shape != b.shape:
        return None, 'the two demo images differ in size'
    mask = box_mean(np.abs(a - b).max(axis=2) > 0.1, 4) > 0.5
    if not mask.any():
        return None, 'the two demo images do not differ'
    if mask.mean() > 0.25:
        return None, 'the two demo images differ too widely (the demos did not start alike)'
    return mask, None


def value_function_figure(m, results_dir, figures, path):
    """figures/value_function.png: the planner's value function on its image grid, towards each phase's demo target:
    reaching without blocked transitions (the free model, Eq. 5), avoidance with those models/planner.yml holds (the
    static model, Eq. 6), each over its demo's camera image, with the greedy action of each cell and the demo path."""
    model, why = load_model(results_dir, 'planner.yml')
    if model is None:
        return 'not drawn: %s' % why
    grid = planner_grid(model)
    if grid is None:
        return 'not drawn: models/planner.yml has no valid grid'
    x_min, x_max, y_min, y_max, m1, m2 = grid
    n = m1 * m2
    blocked, bad = planner_blocked(model, n)
    w, h = (x_max - x_min) / m1, (y_max - y_min) / m2
    panels = []
    for phase, name, figure in REACH_PHASES:
        goals = reach_goals(m.get(phase))
        demo = goals[0] if goals and goals[0].get('demo', True) else None
        target = points_px([demo.get('target_px')]) if demo else np.full((1, 2), np.nan)
        if not np.isfinite(target).all():
            continue
        tx, ty = target[0]
        if not (x_min <= tx <= x_max and y_min <= ty <= y_max):
            continue
        cell = min(m1 - 1, int((tx - x_min) / w)) + m1 * min(m2 - 1, int((ty - y_min) / h))
        panels.append((phase, name, figure, demo, target[0], cell, blocked if phase == 'avoidance' else set()))
    if not panels:
        return 'not drawn: no demo target inside the planner\'s grid in metrics.json (no reaching or avoidance goals)'
    floor = -1.0 / (1.0 - PLANNER_GAMMA)
    x_lim = (x_min - 0.25 * w, x_max + 0.25 * w)
    y_lim = (y_max + 0.25 * h, y_min - 0.25 * h)
    panel_w = 6.4
    fig, axes = plt.subplots(1, len(panels), figsize=(panel_w * len(panels) + 1.4,
                                                     panel_w * (y_lim[0] - y_lim[1]) / (x_lim[1] - x_lim[0]) + 1.5),
                             squeeze=False)
    image_mesh = None
    obstacle, why_no_obstacle = obstacle_mask(figures)
    for ax, (phase, name, figure, demo, target, goal, blocks) in zip(axes[0], panels):
        image, why_blank = reach_camera_image(figures, phase)
        if image is not None:
            ax.imshow(faded(image), cmap='gray', vmin=0, vmax=1)
            source = 'over the demo\'s camera image'
        else:
            source = '%s: no image under it' % why_blank
        steps, greedy = planner_steps(m1, m2, goal, blocks)
        value = np.where(steps >= 0, -(1 - PLANNER_GAMMA ** np.maximum(steps, 0)) / (1 - PLANNER_GAMMA), floor)
        xs, ys = np.linspace(x_min, x_max, m1 + 1), np.linspace(y_min, y_max, m2 + 1)
        image_mesh = ax.pcolormesh(xs, ys, value.reshape(m2, m1), cmap='viridis', vmin=floor, vmax=0, alpha=0.55,
                                   edgecolors='white', linewidth=0.4, zorder=1)
        for c in range(n):
            cx, cy = x_min + (c % m1 + 0.5) * w, y_min + (c // m1 + 0.5) * h
            label = '%d' % steps[c] if steps[c] >= 0 else '∞'
            ax.text(cx - 0.3 * w, cy - 0.28 * h, label, fontsize=6, ha='left', va='top', color='black', zorder=3)
            if greedy[c]:
                dx, dy = {'up': (0, -1), 'down': (0, 1), 'left': (-1, 0), 'right': (1, 0)}[greedy[c]]
                ax.annotate('', xy=(cx + 0.32 * w * dx, cy + 0.32 * h * dy), xytext=(cx - 0.12 * w * dx, cy - 0.12 * h * dy),
                            arrowprops=dict(arrowstyle='-|>', color='white', lw=1.0, mutation_scale=7), zorder=3)
        for c, action in sorted(blocks):  # a red bar inside the cell the blocked move leaves, along the edge it crosses
            cx, cy = x_min + (c % m1 + 0.5) * w, y_min + (c // m1 + 0.5) * h
            dx, dy = {'up': (0, -1), 'down': (0, 1), 'left': (-1, 0), 'right': (1, 0)}[action]
            ex, ey = cx + 0.4 * w * dx, cy + 0.4 * h * dy
            if dx:
                ax.plot([ex, ex], [cy - 0.42 * h, cy + 0.42 * h], color='red', lw=3, solid_capstyle='butt', zorder=4)
            else:
                ax.plot([cx - 0.42 * w, cx + 0.42 * w], [ey, ey], color='red', lw=3, solid_capstyle='butt', zorder=4)
        if phase == 'avoidance' and image is not None:
            if obstacle is not None:
                ax.contour(obstacle.astype(float), levels=[0.5], colors='orangered', linewidths=2.0,
                           linestyles='--', zorder=4)
                source += '; obstacle at place B orange'
            else:
                source += '; obstacle not shown: %s' % why_no_obstacle
        path_pts = points_px(demo.get('path_px'))
        if len(path_pts):
            ax.plot(path_pts[:, 0], path_pts[:, 1], color='limegreen', lw=1.5, marker='o', markersize=3,
                    markeredgecolor='darkgreen', zorder=5,
                    path_effects=[matplotlib.patheffects.withStroke(linewidth=3, foreground='black')])
        ax.plot(target[0], target[1], marker='o', markersize=12, markerfacecolor='none', markeredgecolor='black',
                markeredgewidth=1.6, linestyle='none', zorder=6)
        ax.plot(target[0], target[1], marker='x', markersize=8, color='black', markeredgewidth=1.6, linestyle='none',
                zorder=6)
        ax.set_xlim(*x_lim)
        ax.set_ylim(*y_lim)
        ax.set_aspect('equal')
        ax.set_xlabel('u [px]', fontsize=8)
        ax.set_ylabel('v [px]', fontsize=8)
        ax.tick_params(labelsize=7)
        unreachable = int((steps < 0).sum())
        ax.set_title('%s (paper %s): %s, %d cells cut off\n(%s)' % (
            name[0].upper() + name[1:], figure,
            'no blocked transition (free model)' if phase != 'avoidance' else
            '%d blocked transitions (planner.yml, end of run)' % len(blocks), unreachable, source), fontsize=8)
    fig.subplots_adjust(left=0.05, right=0.9, bottom=0.1, top=0.86, wspace=0.12)
    cax = fig.add_axes([0.915, 0.2, 0.012, 0.6])
    fig.colorbar(image_mesh, cax=cax, label='V(s), γ = %g (%g: the target cannot be reached)' % (PLANNER_GAMMA, floor))
    handles = [matplotlib.lines.Line2D([], [], color='red', lw=3, label='blocked transition (inside the cell it leaves)'),
               matplotlib.lines.Line2D([], [], color='white', marker='>', markeredgecolor='grey', lw=1,
                                       label='greedy action'),
               matplotlib.lines.Line2D([], [], color='limegreen', marker='o', markersize=4, markeredgecolor='darkgreen',
                                       label='demo: body positions'),
               matplotlib.lines.Line2D([], [], linestyle='none', marker='$\\otimes$', markersize=10, color='black',
                                       label='demo target'),
               matplotlib.lines.Line2D([], [], linestyle='none', marker='$3$', markersize=6, color='black',
                                       label='steps to the target'),
               matplotlib.lines.Line2D([], [], color='orangered', lw=2, linestyle='--',
                                       label='obstacle (avoidance image minus reaching image)')]
    fig.legend(handles=handles, loc='lower center', ncol=6, fontsize=7, frameon=False)
    fig.suptitle('The planner\'s value function on its %d x %d image grid towards the demo target (paper Sec. 3.4, '
                 'Eq. 7-8)%s' % (m1, m2, '; %d malformed blocked entries skipped' % bad if bad else ''), fontsize=10)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return None


def jacobian_cells(model):
    """(spec (n1, n2, q_min, q_max), {(i, j): cell dict with a finite 2x2 J array}) of a Jacobian grid, None when
    its spec is malformed."""
    spec = model.get('spec')
    if not isinstance(spec, dict):
        return None
    n1, n2, q_min, q_max = spec.get('n1'), spec.get('n2'), spec.get('q_min'), spec.get('q_max')
    if not (isinstance(n1, int) and isinstance(n2, int) and n1 >= 2 and n2 >= 2):
        return None
    if not all(isinstance(q, list) and len(q) == 2 and all(finite_number(v) for v in q) for q in (q_min, q_max)):
        return None
    if not (q_min[0] < q_max[0] and q_min[1] < q_max[1]):
        return None
    cells = {}
    for c in model.get('cells') or []:
        if not isinstance(c, dict) or not isinstance(c.get('i'), int) or not isinstance(c.get('j'), int):
            continue
        J = c.get('J')
        ok = c.get('valid') and isinstance(J, list) and len(J) == 4 and all(finite_number(v) for v in J)
        cells[(c['i'], c['j'])] = dict(c, J=np.array(J, dtype=float).reshape(2, 2) if ok else None)
    return (n1, n2, np.array(q_min, dtype=float), np.array(q_max, dtype=float)), cells


def jacobian_grid_figure(results_dir, path):
    """figures/jacobian_grid.png: the learned J's two columns at each node of joint space, as the image motion one
    radian of each joint gives (drawn as on the camera image: v down), over the cell's own fit residual [px]."""
    model, why = load_model(results_dir, 'jacobian.yml')
    if model is None:
        return 'not drawn: %s' % why
    parsed = jacobian_cells(model)
    if parsed is None:
        return 'not drawn: models/jacobian.yml has no valid spec'
    (n1, n2, q_min, q_max), cells = parsed
    step = (q_max - q_min) / np.array([n1 - 1, n2 - 1])
    valid = {k: c for k, c in cells.items() if c['J'] is not None and 0 <= k[0] < n1 and 0 <= k[1] < n2}
    if not valid:
        return 'not drawn: models/jacobian.yml has no valid cell'
    residual = np.full((n2, n1), np.nan)
    for (i, j), c in valid.items():
        if finite_number(c.get('residual_rms_px')):
            residual[j, i] = c['residual_rms_px']
    fig, ax = plt.subplots(figsize=(8.6, 7.4))
    q1_edges = q_min[0] + (np.arange(n1 + 1) - 0.5) * step[0]
    q2_edges = q_min[1] + (np.arange(n2 + 1) - 0.5) * step[1]
    mesh = ax.pcolormesh(q1_edges, q2_edges, np.ma.masked_invalid(residual), cmap='Greys', vmin=0,
                         vmax=max(1.0, np.nanmax(residual) if np.isfinite(residual).any() else 1.0), alpha=0.6,
                         edgecolors='white', linewidth=0.5)
    keys = sorted(valid)
    q = np.array([q_min + np.array(k) * step for k in keys])
    J = np.array([valid[k]['J'] for k in keys])
    longest = max(np.linalg.norm(J[:, :, 0], axis=1).max(), np.linalg.norm(J[:, :, 1], axis=1).max())
    scale = longest / 0.36  # the longest column 0.36 in long, about half a cell
    # angles='uv': the arrows point in the image plane's directions whatever the axes' aspect; -v so that down on
    # the camera image is down here.
    for col, colour, label in [(0, 'tab:red', '∂x/∂q1 (joint 1)'), (1, 'tab:blue', '∂x/∂q2 (joint 2)')]:
        quiver = ax.quiver(q[:, 0], q[:, 1], J[:, 0, col], -J[:, 1, col], color=colour, angles='uv',
                           scale_units='inches', scale=scale, width=0.004, label=label, zorder=3)
    key = float('%.1g' % (longest / 2))
    ax.quiverkey(quiver, 0.8, -0.095, key, 'scale: %g px/rad' % key, labelpos='E', coordinates='axes',
                 color='black', fontproperties={'size': 8})
    invalid = [(i, j) for i in range(n1) for j in range(n2) if (i, j) not in valid]
    if invalid:
        iq = np.array([q_min + np.array(k) * step for k in invalid])
        ax.plot(iq[:, 0], iq[:, 1], linestyle='none', marker='x', color='black', markersize=7,
                label='cell without a valid J (%d)' % len(invalid), zorder=4)
    ax.set_xlim(q1_edges[0], q1_edges[-1])
    ax.set_ylim(q2_edges[0], q2_edges[-1])
    ax.set_xlabel('q1 [rad]')
    ax.set_ylabel('q2 [rad]')
    updates = sum(c.get('online_updates') or 0 for c in cells.values() if isinstance(c.get('online_updates'), int))
    samples = [c['samples'] for c in valid.values() if isinstance(c.get('samples'), int)]
    ax.set_title('Learned image Jacobian J(q) (paper Sec. 3.2, Eq. 4): at each node the body\'s image motion per '
                 'radian\nof each joint, drawn as on the camera image (v down); %d / %d cells valid, %s samples a '
                 'cell, %d online updates' % (
                     len(valid), n1 * n2, '%d-%d' % (min(samples), max(samples)) if samples else '?', updates),
                 fontsize=9)
    fig.colorbar(mesh, ax=ax, fraction=0.04, pad=0.02, label='residual of the cell\'s least-squares fit, RMS [px]')
    ax.legend(loc='upper left', bbox_to_anchor=(0.0, -0.07), ncol=3, fontsize=8, frameon=False)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return None


def obstacle_free_background(figures, points):
    """(image, where it comes from) to draw learnt features over: the reaching demo's camera image faded (no obstacle
    in it: the learning place's box is in no saved image), else a blank one just larger than the points [px]."""
    image, why_blank = reach_camera_image(figures, 'reaching')
    if image is None:
        w, h = (int(np.ceil(max(1.0, v) * 1.05)) for v in points.max(axis=0))
        return np.ones((h, w)), '%s: a blank image' % why_blank
    return faded(image), 'over the reaching demo\'s camera image, which has no obstacle'


def collision_features_figure(results_dir, figures, path):
    """figures/collision_features_all.png: every feature models/collision_features.yml holds (paper Fig. 8(b)), a
    red circle of its SIFT size, and the body position it was memorised at, over the reaching demo's camera image
    (no obstacle in it: the learning place's box is in no saved image)."""
    model, why = load_model(results_dir, 'collision_features.yml')
    if model is None:
        return 'not drawn: %s (the learner memorised no feature, or the run predates the file)' % why
    entries = [e for e in model.get('entries') or [] if isinstance(e, dict) and finite_number(e.get('x')) and
               finite_number(e.get('y'))]
    if not entries:
        return 'not drawn: models/collision_features.yml holds no feature'
    xy = np.array([[e['x'], e['y']] for e in entries], dtype=float)
    size = np.array([e['size'] if finite_number(e.get('size')) else 2.0 for e in entries], dtype=float)
    body = points_px([e.get('body') for e in entries])
    body = body[np.isfinite(body).all(axis=1)]
    background, source = obstacle_free_background(figures, np.vstack([xy, body]))
    h, w = background.shape[:2]
    fig, ax = plt.subplots(figsize=(8, 8.0 * h / w + 1.0))
    ax.imshow(background, cmap='gray', vmin=0, vmax=1)
    # Radius half the SIFT size (as the debug images draw them), at least 2 px to stay visible.
    ax.add_collection(matplotlib.collections.PatchCollection(
        [matplotlib.patches.Circle(p, max(2.0, r / 2)) for p, r in zip(xy, size)], facecolors='none',
        edgecolors='red', linewidths=0.7, alpha=0.8, zorder=2))
    if len(body):
        ax.scatter(body[:, 0], body[:, 1], s=6, color='limegreen', edgecolors='darkgreen', linewidths=0.3, zorder=3)
    ax.set_xlim(-0.5, w - 0.5)
    ax.set_ylim(h - 0.5, -0.5)
    ax.set_xlabel('u [px]', fontsize=8)
    ax.set_ylabel('v [px]', fontsize=8)
    ax.tick_params(labelsize=7)
    handles = [matplotlib.lines.Line2D([], [], linestyle='none', marker='o', markerfacecolor='none',
                                       markeredgecolor='red', label='collision-relevant feature (circle: SIFT size)'),
               matplotlib.lines.Line2D([], [], linestyle='none', marker='o', markersize=4, color='limegreen',
                                       markeredgecolor='darkgreen', label='body position when it was memorised')]
    ax.legend(handles=handles, loc='upper center', bbox_to_anchor=(0.5, -0.09), ncol=2, fontsize=7, frameon=False)
    ax.set_title('All acquired collision-relevant features (paper Fig. 8(b)): %d in models/collision_features.yml\n'
                 '(%s)' % (len(entries), source), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return None


def contact_geometry_figure(results_dir, figures, path):
    """figures/contact_geometry.png: what the geometric recogniser learnt (models/contact_geometry.yml): the obstacle's
    features where they were seen, coloured by their height above the table, and the contact locus (the body point at
    every blocked posture), projected with the intrinsics the features' own pixels and 3-D points give."""
    model, why = load_model(results_dir, 'contact_geometry.yml')
    if model is None:
        return 'not drawn: %s (no learning session with a contact, or the run predates the file)' % why
    feats = [f for f in model.get('obstacle') or [] if isinstance(f, dict) and len(f.get('p') or []) == 3]
    locus = np.array([e['p'] for e in model.get('locus') or [] if isinstance(e, dict) and len(e.get('p') or []) == 3],
                     dtype=float).reshape(-1, 3)
    if len(feats) < 2 or not len(locus):
        return 'not drawn: models/contact_geometry.yml holds %d obstacle feature(s) and %d contact posture(s)' % (
            len(feats), len(locus))
    p = np.array([f['p'] for f in feats], dtype=float)
    uv = np.array([[f['u'], f['v']] for f in feats], dtype=float)
    # u = fx X / Z + cx (and v alike): a line fit per axis over the features, so no camera_info is needed.
    proj = []
    for axis in (0, 1):
        fit = np.polyfit(p[:, axis] / p[:, 2], uv[:, axis], 1)
        proj.append(np.polyval(fit, locus[:, axis] / locus[:, 2]))
    locus_uv = np.stack(proj, axis=1)
    table = model.get('table') or {}
    normal, offset = np.array(table.get('normal') or [0, 0, -1], dtype=float), float(table.get('offset') or 0.0)
    height = (p @ normal + offset) * 100.0
    background, source = obstacle_free_background(figures, np.vstack([uv, locus_uv]))
    h, w = background.shape[:2]
    fig, ax = plt.subplots(figsize=(8, 8.0 * h / w + 1.0))
    ax.imshow(background, cmap='gray', vmin=0, vmax=1)
    # At least a centimetre of colour range: a box's top is one height, and float noise is no information.
    low, high = float(np.min(height)), float(np.max(height))
    if high - low < 1.0:
        low, high = (low + high) / 2 - 0.5, (low + high) / 2 + 0.5
    sc = ax.scatter(uv[:, 0], uv[:, 1], c=height, cmap='viridis', vmin=low, vmax=high, s=30, marker='s',
                    edgecolors='black', linewidths=0.4, zorder=2)
    ax.scatter(locus_uv[:, 0], locus_uv[:, 1], s=10, color='red', edgecolors='darkred', linewidths=0.3, zorder=3)
    bar = fig.colorbar(sc, ax=ax, fraction=0.04, pad=0.02)
    bar.ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter('%.1f'))
    bar.set_label('obstacle feature height above the table [cm]', fontsize=8)
    ax.set_xlim(-0.5, w - 0.5)
    ax.set_ylim(h - 0.5, -0.5)
    ax.set_xlabel('u [px]', fontsize=8)
    ax.set_ylabel('v [px]', fontsize=8)
    ax.tick_params(labelsize=7)
    handles = [matplotlib.lines.Line2D([], [], linestyle='none', marker='s', color='gold', markeredgecolor='black',
                                       label='obstacle feature (colour: height)'),
               matplotlib.lines.Line2D([], [], linestyle='none', marker='o', markersize=4, color='red',
                                       markeredgecolor='darkred', label='body point at a blocked posture (the locus)')]
    ax.legend(handles=handles, loc='upper center', bbox_to_anchor=(0.5, -0.09), ncol=2, fontsize=7, frameon=False)
    ax.set_title('What the geometric recogniser learnt: %d obstacle features, %d contact postures, %s frames\n(%s)' % (
        len(feats), len(locus), model.get('learning_frames', '?'), source), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return None


def safely(draw, *args):
    """draw(*args), a figure function: None when drawn, else why not; an unforeseen error in its input becomes the
    reason instead of costing the whole report."""
    try:
        return draw(*args)
    except Exception as e:  # noqa: BLE001 - a picture never ends the report
        plt.close('all')
        return 'not drawn: %s (%s)' % (type(e).__name__, e)


def remove_stale(figures, name):
    """Removes figures/<name> left by an earlier report of this results dir, when this one does not draw it."""
    try:
        os.remove(os.path.join(figures, name))
    except OSError:
        pass


def figure_lines(why_not, name, alt, caption, figures):
    """The markdown of one figure: the image and its one-line caption, or why it was not drawn (and no stale copy)."""
    if why_not:
        remove_stale(figures, name)
        return ['**figures/%s**: %s.' % (name, why_not)]
    return ['![%s](figures/%s)' % (alt, name), '', '*%s*' % caption]


def jacobian_figure_lines(m, results_dir, figures):
    """Under the Jacobian table: figures/jacobian_error.png (from metrics.json) and figures/jacobian_grid.png (from
    models/jacobian.yml), or why each is missing."""
    lines = []
    if jacobian_figure(m, os.path.join(figures, 'jacobian_error.png')):
        lines += ['![Jacobian error over the grid](figures/jacobian_error.png)', '',
                  '*Relative error of each cell\'s learned J against the true Jacobian (no paper figure; Sec. 4.2).*']
    else:
        remove_stale(figures, 'jacobian_error.png')
        lines += ['**figures/jacobian_error.png**: not drawn: no `jacobian.cell_rel_error` in metrics.json.']
    lines.append('')
    lines += figure_lines(
        safely(jacobian_grid_figure, results_dir, os.path.join(figures, JACOBIAN_GRID_FIGURE)), JACOBIAN_GRID_FIGURE,
        'the learned image Jacobian over joint space',
        'The learned J(q) (no paper figure; Sec. 3.2, Eq. 4): at each grid node the image motion of the body for one '
        'radian of joint 1 (red) and joint 2 (blue), drawn as on the camera image, over the residual of the cell\'s '
        'fit in px.', figures)
    return lines


def collision_figure_lines(m, results_dir, figures):
    """After the Table 1 tables: figures/collision_confusion.png, figures/collision_features_all.png and
    figures/contact_geometry.png."""
    why_not = safely(collision_confusion_figure, m, os.path.join(figures, CONFUSION_FIGURE))
    lines = figure_lines(why_not, CONFUSION_FIGURE, 'collision detection confusion matrices',
                         'Confusion matrices of collision detection (paper Table 1): the paper\'s beside ours at '
                         'the learning place A and the moved place B, default recogniser, each column coloured by '
                         'its share of the truth.', figures)
    why_not = safely(collision_features_figure, results_dir, figures, os.path.join(figures, COLLISION_FEATURES_FIGURE))
    lines += [''] + figure_lines(why_not, COLLISION_FEATURES_FIGURE, 'all acquired collision-relevant features',
                                 'All acquired collision-relevant features (paper Fig. 8(b)), red circles of their '
                                 'SIFT size, and the body positions they were memorised at, green.', figures)
    why_not = safely(contact_geometry_figure, results_dir, figures, os.path.join(figures, CONTACT_GEOMETRY_FIGURE))
    lines += [''] + figure_lines(why_not, CONTACT_GEOMETRY_FIGURE, 'the contact geometry',
                                 'What the geometric recogniser learnt at A: the obstacle\'s features (squares, by '
                                 'height above the table) and the body point at every blocked posture (red).', figures)
    return lines + ['']


def value_function_lines(m, results_dir, figures):
    """After the reaching and avoidance figures: figures/value_function.png, or why not."""
    return figure_lines(safely(value_function_figure, m, results_dir, figures, os.path.join(figures, VALUE_FIGURE)),
                        VALUE_FIGURE, 'the planner\'s value function with its blocked transitions',
                        'The planner\'s value function towards each demo\'s target (no paper figure; Sec. 3.4, Eq. '
                        '7-8, the plan behind Fig. 9 and 10): steps to go in each cell, its greedy action white, the '
                        'blocked transitions red, over the demo\'s camera image, the obstacle at place B dashed '
                        'orange.', figures) + ['']


MATCHING_FIGURE = 'sift_matching.png'
MATCHING_LINES = 150  # match lines drawn at most: more hide the images


def matching_figure(before, after, kp_before, kp_after, pairs, members, path):
    """figures/sift_matching.png, the paper's Fig. 2: the frames before and after one probe side by side, a line
    for each accepted SIFT match (yellow where the after keypoint joined the body cluster, cyan elsewhere)."""
    h, w = before.shape[:2]
    both = np.concatenate([before, after], axis=1)
    fig, ax = plt.subplots(figsize=(12, 12 * h / (2 * w) + 0.6))
    ax.imshow(both)
    members = set(members)
    body = [p for p in pairs if p[1] in members][:MATCHING_LINES]
    rest = [p for p in pairs if p[1] not in members]
    rest = rest[::max(1, len(rest) // MATCHING_LINES)]  # the static background: a sample says enough
    for (i, j), colour, width in [(p, 'cyan', 0.5) for p in rest] + [(p, 'yellow', 1.2) for p in body]:
        (x0, y0), (x1, y1) = kp_before[i], kp_after[j]
        ax.plot([x0, x1 + w], [y0, y1], '-', lw=width, color=colour, alpha=0.85)
    ax.set_xlim(0, 2 * w)
    ax.set_ylim(h, 0)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title('SIFT matches before (left) and after (right) one probe: %d accepted, %d of them on the body '
                 'cluster (yellow, all drawn); %d of the others drawn (cyan)' % (len(pairs), len(body), len(rest)),
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# The Figures list at the end of the report: each file, what in the paper it stands for.
PAPER_COUNTERPART = [
    (MATCHING_FIGURE, 'Fig. 2, SIFT matching between the frames before and after a command'),
    ('body_detection_*.png', 'Fig. 1, 2 and 7, in part: one after-frame with its SIFT keypoints (blue matched, red '
                             'unmatched) and the body cluster; not Fig. 2\'s before/after pair with its matches'),
    (TRACKING_FIGURE, 'none (diagnostic; Sec. 5 notes the paper\'s body point wanders over the arm)'),
    ('paper_vs_ours.png', 'Sec. 4.2 body extraction rates and Table 2'),
    ('jacobian_error.png', 'none (Sec. 4.2 gives no figure of the Jacobian grid; ours against the true Jacobian)'),
    (JACOBIAN_GRID_FIGURE, 'none (Sec. 3.2, Eq. 4: the learned grid itself)'),
    (CONFUSION_FIGURE, 'Table 1'),
    ('collision_features_*.png', 'Fig. 4 (features that emerged at a collision, live from the learner)'),
    (COLLISION_FEATURES_FIGURE, 'Fig. 8(b), all acquired collision-relevant features'),
    (CONTACT_GEOMETRY_FIGURE, 'none (ours: the geometric recogniser\'s obstacle and contact locus)'),
    (VALUE_FIGURE, 'none (Sec. 3.4, Eq. 7-8; shows why Fig. 10 detours)'),
    ('reaching.png', 'Fig. 9'),
    ('avoidance.png', 'Fig. 10'),
    ('reaching_camera.png, avoidance_camera.png', 'the camera images under Fig. 9 and 10'),
]


def figures_list(figures, report_lines):
    """The report's Figures list: each figure this report shows (the camera images: each in figures/), its paper
    counterpart; the absent ones said."""
    import fnmatch
    import re
    shown = set(re.findall(r'\]\(figures/([^)]+)\)', '\n'.join(report_lines)))
    lines = ['## Figures', '']
    for pattern, counterpart in PAPER_COUNTERPART:
        names = set()
        for p in pattern.split(', '):
            if p.endswith('_camera.png'):  # the evaluator's, drawn on, not shown
                names.update(os.path.basename(f) for f in glob.glob(os.path.join(figures, p)))
            else:
                names.update(fnmatch.filter(shown, p))
        names = sorted(names)
        present = ', '.join('figures/%s' % n for n in names) if names else '%s: not in this run' % pattern
        lines.append('- %s: %s.' % (present, counterpart))
    lines += ['', 'Fig. 3, 5 and 6 of the paper are diagrams (the idea of collision features, the processing flow, the '
              'experimental system): no run data stands for them.']
    return lines


# The Debian packages whose versions produced a run (dpkg-query; absent on a source install of ROS).
PROVENANCE_PACKAGES = ['libopencv-dev', 'libvisp-dev', 'libbullet-dev', 'libeigen3-dev', 'libosmesa6-dev',
                       'ros-core-dev', 'nodelet', 'ros-noetic-ros-base']


def run_quietly(cmd):
    """stdout of `cmd`, stripped, or None when it fails or is missing."""
    import subprocess
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() if out.returncode == 0 else None


def collect_provenance(scene):
    """What produced the run, taken while it runs: the package's git commit, library versions, the scene."""
    here = os.path.dirname(os.path.realpath(__file__))
    source = os.path.dirname(here) if os.path.basename(here) == 'scripts' else here
    commit = run_quietly(['git', '-C', source, 'describe', '--always', '--dirty', '--abbrev=12'])
    versions = {}
    for package in PROVENANCE_PACKAGES:
        v = run_quietly(['dpkg-query', '-W', '-f=${Version}', package])
        if v:
            versions[package] = v
    return {'commit': commit, 'versions': versions, 'scene': scene, 'cores': os.cpu_count()}


def provenance_lines(p):
    """The report's last section: commit, libraries, scene (a results dir from before provenance.json: nothing)."""
    if not p:
        return []
    lines = ['| produced by | |', '|---|---|',
             '| commit | %s |' % (p.get('commit') or 'not a git checkout'),
             '| libraries | %s |' % (', '.join('%s %s' % kv for kv in sorted(p.get('versions', {}).items())) or '—'),
             '| cores | %s |' % p.get('cores')]
    scene = p.get('scene') or {}
    arm, camera = scene.get('arm', {}), scene.get('camera', {})
    if arm or camera:
        lines.append('| scene | links %s m, q from %s to %s rad; camera %sx%s, f %s px, baseline %s m; %d obstacle(s) in the scene file; '
                     'noise σ %s |' % (arm.get('link_length'), arm.get('q_min'), arm.get('q_max'), camera.get('width'),
                                       camera.get('height'), camera.get('fx'), camera.get('baseline'),
                                       len(scene.get('obstacles') or []),
                                       (scene.get('simulation') or {}).get('pixel_noise_stddev')))
    return lines


def split_dirs(text):
    """'a, b,,c' -> ['a', 'b', 'c']: a comma-separated list of results dirs, which may be empty."""
    return [d.strip() for d in (text or '').split(',') if d.strip()]


def write_report(results_dir, m, compares, notes, body_figures, collision_figures):
    """report.md from metrics `m` (and the compare runs), written whole or not at all; returns its path."""
    figures = os.path.join(results_dir, 'figures')
    os.makedirs(figures, exist_ok=True)
    noise = m.get('camera_noise_stddev')
    lines = ['# visual_collision_learning: results', '',
             'Seed %d; phases: %s.%s' % (m.get('seed', 0), ', '.join(m.get('phases', [])),
                                         ' **The run was aborted: see the console.**' if m.get('aborted') else ''),
             '',
             'Camera noise: %s.' % ('σ = %g (simulation/pixel_noise_stddev, intensity levels of 255)' % noise
                                    if noise is not None else
                                    'not measured (this metrics.json predates camera_noise_stddev)'), '']
    if notes:
        lines += notes + ['']
    tracking = body_tracking_table(m, compares)
    figure = body_tracking_figure_lines(m, figures)
    for table in (body_table(m), matching_table(m, compares), tracking + [''] + figure if figure else tracking,
                  jacobian_table(m, compares) + [''] + jacobian_figure_lines(m, results_dir, figures),
                  collision_tables(m) + collision_figure_lines(m, results_dir, figures),
                  reach_section(m, compares, figures) + value_function_lines(m, results_dir, figures),
                  timing_table(m)):
        if table:
            lines += table + ['']
    provenance_path = os.path.join(results_dir, 'provenance.json')
    if os.path.exists(provenance_path):
        with open(provenance_path) as f:
            lines += provenance_lines(json.load(f)) + ['']
    if bar_figure(m, os.path.join(figures, 'paper_vs_ours.png')):
        lines += ['![paper vs ours](figures/paper_vs_ours.png)', '']
    if os.path.exists(os.path.join(figures, MATCHING_FIGURE)):
        lines += ['![SIFT matching before and after a probe](figures/%s)' % MATCHING_FIGURE, '',
                  '*SIFT matching (paper Fig. 2): the frames before and after one body-acquisition probe, the '
                  'accepted matches of the primary matcher; yellow where the after keypoint joined the body cluster.*',
                  '']
    for name in body_figures:
        lines += ['![body detection: matched blue, unmatched red, body cluster outlined](figures/%s)' % name]
    if body_figures:
        lines += ['', '*Body detection (paper Fig. 1, 2 and 7, in part): one after-frame, its SIFT keypoints blue '
                  'where matched to the frame before the command and red where not, the body cluster yellow, its '
                  'position green; the before-frame and the match lines of Fig. 2 are not drawn.*', '']
    for name in collision_figures:
        lines += ['![collision: emerged red, dropped as noise grey, memorised yellow, recognised magenta](figures/%s)' % name]
    if collision_figures:
        lines += ['', '*Collision features as the learner memorised them (paper Fig. 4): emerged red, dropped as noise '
                  'grey, memorised yellow, recognised magenta.*', '']
    lines += figures_list(figures, lines) + ['']
    path = os.path.join(results_dir, 'report.md')
    with open(path + '.tmp', 'w') as f:
        f.write('\n'.join(lines) + '\n')
    os.replace(path + '.tmp', path)
    return path


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--results-dir', help='a finished run: write its report now, without ROS')
    parser.add_argument('--compare', action='append', default=[], metavar='DIR[,DIR]',
                        help='results dirs to compare with (their metrics.json), one column each; may repeat')
    # roslaunch adds __name:= and __log:=; remappings are ROS's, not ours.
    return parser.parse_args([a for a in argv if ':=' not in a])


def by_hand(args):
    results_dir = args.results_dir
    try:
        with open(os.path.join(results_dir, 'metrics.json')) as f:
            m = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit('make_report: no readable metrics.json in %s: %s' % (results_dir, e))
    compares, notes = load_compares([d for c in args.compare for d in split_dirs(c)])
    # The debug figures come only from a live run; keep those it saved.
    figures = os.path.join(results_dir, 'figures')
    saved = [os.path.basename(f) for f in sorted(glob.glob(os.path.join(figures, 'body_detection_*.png')))]
    collision_saved = [os.path.basename(f)
                       for f in sorted(glob.glob(os.path.join(figures, 'collision_features_*.png')))]
    print('make_report: wrote %s' % write_report(results_dir, m, compares, notes, saved, collision_saved))


def as_node(args):
    import rospy
    from sensor_msgs.msg import Image
    from std_msgs.msg import String
    from visual_collision_learning.msg import BodyObservation, CollisionState, FeatureFrame, FeatureMatches

    rospy.init_node('report')
    results_dir = rospy.get_param('~results_dir')
    timeout = rospy.get_param('~timeout', 1800.0)
    compare_dirs = split_dirs(rospy.get_param('~compare_results_dirs', '')) + \
        [d for c in args.compare for d in split_dirs(c)]
    figures = os.path.join(results_dir, 'figures')
    os.makedirs(figures, exist_ok=True)
    # Now, while the run runs: the commit and libraries of the code that produces it, and its scene.
    provenance = collect_provenance(rospy.get_param('/evaluator/scene', {}))
    with open(os.path.join(results_dir, 'provenance.json.tmp'), 'w') as f:
        json.dump(provenance, f, indent=1)
    os.replace(os.path.join(results_dir, 'provenance.json.tmp'), os.path.join(results_dir, 'provenance.json'))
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
    # Fig. 2: the first found probe's before and after frames with its matches; then these subscriptions end.
    recent = {'image': {}, 'keypoints': {}, 'matches': {}, 'body': {}}
    matching_subs = []
    matching_lock = threading.Lock()  # the body and its matches arrive on two callback threads

    def keep(kind, stamp, value):
        with matching_lock:  # the drawing reads these on another thread
            recent[kind][stamp] = value
            while len(recent[kind]) > 12:
                del recent[kind][min(recent[kind])]

    def try_matching(stamp):
        with matching_lock:
            draw_matching(stamp)

    def draw_matching(stamp):
        body = recent['body'].get(stamp)
        m = recent['matches'].get((stamp, body.matcher)) if body is not None else None
        if m is None or not matching_subs:
            return
        after, before = m.header.stamp.to_nsec(), m.before_stamp.to_nsec()
        if not all(t in recent[k] for t in (before, after) for k in ('image', 'keypoints')) or len(m.after_indices) < 20:
            return
        try:
            matching_figure(recent['image'][before], recent['image'][after], recent['keypoints'][before],
                            recent['keypoints'][after], list(zip(m.before_indices, m.after_indices)), body.members,
                            os.path.join(figures, MATCHING_FIGURE))
        except (IndexError, ValueError) as e:
            rospy.logwarn('report: no %s: %s', MATCHING_FIGURE, e)
        for sub in matching_subs:
            sub.unregister()
        del matching_subs[:]

    def on_image(msg):
        if msg.encoding == 'rgb8':
            keep('image', msg.header.stamp.to_nsec(), np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.width, 3))

    def on_features(msg):
        keep('keypoints', msg.header.stamp.to_nsec(), [(k.x, k.y) for k in msg.keypoints])

    def on_matches(msg):  # one per matcher; the body names the primary one
        keep('matches', (msg.header.stamp.to_nsec(), msg.matcher), msg)
        try_matching(msg.header.stamp.to_nsec())

    def on_found_body(msg):
        on_body(msg)
        if msg.found and msg.members:
            keep('body', msg.header.stamp.to_nsec(), msg)
            try_matching(msg.header.stamp.to_nsec())

    matching_subs += [rospy.Subscriber('stereo/left/image_raw', Image, on_image, queue_size=4, buff_size=2 ** 24),
                      rospy.Subscriber('features', FeatureFrame, on_features, queue_size=4, buff_size=2 ** 24),
                      rospy.Subscriber('body_detector/matches', FeatureMatches, on_matches, queue_size=10)]
    rospy.Subscriber('body', BodyObservation, on_found_body, queue_size=20)
    rospy.Subscriber('body_detector/debug_image', Image, on_debug, queue_size=2, buff_size=2 ** 24)
    rospy.Subscriber('evaluation/written', String, lambda m: written.set(), queue_size=1)
    # Short waits, so that Ctrl-C (rospy's shutdown) ends the node at once instead of roslaunch escalating.
    deadline = time.monotonic() + timeout
    while not written.wait(0.2):
        if rospy.is_shutdown():
            return
        if time.monotonic() > deadline:
            rospy.logfatal('report: no metrics.json within %.0f s', timeout)
            sys.exit(1)
    with open(os.path.join(results_dir, 'metrics.json')) as f:
        m = json.load(f)
    # Read after our own run: a compare run launched beside this one may have finished meanwhile.
    compares, notes = load_compares(compare_dirs)
    rospy.loginfo('report: wrote %s', write_report(results_dir, m, compares, notes, saved, collision_saved))


def main():
    args = parse_args(sys.argv[1:])
    if args.results_dir:
        by_hand(args)
    else:
        as_node(args)


if __name__ == '__main__':
    main()
