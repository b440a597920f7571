"""Benchmarks of flexsim.sweep on a Dask LocalCluster (docs/sweeps.md).

    PYTHONPATH=build/python /usr/bin/python3 bench/sweep_bench.py [--runs 40] [--repeat 2]

1. Throughput: `runs` cases of case 1 over 200 s (payload masses 100..1000 kg) on 1 and on 2
   worker processes, the sweep's wall time after the cluster is up, best of `repeat`,
   interleaved; the ratio is the speed-up (the machine's load, printed, bounds it).
2. Scheduling overhead per case: 200 cases of the cantilever over 0.05 s (about a millisecond of
   integration each) on one worker: (sweep wall time - the time to build and validate the cases
   - the cases' own wall time) / cases: submitting, running the task, returning its row.
3. Memory per worker: the resident set of each worker process after the throughput sweep.
"""

import argparse
import os
import time

import flexsim

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def cluster(n):
    from distributed import Client, LocalCluster

    c = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None)
    return c, Client(c)


def timed_sweep(spec, client):
    t0 = time.perf_counter()
    df = flexsim.sweep(spec, client=client, progress=False)
    wall = time.perf_counter() - t0
    assert set(df["status"]) == {"ok"}, df
    return wall, df


def rss_mb():
    import psutil

    return psutil.Process().memory_info().rss / 2**20


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=40)
    ap.add_argument("--repeat", type=int, default=2)
    a = ap.parse_args()
    case1 = {"scene": os.path.join(ROOT, "scenes", "case1.yaml"), "overrides": {"simulation.t_end": 200},
             "metrics": {"peak_tip": "max_abs(tip_defl_1)", "final_pitch": "final(pitch_deg)"}}
    masses = [100 + 900 * i / (a.runs - 1) for i in range(a.runs)]
    spec = {**case1, "grid": {"units[0].payload.mass": masses}}
    print(f"load average before: {os.getloadavg()}")
    clusters = {n: cluster(n) for n in (1, 2)}
    try:
        best, memory = {1: float("inf"), 2: float("inf")}, {}
        for _ in range(a.repeat):
            for n, (_, client) in clusters.items():
                wall, df = timed_sweep(spec, client)
                best[n] = min(best[n], wall)
                memory[n] = client.run(rss_mb)
                print(f"  {n} worker(s): {wall:.2f} s for {a.runs} cases (sum of case wall times "
                      f"{df['wall_s'].sum():.2f} s)")
        print(f"throughput: 1 worker {a.runs / best[1]:.2f} cases/s, 2 workers {a.runs / best[2]:.2f} cases/s, "
              f"speed-up {best[1] / best[2]:.2f}")
        for n, m in memory.items():
            print(f"memory per worker ({n} worker(s)): " + ", ".join(f"{v:.0f} MB" for v in m.values()))
        tiny = {"scene": os.path.join(ROOT, "scenes", "cantilever.yaml"), "overrides": {"simulation.t_end": 0.05},
                "grid": {"units[0].slewing.mass": [150 + i for i in range(200)]},
                "metrics": {"peak_tip": "max_abs(tip_defl_1)"}}
        from flexsim.sweeps import Spec, build_cases

        t0 = time.perf_counter()
        build_cases(Spec(tiny))
        validate = time.perf_counter() - t0
        wall, df = timed_sweep(tiny, clusters[1][1])
        per_case = (wall - validate - df["wall_s"].sum()) / len(df)
        print(f"scheduling overhead: {1e3 * per_case:.2f} ms per case ({len(df)} cases in {wall:.2f} s on 1 worker: "
              f"{validate:.2f} s building and validating the cases, {1e3 * df['wall_s'].mean():.2f} ms of run each)")
    finally:
        for c, client in clusters.values():
            client.close()
            c.close()
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
