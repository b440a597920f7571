"""Benchmarks of flexsim.sweep on a Dask LocalCluster (docs/sweeps.md).

    PYTHONPATH=build/python /usr/bin/python3 bench/sweep_bench.py [--runs 40] [--repeat 2] [--dask-defaults]

1. Throughput: `runs` cases of case 1 over 200 s (payload masses 100..1000 kg) on 1 and on 2
   worker processes (flexsim.sweeps.local_cluster, started before the clock runs), each sweep
   writing its sweep.csv to a temporary folder; the sweep's wall time, best of `repeat`,
   interleaved; the ratio is the speed-up.  The same cases on 1 and 2 plain processes without
   Dask (run_case in a concurrent.futures pool), interleaved with them, give the machine's own
   speed-up, the ceiling of Dask's.  Wall times need a quiet machine.
2. Where the CPU goes, per case, in CPU seconds (user + sys, from /proc: they hold on a loaded
   machine, where wall times do not): the case's own run (run_case, the task itself, measured
   here in this process on the first cases), the worker's task thread (the same, on the
   worker), the worker's other threads (its event loop: receiving the case, returning the
   result, heartbeats, monitors), and this process (the client, the scheduler, the nannies, the
   sweep's own work: building the cases, the rows, sweep.csv).  With two workers on two cores,
   all of it shares the cores with the cases, so the speed-up is at most
   2 * (task thread, 1 worker) / (task thread + everything else, 2 workers): the bound printed.
3. Scheduling overhead per case: 200 cases of the cantilever over 0.05 s (about a millisecond of
   integration each) on one worker: (sweep wall time - the time to build and validate the cases
   - the cases' own wall time) / cases: submitting, running the task, returning its row.
4. Memory per worker: the resident set of each worker process after the throughput sweep.
5. The idle clusters' CPU a second (their periodic work: ticks, heartbeats, monitors), measured
   over 5 s before the sweeps: on a loaded machine a case takes longer and this part of the
   CPU per case of 2. grows with it.

--dask-defaults builds the clusters with Dask's default settings instead of the sweep's
(flexsim.sweeps.LOCAL_CLUSTER_CONFIG): the comparison of the two.

--geometry, alone (no cluster): what a case that is not saved saves by computing no geometry
frames (run_case: Simulation(..., geometry=False)): the CPU s (this thread's) of the first
`runs` cases' runs with and without geometry, interleaved case by case (each first every other
case), `repeat` rounds; the least of the rounds for each, and their ratio.
"""

import argparse
import glob
import os
import resource
import tempfile
import time

import flexsim
from flexsim import sweeps

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def cluster(n, defaults):
    from distributed import Client, LocalCluster

    if defaults:
        c = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                         dashboard_address=None)
    else:
        c = sweeps.local_cluster(n)
    return c, Client(c)


def cpu_s(task_dir):
    """CPU seconds (on the CPU, ns resolution) of a /proc/.../task/TID folder's thread."""
    with open(os.path.join(task_dir, "schedstat")) as f:
        return int(f.read().split()[0]) * 1e-9


def worker_cpu():
    """(the task threads' CPU s, the whole process's CPU s) of this worker process."""
    import threading

    task = sum(cpu_s(f"/proc/self/task/{t.native_id}") for t in threading.enumerate()
               if t.name.startswith("Dask-Default-Threads"))
    ru = resource.getrusage(resource.RUSAGE_SELF)
    return task, ru.ru_utime + ru.ru_stime


def process_cpu():
    ru = resource.getrusage(resource.RUSAGE_SELF)
    return ru.ru_utime + ru.ru_stime


def rss_mb():
    import psutil

    return psutil.Process().memory_info().rss / 2**20


def timed_sweep(spec, client, out):
    main0, w0 = process_cpu(), client.run(worker_cpu)
    t0 = time.perf_counter()
    df = flexsim.sweep(spec, client=client, progress=False, out=out, plots=False)
    wall = time.perf_counter() - t0
    main1, w1 = process_cpu(), client.run(worker_cpu)
    assert set(df["status"]) == {"ok"}, df
    n = len(df)
    cpu = {"task": sum(w1[k][0] - w0[k][0] for k in w1) / n,
           "worker other threads": sum((w1[k][1] - w1[k][0]) - (w0[k][1] - w0[k][0]) for k in w1) / n,
           "client, scheduler, nannies, sweep": (main1 - main0) / n}
    return wall, df, cpu


