"""Benchmarks of the Python module against the C++ it drives (docs/performance.md).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--build build] [--repeat 5]

1. sim.run() of case 1 over 200 s against `flexsim run --t-end 200` (wall time of the integration
   as run.json reports it, of the whole call / process, and their CPU time: the steadier measure
   on a loaded machine), best of N, interleaved.
2. sim.accel() per call against the C++ forward dynamics (flexsim_bench_accel) on case 1.
3. advance() overhead per call: case 1 over 200 s as one advance() and as one advance() per
   output row (2 s, the same integrator steps: no input change), and per 0.1 s; and the cost of
   a call that has nothing to integrate.
"""

import argparse
import json
import pathlib
import resource
import subprocess
import sys
import tempfile
import time
import timeit

import flexsim

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=str(ROOT / "build"))
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    exe = pathlib.Path(a.build) / "flexsim"
    case1 = ROOT / "scenes" / "case1.yaml"
    scene = flexsim.Scene.load(str(case1))

    print("1. case 1, 200 s: sim.run() against flexsim run (best of %d, interleaved)" % a.repeat)
    py_int, py_call, py_cpu, cli_int, cli_proc, cli_cpu = [], [], [], [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(a.repeat):
            c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            subprocess.run([str(exe), "run", str(case1), "--t-end", "200", "--out", tmp, "--force"], check=True,
                           capture_output=True)
            cli_proc.append(time.perf_counter() - t0)
            c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cli_cpu.append(c1.ru_utime + c1.ru_stime - c0.ru_utime - c0.ru_stime)
            cli_int.append(json.loads((pathlib.Path(tmp) / "run.json").read_text())["wall_time_s"])
            sim = flexsim.Simulation(scene)
            t0, p0 = time.perf_counter(), time.process_time()
            res = sim.run(t_end=200)
            py_cpu.append(time.process_time() - p0)
            py_call.append(time.perf_counter() - t0)
            py_int.append(res.meta["wall_time_s"])
    print(f"   flexsim run: integration {min(cli_int):.3f} s wall, process {min(cli_proc):.3f} s wall, "
          f"{min(cli_cpu):.3f} s CPU")
    print(f"   sim.run():   integration {min(py_int):.3f} s wall, call    {min(py_call):.3f} s wall, "
          f"{min(py_cpu):.3f} s CPU")
    print(f"   ratio python/cli: integration {min(py_int) / min(cli_int):.3f}, "
          f"call/process {min(py_call) / min(cli_proc):.3f}, CPU {min(py_cpu) / min(cli_cpu):.3f}")

    print("2. forward dynamics of case 1 at its initial state, per call (CPU time)")
    sim = flexsim.Simulation(scene)
    q, qd = sim.q, sim.qd
    accel_exe = str(pathlib.Path(a.build) / "flexsim_bench_accel")

    def child_cpu(n):
        c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run([accel_exe, str(case1), str(n)], check=True, capture_output=True)
        c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        return c1.ru_utime + c1.ru_stime - c0.ru_utime - c0.ru_stime

    n = 200000
    cxx, py = [], []
    for _ in range(a.repeat):
        # the C++ loop's CPU time, less the process's start (the same run with one evaluation)
        cxx.append((child_cpu(n) - child_cpu(1)) / (n - 1) * 1e9)
        py.append(timeit.Timer(lambda: sim.accel(0.0, q, qd), timer=time.process_time).timeit(n) / n * 1e9)
    print(f"   C++ forward_dynamics {min(cxx):.0f} ns, sim.accel {min(py):.0f} ns: "
          f"{min(py) - min(cxx):.0f} ns above")

    print("3. advance() per call, case 1 over 200 s (CPU time)")
    for h in (None, 2.0, 0.1):
        best = []
        for _ in range(a.repeat):
            sim = flexsim.Simulation(scene, t_end=200)
            t0 = time.process_time()
            if h is None:
                sim.advance(200)
            else:
                k = 0
                while sim.t < 200:
                    k += 1
                    sim.advance(k * h)
            best.append(time.process_time() - t0)
        steps = sim.result().meta["steps"]
        calls = 1 if h is None else round(200 / h)
        print(f"   {'one advance(200)' if h is None else f'advance every {h:g} s':22s}: {min(best):.3f} s, "
              f"{calls} calls, {steps} steps")
        if h is None:
            base = min(best)
        else:
            diff = (min(best) - base) / calls * 1e6
            print(f"      difference per call: {diff:.1f} us (within the noise of 0.5 s runs)")
    sim = flexsim.Simulation(scene, t_end=200)
    sim.advance(1.0)
    t = sim.t
    per = min(timeit.repeat(lambda: sim.advance(t), number=20000, repeat=a.repeat, timer=time.process_time)) / 20000
    print(f"   the call itself (advance to the current t: GIL release, stop check set-up, status): {per * 1e6:.2f} us")


if __name__ == "__main__":
    sys.exit(main())
