#!/usr/bin/python3
"""Work-precision plot: error against CPU time, one line per integrator, from `flexsim wp`.

    /usr/bin/python3 tools/plot_wp.py WP_DIR [--out FILE.png]

Reads WP_DIR/wp.csv and wp.json; draws the trajectory error (solid) and the end error
(dotted) against CPU time on log-log axes, each point labelled by its rtol at the ends of the
sweep, and the gap between the two reference solutions as a horizontal line.
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

COLORS = {'bdf': 'C0', 'bdf-spgmr': 'C1', 'adams': 'C2', 'dopri5': 'C3', 'rk8': 'C4', 'adams-fp': 'C5', 'auto': 'C6'}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('wp_dir')
    ap.add_argument('--out')
    a = ap.parse_args()
    csv_path = os.path.join(a.wp_dir, 'wp.csv')
    if not os.path.exists(csv_path):
        print(f'plot_wp: no {csv_path}', file=sys.stderr)
        return 2
    with open(csv_path, newline='', encoding='utf-8') as fh:
        rows = list(csv.DictReader(fh))
    meta = {}
    if os.path.exists(os.path.join(a.wp_dir, 'wp.json')):
        with open(os.path.join(a.wp_dir, 'wp.json'), encoding='utf-8') as fh:
            meta = json.load(fh)
    fig, ax = plt.subplots(figsize=(8, 5.5))
    for method in dict.fromkeys(r['method'] for r in rows):
        pts = [r for r in rows if r['method'] == method and r['status'] == 'completed' and r['err_traj'] not in ('', 'null')]
        pts = [p for p in pts if math.isfinite(float(p['err_traj'])) and float(p['cpu_s']) > 0]
        if not pts:
            continue
        cpu = [float(p['cpu_s']) for p in pts]
        err = [max(float(p['err_traj']), 1e-16) for p in pts]
        end = [max(float(p['err_end']), 1e-16) for p in pts]
        c = COLORS.get(method, None)
        ax.loglog(cpu, err, 'o-', color=c, label=method, ms=4)
        ax.loglog(cpu, end, ':', color=c, lw=1)
        for p, x, y in ((pts[0], cpu[0], err[0]), (pts[-1], cpu[-1], err[-1])):
            ax.annotate(f"{float(p['rtol']):.0e}", (x, y), fontsize=7, xytext=(3, 3), textcoords='offset points', color=c)
    gap = meta.get('reference_gap_traj')
    if gap:
        ax.axhline(gap, color='k', lw=0.8, ls='--', label=f'references apart ({gap:.1e})')
    ax.set_xlabel('CPU time (s)')
    ax.set_ylabel('max relative error of pitch, beta, tip deflections')
    ax.set_title(f"Work-precision: {meta.get('scene_name', os.path.basename(a.wp_dir))}, "
                 f"{meta.get('t_end', '?')} s (solid: over the trajectory, dotted: at the end)", fontsize=10)
    ax.grid(True, which='both', alpha=0.3)
    ax.legend(fontsize=8)
    out = a.out or os.path.join(a.wp_dir, 'wp.png')
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)
    return 0


if __name__ == '__main__':
    sys.exit(main())