def own_cpu(spec, cases):
    """The CPU s of run_case itself (scene text to metrics), here, on the first `cases` cases."""
    from flexsim.sweeps import Spec, build_cases, run_case

    s = Spec(spec)
    total = 0.0
    for c in build_cases(s)[:cases]:
        t0 = time.thread_time()
        run_case(c.scene.text, c.scene.path, {"state": "encke"}, s.metrics)
        total += time.thread_time() - t0
    return total / cases


def plain_case(args):
    from flexsim.sweep_metrics import Metric
    from flexsim.sweeps import run_case

    text, name, metrics = args
    return run_case(text, name, {"state": "encke"}, {k: Metric.parse(v) for k, v in metrics.items()})


def plain_pool(spec, n):
    """The wall time of the sweep's cases (run_case) on n plain processes without Dask
    (concurrent.futures, the pool started before the clock runs): the machine's own ceiling."""
    from concurrent.futures import ProcessPoolExecutor
    import multiprocessing

    from flexsim.sweeps import Spec, build_cases

    work = [(c.scene.text, c.scene.path, spec["metrics"]) for c in build_cases(Spec(spec))]
    with ProcessPoolExecutor(n, mp_context=multiprocessing.get_context("spawn")) as pool:
        list(pool.map(plain_case, work[:n]))   # started and warm
        t0 = time.perf_counter()
        list(pool.map(plain_case, work, chunksize=1))
        return time.perf_counter() - t0


