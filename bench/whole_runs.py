"""Whole runs: what users wait for (issue 16; docs/performance.md, "Whole simulations").

    /usr/bin/python3 bench/whole_runs.py [--build build] [--baseline OTHER/flexsim] [--repeat 1]
                                         [--no-errors] [--quick]
    make bench-runs [BASELINE=OTHER/flexsim]

1. Targets: one orbit of case 1 (5554 s) and the 100-unit arm over 100 s, each with the scene's
   method and with the faster ones, timed as `flexsim run` (wall and CPU time of the process,
   best of `repeat`).  Then the trajectory error each reached, from `flexsim wp` on the same
   span, method and rtol (its reference: rk8 at a fixed step, checked against twice the step,
   docs/accuracy.md; over one orbit of case 1 the pair costs about 30 s of CPU and agrees to
   6e-11; --no-errors skips them).  Case 1's rows are the error against run time of the
   candidates for its target (error <= 1e-8 in 1 s); exp-adams's setting is its fixed step
   (--max-step, s), every other method's its rtol.
2. Every paper scene with its own settings (the paper's BDF) and with `--integrator auto`,
   this build against `--baseline` (main's binary, built in a scratch folder), interleaved in
   one run: CPU times and their ratio, which the machine's load moves less than wall times.

--quick: the arm's error over 10 s instead of 100 s.
"""

import argparse
import csv
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PAPER = ["cantilever", "case1", "case2", "case2_rigid", "case3", "case4", "fig8"]


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def timed_run(exe, scene, extra, tmp):
    """One `flexsim run`: (wall s, CPU s, run.json)."""
    out = tempfile.mkdtemp(dir=tmp)
    c0, w0 = children_cpu(), time.perf_counter()
    p = subprocess.run([exe, "run", os.path.join(ROOT, "scenes", scene + ".yaml"), "--out", out, "--force"] + extra,
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall, cpu = time.perf_counter() - w0, children_cpu() - c0
    if p.returncode != 0:
        sys.exit(f"whole_runs: {exe} run {scene} {' '.join(extra)} failed ({p.returncode}): {p.stderr.strip()}")
    with open(os.path.join(out, "run.json"), encoding="utf-8") as fh:
        return wall, cpu, json.load(fh)


def setting_args(method, value):
    """The command-line options of a method's setting: a fixed-step method's (exp-adams) is its
    step, the others' rtol (the C++ rule, through the build's module)."""
    from flexsim.simulation import fixed_step_method

    return ["--max-step", value] if fixed_step_method(method) else ["--rtol", value]


def best(exe, scene, extra, tmp, repeat):
    runs = [timed_run(exe, scene, extra, tmp) for _ in range(repeat)]
    return min(runs, key=lambda r: r[1])


def wp_errors(exe, scene, t_end, points, tmp):
    """{(method, setting): (trajectory error, CPU s)} from one `flexsim wp` of the (method, setting) points."""
    from flexsim.simulation import fixed_step_method

    out = tempfile.mkdtemp(dir=tmp)
    cmd = [exe, "wp", os.path.join(ROOT, "scenes", scene + ".yaml"), "--out", out, "--t-end", str(t_end),
           "--points", ",".join(f"{m}:{r}" for m, r in points)]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.exit(f"whole_runs: {' '.join(cmd)} failed: {p.stderr.strip()}")
    with open(os.path.join(out, "wp.json"), encoding="utf-8") as fh:
        ref = json.load(fh)
    print(f"  {scene} over {t_end} s: reference rk8 at h = {ref['reference_step']:.3g} s, "
          f"{ref['reference_cpu_s']:.1f} CPU s; h against 2h (ref gap) {ref['reference_gap_traj']:.2g}")
    with open(os.path.join(out, "wp.csv"), newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    return {(r["method"], float(r["max_step"] if fixed_step_method(r["method"]) else r["rtol"])):
            (float(r["err_traj"]), float(r["cpu_s"])) for r in rows}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--baseline", help="another build's flexsim (main's), for the ratios of part 2")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--no-errors", action="store_true")
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    exe = os.path.join(a.build, "flexsim")
    sys.path.insert(0, os.path.join(a.build, "python"))   # the build's module: its fixed-step rule
    with open("/proc/loadavg", encoding="utf-8") as fh:
        print(f"load average at start: {fh.read().split()[0]} on {os.cpu_count()} cores")
    with tempfile.TemporaryDirectory(prefix="flexsim_whole_runs_") as tmp:
        if not a.no_errors:
            print("(errors: trajectory error against flexsim wp's reference, the 'ref gap' line its own check)")
        print("\n1. Targets (best of %d by CPU time)" % a.repeat)
        targets = [
            ("case1", 5554, [("bdf", "1e-10"), ("adams", "1e-10"), ("adams", "1e-11"), ("adams", "1e-12"),
                             ("adams", "1e-13"), ("adams-fp", "1e-12"), ("adams-fp", "1e-13"), ("rk8", "1e-11"),
                             ("auto", "1e-12"), ("exp-adams", "0.008"), ("exp-adams", "0.0075")]),
            ("stress/arm_100", 100, [("bdf-spgmr", "1e-8"), ("adams-fp", "1e-8"), ("adams-fp", "1e-9"),
                                     ("auto", "1e-8")]),
        ]
        print(f"{'scene':16} {'t_end':>6} {'method':10} {'chosen':10} {'setting':>7} {'wall s':>8} {'CPU s':>8} "
              f"{'steps':>9} {'rhs':>9} {'error':>9}")
        for scene, t_end, runs in targets:
            errors = {}
            if not a.no_errors:
                span = 10 if (a.quick and scene.startswith("stress/arm")) else t_end
                errors = wp_errors(exe, scene, span, [(m, r) for m, r in runs if m != "auto"], tmp)
            for method, rtol in runs:
                wall, cpu, j = best(exe, scene, ["--t-end", str(t_end), "--integrator", method] +
                                    setting_args(method, rtol), tmp, a.repeat)
                err = errors.get((j["integrator"], float(rtol)), (float("nan"), 0))[0]
                print(f"{scene:16} {t_end:6g} {method:10} {j['integrator']:10} {rtol:>7} {wall:8.2f} {cpu:8.2f} "
                      f"{j['steps']:9d} {j['rhs_evaluations']:9d} {err:9.2g}")
            if errors and a.quick and scene.startswith("stress/arm"):
                print("  (the arm's error over its first 10 s: --quick)")

        print("\n2. Paper scenes, own settings and --integrator auto (CPU s, best of %d)" % a.repeat)
        base = a.baseline
        print(f"{'scene':12} {'scene method':14} {'this CPU':>9} {'base CPU':>9} {'ratio':>6}   "
              f"{'auto':10} {'auto CPU':>9} {'gain':>6}")
        for scene in PAPER:
            wall, cpu, j = best(exe, scene, [], tmp, a.repeat)
            bcpu = best(base, scene, [], tmp, a.repeat)[1] if base else float("nan")
            awall, acpu, aj = best(exe, scene, ["--integrator", "auto"], tmp, a.repeat)
            print(f"{scene:12} {j['integrator'] + ' ' + format(j['rtol'], 'g'):14} {cpu:9.3f} {bcpu:9.3f} "
                  f"{cpu / bcpu if base else float('nan'):6.3f}   {aj['integrator']:10} {acpu:9.3f} {cpu / acpu:6.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
