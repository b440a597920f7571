#!/usr/bin/python3
"""Stiff and extreme cases: runs every scene of scenes/stress/ under every integrator, checks
what a correct simulator must do, and writes a table.

    /usr/bin/python3 tools/stress.py [--build build] [--out out/stress] [--timeout 120] [--quick]

For every run: completed, failed with a diagnostic, or stopped by the wall-clock limit; the
wall time, steps, right-hand sides, the largest |energy_residual| and |energy_var_pct|, and
whether any output is NaN.  Each run's verdict must be the one its scene file states
('# expect: completed', '# expect METHOD: failed'); a timeout is never expected.  A completed
run must have finite outputs and a residual below the scene's bound; a failed run must have
left a diagnostic naming the time.  Exit status 1 if any expectation fails.  (`make stress`
runs it; `--quick` shortens the long scenes.)
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

METHODS = ['bdf', 'bdf-spgmr', 'adams', 'dopri5', 'rk8']
KNOWN_METHODS = METHODS + ['adams-fp']   # adams-fp (no Jacobian) only where it is listed: the long arms
# Per scene: the integrators to try (default all), a shorter t_end for --quick, and the energy
# residual allowed to a completed run.  The residual E - E0 - W is the integrators' global error
# and falls with the tolerance (heavy_payload, bdf, 100 s: 2.7e3, 445, 66 J at rtol 1e-10, 1e-11,
# 1e-12; case 1: in proportion to rtol, tests/physics_test.cpp), so the bound is
# residual_per_rtol x the run's rtol: 10x the largest residual of any method in the table of
# docs/stress.md (measured number in parentheses, J, at the scene's rtol), rounded up.
# falls_with_rtol: the first method is run again at this rtol and its residual must fall at
# least tenfold (a wrong energy or power term would leave a floor).  The expected verdict of
# each run is stated in the scene file itself (read_expectations).
SCENES = {
    'joint_1e8': dict(residual_per_rtol=1e9),                      # (0.011, adams)
    # no --quick t_end: rk8's refusal (1.2-2.7 s seen) depends on the step sequence; it completes 2 s
    'joint_1e12': dict(residual_per_rtol=2e9),                     # (0.02, adams)
    'four_modes': dict(residual_per_rtol=3e8),                     # (0.0023, bdf-spgmr)
    'arm_100': dict(methods=['bdf-spgmr', 'bdf', 'dopri5', 'adams-fp'], residual_per_rtol=9e7, quick=2),   # (0.083 at 1e-8)
    'arm_1000': dict(methods=['bdf-spgmr', 'dopri5', 'adams-fp'], residual_per_rtol=4e9, quick=0.2),      # (3.7 at 1e-8)
    'ten_orbits': dict(methods=['bdf'], residual_per_rtol=2e11, quick=2777),                  # (1.5)
    'length_min': dict(residual_per_rtol=3e9),                     # (0.026, bdf-spgmr)
    'length_max': dict(residual_per_rtol=6e9),                     # (0.06, bdf-spgmr)
    # the payload swings ~1e6 J back and forth; BDF's error dominates (dopri5 42 J, rk8 0.65 J)
    'heavy_payload': dict(residual_per_rtol=3e14, falls_with_rtol=1e-12),   # (2.9e3, bdf-spgmr)
    'folded_arm': dict(residual_per_rtol=2e5),                     # (1.9e-6, bdf-spgmr)
    'unstable_attitude': dict(methods=['bdf', 'rk8'], residual_per_rtol=4e5, quick=2000),   # (3.5e-6, rk8)
    'slew_30s': dict(residual_per_rtol=6e4, max_tip=1.0),          # (5.3e-7, adams)
    # beyond the model's validity: must complete with finite outputs and show the blow-up
    'fast_slew_3s': dict(residual_per_rtol=7e11, min_tip=15.0),    # (6.8, bdf-spgmr)
    # with geometric stiffening: the slew still drives the tip past the truncation's range (failed)
    'fast_slew_3s_stiffened': dict(residual_per_rtol=7e11),
    # a spin-up to the same rate in 15 s: bounded with stiffening (diverges without)
    'spin_up_15m': dict(residual_per_rtol=1e6, max_tip=2.5),
}
VERDICTS = ('completed', 'failed')
EXPECT = re.compile(r'^#\s*expect(?:\s+([\w-]+))?:\s*(\w+)\b(.*)$')


def read_expectations(path):
    """The verdicts a scene file states: '# expect: completed' for every method, and
    '# expect METHOD: failed (why)' for the exceptions."""
    default, per_method = None, {}
    with open(path, encoding='utf-8') as fh:
        for line in fh:
            m = EXPECT.match(line.strip())
            if not m:
                continue
            method, verdict = m.group(1), m.group(2)
            if verdict not in VERDICTS or (method and method not in KNOWN_METHODS):
                raise SystemExit(f'{path}: bad expectation line: {line.strip()}')
            if method:
                per_method[method] = verdict
            else:
                default = verdict
    if default is None:
        raise SystemExit(f'{path}: no "# expect: completed|failed" line')
    return lambda method: per_method.get(method, default)


def judge(name, spec, r, expected):
    """The problems of run r against what a correct simulator must do."""
    where = f"{name}/{r['method']}"
    if r['status'] != expected:
        return [f"{where}: {r['status']} ({r['message']}), the scene file expects {expected}"]
    if r['status'] == 'failed':
        return [] if 'at t = ' in r['message'] else [f"{where}: failed without a diagnostic: {r['message']}"]
    out = []
    bound = spec['residual_per_rtol'] * r['rtol']
    if r.get('nan'):
        out.append(f'{where}: NaN in the outputs')
    elif r.get('max_energy_residual', 0) > bound:
        out.append(f"{where}: residual {r['max_energy_residual']:.3g} J > {bound:.3g} J")
    if 'max_tip' in spec and r['max_tip'] > spec['max_tip']:
        out.append(f"{where}: tip deflection {r['max_tip']:.3g} m > {spec['max_tip']} m")
    if 'min_tip' in spec and r['max_tip'] < spec['min_tip']:
        out.append(f"{where}: expected the no-stiffening blow-up, tip only {r['max_tip']:.3g} m")
    return out


def column_stats(path):
    with open(path, newline='', encoding='utf-8') as fh:
        rows = list(csv.DictReader(fh))
    out = {'rows': len(rows), 'nan': False}
    for key in ('energy_residual', 'energy_var_pct', 'pitch_deg'):
        vals = [float(r[key]) for r in rows if key in r]
        if key == 'energy_var_pct':   # NaN where E0 = 0 is not the energy scale (docs/outputs.md)
            vals = [v for v in vals if not math.isnan(v)]
        if vals:
            out['nan'] |= any(math.isnan(v) for v in vals)
            out['max_' + key] = max(abs(v) for v in vals)
    tips = [k for k in (rows[0].keys() if rows else []) if k.startswith('tip_defl_')]
    out['max_tip'] = max((abs(float(r[k])) for r in rows for k in tips), default=0.0)
    return out


def run_one(build, scene, method, out_dir, timeout, t_end, rtol=None):
    # --force: the study owns its folders, a new study replaces the last one's runs
    cmd = [os.path.join(build, 'flexsim'), 'run', scene, '--out', out_dir, '--force', '--integrator', method]
    if t_end:
        cmd += ['--t-end', str(t_end)]
    if rtol:
        cmd += ['--rtol', str(rtol)]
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
        info.update(steps=j['steps'], rhs=j['rhs_evaluations'], t_reached=j['t_reached'], t_end=j['t_end'],
                    rtol=j['rtol'])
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
        expected = read_expectations(scene)
        methods = spec.get('methods', METHODS)
        if args.methods:
            methods = [m for m in methods if m in args.methods.split(',')]
        for method in methods:
            out_dir = os.path.join(args.out, f'{name}_{method}')
            t_end = spec.get('quick') if args.quick else None
            r = run_one(args.build, scene, method, out_dir, args.timeout, t_end)
            r.update(scene=name, method=method)
            problems += judge(name, spec, r, expected(method))
            results.append(r)
            print(f"{name:18s} {method:10s} {r['status']:9s} {r['wall_s']:8.1f} s  steps {r.get('steps', '-')!s:>9}  "
                  f"residual {r.get('max_energy_residual', float('nan')):.3g} J  tip {r.get('max_tip', float('nan')):.3g} m",
                  flush=True)
        if 'falls_with_rtol' in spec and methods:
            first = next(r for r in results if r['scene'] == name)
            fine = run_one(args.build, scene, first['method'], os.path.join(args.out, f"{name}_{first['method']}_fine"),
                           args.timeout, spec.get('quick') if args.quick else None, spec['falls_with_rtol'])
            a, b = first.get('max_energy_residual', math.nan), fine.get('max_energy_residual', math.nan)
            print(f"{name:18s} {first['method']:10s} residual {a:.3g} J at rtol {first.get('rtol')}, "
                  f"{b:.3g} J at {spec['falls_with_rtol']}", flush=True)
            if fine['status'] != 'completed' or not b <= a / 10:
                problems.append(f"{name}/{first['method']}: residual does not fall with rtol "
                                f"({a:.3g} J, then {b:.3g} J at rtol {spec['falls_with_rtol']}; {fine['status']})")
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