def geometry_cpu(spec, runs, repeat):
    """The first `runs` cases' runs with and without geometry, interleaved case by case (each
    first every other case), `repeat` rounds: (CPU s with geometry, CPU s without), each the
    least of the rounds, and the median of the paired differences (a case with minus the same
    case without, run one after the other: they share the machine's load)."""
    import statistics

    from flexsim.sweeps import Spec, build_cases

    cases = build_cases(Spec(spec))[:runs]
    best = {True: float("inf"), False: float("inf")}
    pairs = []
    for _ in range(repeat):
        total = {True: 0.0, False: 0.0}
        for i, c in enumerate(cases):
            t = {}
            for g in ((True, False) if i % 2 == 0 else (False, True)):   # neither always first
                t0 = time.thread_time()
                flexsim.Simulation(flexsim.Scene.from_yaml(c.scene.text, c.scene.path), geometry=g).run()
                t[g] = time.thread_time() - t0
            total = {g: total[g] + t[g] for g in total}
            pairs.append(t[True] - t[False])
        best = {g: min(best[g], total[g]) for g in best}
    return best[True], best[False], statistics.median(pairs)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=40)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--dask-defaults", action="store_true", help="clusters with Dask's default settings")
    ap.add_argument("--geometry", action="store_true", help="only the CPU of the cases' geometry frames")
    a = ap.parse_args()
    case1 = {"scene": os.path.join(ROOT, "scenes", "case1.yaml"), "overrides": {"simulation.t_end": 200},
             "metrics": {"peak_tip": "max_abs(tip_defl_1)", "final_pitch": "final(pitch_deg)"}}
    masses = [100 + 900 * i / (a.runs - 1) for i in range(a.runs)]
    spec = {**case1, "grid": {"units[0].payload.mass": masses}}
    print(f"load average before: {os.getloadavg()}")
    if a.geometry:
        on, off, pair = geometry_cpu(spec, a.runs, a.repeat)
        print(f"{a.runs} cases' runs, least of {a.repeat} interleaved rounds: {on:.3f} CPU s with geometry, "
              f"{off:.3f} s without: {100 * (on - off) / on:.2f} % saved; median of the {a.runs * a.repeat} paired "
              f"differences {1e3 * pair:.2f} ms a case, {100 * pair * a.runs / on:.2f} %")
        print(f"load average after: {os.getloadavg()}")
        return
    print("clusters: " + ("Dask's defaults" if a.dask_defaults else "flexsim.sweeps.local_cluster"))
    own = own_cpu(spec, 4)
    clusters = {n: cluster(n, a.dask_defaults) for n in (1, 2)}
    tmp = tempfile.TemporaryDirectory(prefix="sweep_bench_")
    try:
        for n, (_, client) in clusters.items():   # the clusters' own periodic work, with nothing to run
            main0, w0 = process_cpu(), client.run(worker_cpu)
            time.sleep(5)
            main1, w1 = process_cpu(), client.run(worker_cpu)
            workers = sum(w1[k][1] - w0[k][1] for k in w1) / 5
            print(f"idle cluster of {n} worker(s): {1e3 * (main1 - main0) / 5:.1f} ms of CPU a second here "
                  f"(scheduler, nannies, client), {1e3 * workers:.1f} in the workers")
        best, memory, cpu = {1: float("inf"), 2: float("inf")}, {}, {}
        plain = {1: float("inf"), 2: float("inf")}
        for r in range(a.repeat):
            for n in (1, 2):
                plain[n] = min(plain[n], plain_pool(spec, n))
                print(f"  {n} plain process(es), no Dask: {plain[n]:.2f} s for {a.runs} cases")
            for n, (_, client) in clusters.items():
                wall, df, c = timed_sweep(spec, client, os.path.join(tmp.name, f"{n}_{r}"))
                best[n] = min(best[n], wall)
                cpu.setdefault(n, []).append(c)
                memory[n] = client.run(rss_mb)
                print(f"  {n} worker(s): {wall:.2f} s for {a.runs} cases (sum of case wall times "
                      f"{df['wall_s'].sum():.2f} s)")
        print(f"throughput: 1 worker {a.runs / best[1]:.2f} cases/s, 2 workers {a.runs / best[2]:.2f} cases/s, "
              f"speed-up {best[1] / best[2]:.2f} (wall times: a quiet machine's only)")
        print(f"the same cases on plain processes without Dask: speed-up {plain[1] / plain[2]:.2f} "
              f"(the machine's ceiling); Dask's 1 and 2 workers against them: {plain[1] / best[1]:.2f}, "
              f"{plain[2] / best[2]:.2f}")
        print(f"CPU per case (ms), mean of {a.repeat}; the case's own run (run_case here): {1e3 * own:.1f}")
        mean = {n: {k: sum(c[k] for c in cs) / len(cs) for k in cs[0]} for n, cs in cpu.items()}
        for k in mean[1]:
            print(f"  {k:34s} 1 worker {1e3 * mean[1][k]:7.1f}   2 workers {1e3 * mean[2][k]:7.1f}")
        other2 = sum(v for k, v in mean[2].items() if k != "task")
        print(f"  overhead beyond the task thread    1 worker {1e3 * (sum(mean[1].values()) - mean[1]['task']):7.1f}"
              f"   2 workers {1e3 * other2:7.1f}")
        print(f"speed-up bound from CPU times: 2 * {1e3 * mean[1]['task']:.1f} / "
              f"({1e3 * mean[2]['task']:.1f} + {1e3 * other2:.1f}) = "
              f"{2 * mean[1]['task'] / (mean[2]['task'] + other2):.2f}")
        for n, m in memory.items():
            print(f"memory per worker ({n} worker(s)): " + ", ".join(f"{v:.0f} MB" for v in m.values()))
        tiny = {"scene": os.path.join(ROOT, "scenes", "cantilever.yaml"), "overrides": {"simulation.t_end": 0.05},
                "grid": {"units[0].slewing.mass": [150 + i for i in range(200)]},
                "metrics": {"peak_tip": "max_abs(tip_defl_1)"}}
        from flexsim.sweeps import Spec, build_cases

        t0 = time.perf_counter()
        build_cases(Spec(tiny))
        validate = time.perf_counter() - t0
        wall, df, c = timed_sweep(tiny, clusters[1][1], os.path.join(tmp.name, "tiny"))
        per_case = (wall - validate - df["wall_s"].sum()) / len(df)
        print(f"scheduling overhead: {1e3 * per_case:.2f} ms per case ({len(df)} cases in {wall:.2f} s on 1 worker: "
              f"{validate:.2f} s building and validating the cases, {1e3 * df['wall_s'].mean():.2f} ms of run each; "
              f"CPU beyond the task: {1e3 * (sum(c.values()) - c['task']):.2f} ms per case)")
    finally:
        for c, client in clusters.values():
            client.close()
            c.close()
        tmp.cleanup()
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
