#!/usr/bin/python3
"""Stiff and extreme cases: runs every scene of scenes/stress/ under every integrator, checks
what a correct simulator must do, and writes a table.

    /usr/bin/python3 tools/stress.py [--build build] [--out out/stress] [--timeout 120] [--quick]

For every run: completed, failed with a diagnostic, or stopped by the wall-clock limit; the
wall time, steps, right-hand sides, the largest |energy_residual| and |energy_var_pct|, and
whether any output is NaN.  A completed run must have finite outputs and a residual below the
scene's bound; a failed run must have left a diagnostic naming the time.  Exit status 1 if any
expectation fails.  (`make stress` runs it; `--quick` shortens the long scenes.)
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

METHODS = ['bdf', 'bdf-spgmr', 'adams', 'dopri5', 'rk8']
# per scene: the integrators to try (default all), the residual bound for a completed run (J),
# and a shorter t_end for --quick
SCENES = {
    'joint_1e8': dict(bound=0.05),
    'joint_1e12': dict(bound=0.05),
    'four_modes': dict(bound=0.05),
    'arm_100': dict(methods=['bdf-spgmr', 'bdf', 'dopri5'], bound=1.0),
    'arm_1000': dict(methods=['bdf-spgmr', 'dopri5'], bound=10.0, quick=0.2),
    'ten_orbits': dict(methods=['bdf'], bound=5.0, quick=5554),
    'length_min': dict(bound=0.05),
    'length_max': dict(bound=0.1),
    # the payload swings ~1e6 J back and forth; the residual is integration error (5.4 J at rtol
    # 1e-10 and 0.13 J at 1e-12 over 20 s): bounded, and falling with the tolerance
    'heavy_payload': dict(bound=1e4),
    'folded_arm': dict(bound=0.05),
    'unstable_attitude': dict(methods=['bdf', 'rk8'], bound=0.5, quick=2000),
    'slew_30s': dict(bound=0.05, max_tip=1.0),
    # beyond the model's validity: must complete with finite outputs and show the blow-up
    'fast_slew_3s': dict(bound=100.0, min_tip=15.0),
}


def column_stats(path):
    with open(path, newline='', encoding='utf-8') as fh:
        rows = list(csv.DictReader(fh))
    out = {'rows': len(rows), 'nan': False}
    for key in ('energy_residual', 'energy_var_pct', 'pitch_deg'):
        vals = [float(r[key]) for r in rows if key in r]
        if vals:
            out['nan'] |= any(math.isnan(v) for v in vals)
            out['max_' + key] = max(abs(v) for v in vals)
    tips = [k for k in (rows[0].keys() if rows else []) if k.startswith('tip_defl_')]
    out['max_tip'] = max((abs(float(r[k])) for r in rows for k in tips), default=0.0)
    return out


def run_one(build, scene, method, out_dir, timeout, t_end):
    cmd = [os.path.join(build, 'flexsim'), 'run', scene, '--out', out_dir, '--integrator', method]
    if t_end:
        cmd += ['--t-end', str(t_end)]
    start = time.time()
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        status = 'completed' if proc.returncode == 0 else 'failed'
        err = proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else ''
    except subprocess.TimeoutExpired:
        status, err = 'timeout', f'stopped after {timeout} s of wall time'
    wall = time.time() - start
    info = {'status': status, 'wall_s': wall, 'message': err}
    run_json = os.path.join(out_dir, 'run.json')
    if status != 'timeout' and os.path.exists(run_json):
        with open(run_json, encoding='utf-8') as fh:
            j = json.load(fh)
        info.update(steps=j['steps'], rhs=j['rhs_evaluations'], t_reached=j['t_reached'], t_end=j['t_end'])
        info.update(column_stats(os.path.join(out_dir, 'timeseries.csv')))
    return info


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--build', default=os.path.join(ROOT, 'build'))
    ap.add_argument('--out', default=os.path.join(ROOT, 'out', 'stress'))
    ap.add_argument('--timeout', type=float, default=120)
    ap.add_argument('--quick', action='store_true')
    ap.add_argument('--only', default='', help='comma-separated scene names')
    ap.add_argument('--methods', default='', help='comma-separated integrators (default: each scene\'s list)')
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    results, problems = [], []
    only = set(filter(None, args.only.split(',')))
    for name, spec in SCENES.items():
        if only and name not in only:
            continue
        scene = os.path.join(ROOT, 'scenes', 'stress', name + '.yaml')
        methods = spec.get('methods', METHODS)
        if args.methods:
            methods = [m for m in methods if m in args.methods.split(',')]
        for method in methods:
            out_dir = os.path.join(args.out, f'{name}_{method}')
            t_end = spec.get('quick') if args.quick else None
            r = run_one(args.build, scene, method, out_dir, args.timeout, t_end)
            r.update(scene=name, method=method)
            # what a correct simulator must do
            if r['status'] == 'completed':
                if r.get('nan'):
                    problems.append(f'{name}/{method}: NaN in the outputs')
                elif r.get('max_energy_residual', 0) > spec['bound']:
                    problems.append(f"{name}/{method}: residual {r['max_energy_residual']:.3g} J > {spec['bound']} J")
                if 'max_tip' in spec and r['max_tip'] > spec['max_tip']:
                    problems.append(f"{name}/{method}: tip deflection {r['max_tip']:.3g} m > {spec['max_tip']} m")
                if 'min_tip' in spec and r['max_tip'] < spec['min_tip']:
                    problems.append(f"{name}/{method}: expected the no-stiffening blow-up, tip only {r['max_tip']:.3g} m")
            elif r['status'] == 'failed' and 'at t = ' not in r['message']:
                problems.append(f"{name}/{method}: failed without a diagnostic: {r['message']}")
            results.append(r)
            print(f"{name:18s} {method:10s} {r['status']:9s} {r['wall_s']:8.1f} s  steps {r.get('steps', '-')!s:>9}  "
                  f"residual {r.get('max_energy_residual', float('nan')):.3g} J  tip {r.get('max_tip', float('nan')):.3g} m",
                  flush=True)
    with open(os.path.join(args.out, 'summary.csv'), 'w', newline='', encoding='utf-8') as fh:
        keys = ['scene', 'method', 'status', 'wall_s', 'steps', 'rhs', 't_reached', 't_end', 'max_energy_residual',
                'max_energy_var_pct', 'max_pitch_deg', 'max_tip', 'message']
        w = csv.DictWriter(fh, fieldnames=keys, extrasaction='ignore')
        w.writeheader()
        w.writerows(results)
    for p in problems:
        print('PROBLEM:', p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())
