"""Sweeps on real Dask processes: a LocalCluster, a killed worker, failures, timeouts, Ctrl-C,
an unreachable scheduler, and a `dask scheduler` with two `dask worker` processes."""

import csv
import json
import os
import pathlib
import signal
import socket
import subprocess
import sys
import threading
import time

import pytest

import flexsim

from conftest import BINARY, SOURCE, start, write_sweep

CASE1 = str(SOURCE / "scenes" / "case1.yaml")
METRICS = {"peak_tip": "max_abs(tip_defl_1)", "final_pitch": "final(pitch_deg)",
           "beta_rms": "rms(beta_deg_1, after: 2)", "energy": "max_abs(energy_residual)"}
NUMBERS = ["case", "hash", "status", "message"]   # with the parameters and metrics: what must agree


def case1_sweep(t_end, masses):
    return {"scene": CASE1, "overrides": {"simulation.t_end": t_end, "simulation.output_dt": 0.5},
            "grid": {"units[0].payload.mass": masses}, "metrics": METRICS}


def same_numbers(a, b):
    cols = [c for c in a.columns if c not in ("wall_s", "worker")]
    assert list(a.columns) == list(b.columns)
    return a[cols].equals(b[cols])


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_local_cluster_equals_serial_bit_for_bit(client):
    spec = case1_sweep(5, [100, 250, 400, 800])
    serial = flexsim.sweep(spec, workers=0)
    df = flexsim.sweep(spec, client=client)
    assert same_numbers(df, serial), (df, serial)
    assert set(df["status"]) == {"ok"}
    assert set(df["worker"]) <= set(client.scheduler_info()["workers"])   # ran on the cluster's workers


def test_a_worker_of_another_build_gives_errors_not_rows(client, monkeypatch):
    # the client believes it is another build than its workers (whose build_id is the real one)
    from flexsim import sweeps

    real = sweeps.build_id()
    monkeypatch.setattr(sweeps, "build_id", lambda: "0.1+000000000000")
    df = flexsim.sweep(case1_sweep(1, [100, 200]), client=client)
    assert list(df["status"]) == ["error", "error"] and df["peak_tip"].isna().all()
    assert f"runs flexsim {real}, this sweep 0.1+000000000000" in df["message"][0]


def test_a_failing_case_is_recorded_and_the_others_go_on(client):
    # an actuated deployment pushed with 1e6 N leaves the length range [7.5, 15] m within a second
    arm = {"name": "arm", "environment": {"type": "ground", "gravity": "none"},
           "units": [{"slewing": {"mass": 200, "length": 7.5, "EI": 5.5e5},
                      "deployable": {"mass": 200, "length": 7.5, "EI": 5.5e5}, "modes": 0,
                      "alpha": {"initial_deg": 0, "mode": "locked"},
                      "length": {"initial": 10, "mode": "actuated", "force": 0}}],
           "simulation": {"t_end": 3, "output_dt": 0.01, "integrator": "bdf", "rtol": 1e-10}}
    df = flexsim.sweep({"scene": arm, "grid": {"units[0].length.force": [10, 1e6, 20]},
                        "metrics": {"final_length": "final(length_1)"}}, client=client)
    assert list(df["status"]) == ["ok", "failed", "ok"]
    assert "left its range" in df["message"][1] and df["final_length"].isna()[1]
    # F = m a on the rigid arm's 200 kg deployable link: l(3) = 10 + F t^2 / (2 m) to rtol 1e-6 (the
    # run's rtol is 1e-10; the margin covers that the length's inertia is the link alone, MODEL.md §3)
    for i, force in ((0, 10), (2, 20)):
        assert df["final_length"][i] == pytest.approx(10 + force * 9 / 400, rel=1e-6)


def test_a_case_past_case_timeout_is_stopped_and_frees_its_worker(client):
    # case 1 over a whole orbit takes ~10 s of one core or more; the short cases run after it on
    # the same two workers, so the long ones must have let their workers go
    spec = {"scene": CASE1, "grid": {"simulation.t_end": [5554, 5553, 5, 6]}, "metrics": METRICS}
    t0 = time.monotonic()
    df = flexsim.sweep(spec, client=client, case_timeout=1.0)
    wall = time.monotonic() - t0
    assert list(df["status"]) == ["timeout", "timeout", "ok", "ok"], df
    assert "case_timeout = 1 s" in df["message"][0] and df["peak_tip"].isna()[0]
    # stopped at the first integrator step past 1 s (a step is well under a millisecond); the
    # bound's extra second is for a shared machine's scheduling
    assert (df["wall_s"][:2] < 2.0).all(), df["wall_s"]
    assert wall < 8.0, wall


def test_a_killed_worker_loses_no_case(tmp_path):
    from distributed import Client
    from flexsim.sweeps import local_cluster

    spec = case1_sweep(40, [100, 150, 200, 300, 400, 600, 800, 1000])
    serial = flexsim.sweep(spec, workers=0)
    cluster = local_cluster(2)
    client = Client(cluster)
    killed = {}

    def kill_one_worker():   # once the first row is written, SIGKILL a worker process mid-sweep
        csv_path = tmp_path / "sweep.csv"
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if csv_path.exists() and len(csv_path.read_text().splitlines()) >= 2:
                pids = client.run(os.getpid)
                address, pid = sorted(pids.items())[0]
                killed.update(address=address, pid=pid, rows=len(csv_path.read_text().splitlines()) - 1)
                os.kill(pid, signal.SIGKILL)
                return
            time.sleep(0.02)

    try:
        killer = threading.Thread(target=kill_one_worker)
        killer.start()
        df = flexsim.sweep(spec, out=tmp_path, client=client, plots=False)
        killer.join()
    finally:
        client.close()
        cluster.close()
    assert killed and killed["rows"] < len(serial), killed   # it died with cases left to run
    with pytest.raises(ProcessLookupError):
        os.kill(killed["pid"], 0)
    assert same_numbers(df, serial), (df, serial)


def signalled_after_two_rows(tmp_path, send):
    """A ten-case sweep on two workers, `send(pid)` once two of its rows are in sweep.csv: the
    sweep file, the command, sweep.csv's path, the exit status and stderr."""
    sweep = write_sweep(tmp_path, case1_sweep(60, [100, 150, 200, 250, 300, 400, 500, 600, 800, 1000]))
    cmd = [BINARY, "sweep", sweep, "--out", tmp_path / "out", "--workers", "2", "--no-plots"]
    p = start(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    csv_path = tmp_path / "out" / "sweep.csv"
    try:
        deadline = time.monotonic() + 90
        while not (csv_path.exists() and len(rows(csv_path)) >= 2) and time.monotonic() < deadline:
            time.sleep(0.05)
        send(p.pid)
        _, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
    return sweep, cmd, csv_path, p.returncode, err


def test_ctrl_c_keeps_finished_rows_and_the_same_command_completes(tmp_path):
    # as a terminal's Ctrl-C: the whole process group
    sweep, cmd, csv_path, code, err = signalled_after_two_rows(tmp_path, lambda pid: os.killpg(pid, signal.SIGINT))
    assert code == 130, err
    before = rows(csv_path)
    assert 2 <= len(before) < 10 and {r["status"] for r in before} == {"ok"}, before
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=180)
    assert r.returncode == 0, r.stderr
    after = rows(csv_path)
    assert len(after) == 10 and {r["status"] for r in after} == {"ok"}
    kept = {r["case"]: r for r in after}
    assert all(kept[r["case"]] == r for r in before)     # not run again: the same wall time, worker
    serial = flexsim.sweep(str(sweep), workers=0)
    import pandas as pd
    df = pd.read_csv(csv_path, float_precision="round_trip", keep_default_na=False,
                     na_values={c: ["nan"] for c in serial.columns if c not in ("message", "worker", "status")})
    assert same_numbers(df, serial)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_an_unreachable_scheduler_is_a_clear_error_and_writes_nothing(tmp_path):
    sweep = write_sweep(tmp_path, case1_sweep(5, [100, 200]))
    address = f"tcp://127.0.0.1:{free_port()}"
    r = subprocess.run([BINARY, "sweep", sweep, "--out", tmp_path / "out", "--scheduler", address,
                        "--connect-timeout", "2"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 1
    assert f"cannot reach the Dask scheduler at {address}" in r.stderr
    assert not (tmp_path / "out").exists()


def test_dask_scheduler_and_two_dask_workers_give_the_serial_numbers(tmp_path, processes):
    # the sweep finds the scheduler by the file it writes (--scheduler-file), as under a batch system
    from distributed import Client

    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ, PYTHONPATH=os.environ.get("PYTHONPATH", str(SOURCE / "build" / "python")))
    log = open(tmp_path / "dask.log", "w")
    scheduler_file = tmp_path / "scheduler.json"
    processes.append(start(["/usr/bin/dask", "scheduler", "--host", "127.0.0.1", "--port", port,
                            "--no-dashboard", "--scheduler-file", scheduler_file], env=env, stdout=log, stderr=log))
    for i in range(2):
        processes.append(start(["/usr/bin/dask", "worker", address, "--host", "127.0.0.1", "--nthreads", "1",
                                "--nworkers", "1", "--no-dashboard", "--name", f"w{i}"], env=env, stdout=log,
                               stderr=log))
    with Client(address, timeout=30) as c:
        c.wait_for_workers(2, timeout=60)
        workers = set(c.scheduler_info()["workers"])
    masses = [100 + 40 * i for i in range(20)]
    sweep = write_sweep(tmp_path, case1_sweep(3, masses))
    r = subprocess.run([BINARY, "sweep", sweep, "--out", tmp_path / "out", "--scheduler-file", scheduler_file,
                        "--no-plots"], capture_output=True, text=True, timeout=180)
    assert r.returncode == 0, r.stderr
    assert json.loads((tmp_path / "out" / "sweep.json").read_text())["scheduler"] == address
    import pandas as pd
    serial = flexsim.sweep(str(sweep), workers=0)
    df = pd.read_csv(tmp_path / "out" / "sweep.csv", float_precision="round_trip", keep_default_na=False,
                     na_values={c: ["nan"] for c in serial.columns if c not in ("message", "worker", "status")})
    assert len(df) == 20 and set(df["status"]) == {"ok"}
    assert set(df["worker"]) <= workers, (set(df["worker"]), workers)
    assert same_numbers(df, serial)


def test_a_worker_that_cannot_import_flexsim_fails_fast_and_says_why(tmp_path, processes):
    # a real `dask worker` whose PYTHONPATH lacks flexsim: it cannot unpickle a case's task, closes,
    # and the scheduler, without workers, would wait for ever (sweep.json left `running`)
    from distributed import Client

    address = f"tcp://127.0.0.1:{free_port()}"
    log = open(tmp_path / "dask.log", "w")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    processes.append(start(["/usr/bin/dask", "scheduler", "--host", "127.0.0.1", "--port", address.rsplit(":", 1)[1],
                            "--no-dashboard"], env=env, stdout=log, stderr=log, cwd=tmp_path))
    processes.append(start(["/usr/bin/dask", "worker", address, "--host", "127.0.0.1", "--nthreads", "1",
                            "--no-dashboard"], env=env, stdout=log, stderr=log, cwd=tmp_path))
    with Client(address, timeout=30) as c:
        c.wait_for_workers(1, timeout=60)
    sweep = write_sweep(tmp_path, case1_sweep(3, [100, 200]))
    t0 = time.monotonic()
    r = subprocess.run([BINARY, "sweep", sweep, "--out", tmp_path / "out", "--scheduler", address, "--no-plots"],
                       capture_output=True, text=True, timeout=120)
    wall = time.monotonic() - t0
    assert r.returncode == 1, r.stderr
    assert "1 of 1 Dask worker(s) cannot import flexsim" in r.stderr
    assert "ModuleNotFoundError: No module named 'flexsim'" in r.stderr
    info = json.loads((tmp_path / "out" / "sweep.json").read_text())
    assert info["state"] == "failed" and "No module named 'flexsim'" in info["reason"], info
    # the client's own start (Python, Dask, the build id) is most of it; the bound is for a loaded machine
    assert wall < 30, wall


def test_sigterm_leaves_the_sweep_interrupted_and_its_rows_kept(tmp_path):
    # the sweep's process alone, as `kill PID` or a batch system
    _, _, csv_path, code, err = signalled_after_two_rows(tmp_path, lambda pid: os.kill(pid, signal.SIGTERM))
    assert code == 143, err
    assert "interrupted by SIGTERM" in err
    info = json.loads((tmp_path / "out" / "sweep.json").read_text())
    assert info["state"] == "interrupted" and info["reason"] == "SIGTERM", info
    kept = rows(csv_path)
    assert 2 <= len(kept) < 10 and {r["status"] for r in kept} == {"ok"}
    assert info["totals"]["ok"] == len(kept)


def test_dask_s_own_log_is_kept_off_the_terminal_unless_asked_for(tmp_path):
    # a stale worker folder of a killed run: Dask purges it with an INFO line on stderr at each start
    space = tmp_path / "dask-worker-space"
    space.mkdir()
    (space / "worker-stale").mkdir()
    (space / "worker-stale.dirlock").write_text("")
    sweep = write_sweep(tmp_path, case1_sweep(1, [100]))
    env = dict(os.environ, DASK_TEMPORARY_DIRECTORY=str(tmp_path))
    env.pop("DASK_LOGGING__DISTRIBUTED", None)
    # and the port of Dask's HTTP server, 8787, taken (by another cluster): it warned "Port 8787 is
    # already in use" on stderr
    taken = socket.socket()
    try:
        taken.bind(("", 8787))
        taken.listen()
    except OSError:
        pass   # taken already
    with taken:
        quiet = subprocess.run([BINARY, "sweep", sweep, "--out", tmp_path / "quiet", "--workers", "1",
                                "--no-plots"], capture_output=True, text=True, timeout=120, env=env)
    assert quiet.returncode == 0, quiet.stderr
    assert not (space / "worker-stale").exists()                 # purged, silently
    assert quiet.stderr == "", quiet.stderr
    (space / "worker-stale").mkdir()
    (space / "worker-stale.dirlock").write_text("")
    told = subprocess.run([BINARY, "sweep", sweep, "--out", tmp_path / "told", "--workers", "1", "--no-plots",
                           "--dask-log"], capture_output=True, text=True, timeout=120, env=env)
    assert told.returncode == 0, told.stderr
    assert "distributed.diskutils - INFO - Found stale lock file and directory" in told.stderr


def test_a_cluster_left_without_workers_fails_the_sweep_not_a_wait_for_ever(tmp_path, processes):
    # one `dask worker --no-nanny` killed mid-sweep: nothing restarts it, and the scheduler would
    # hold the remaining cases for ever
    address = f"tcp://127.0.0.1:{free_port()}"
    env = dict(os.environ, PYTHONPATH=os.environ.get("PYTHONPATH", str(SOURCE / "build" / "python")))
    log = open(tmp_path / "dask.log", "w")
    processes.append(start(["/usr/bin/dask", "scheduler", "--host", "127.0.0.1", "--port", address.rsplit(":", 1)[1],
                            "--no-dashboard"], env=env, stdout=log, stderr=log))
    worker = start(["/usr/bin/dask", "worker", address, "--host", "127.0.0.1", "--nthreads", "1", "--no-nanny",
                    "--no-dashboard"], env=env, stdout=log, stderr=log)
    processes.append(worker)
    from distributed import Client
    with Client(address, timeout=30) as c:
        c.wait_for_workers(1, timeout=60)
    sweep = write_sweep(tmp_path, case1_sweep(60, [100, 150, 200, 250, 300, 400, 500, 600, 800, 1000]))
    p = start([BINARY, "sweep", sweep, "--out", tmp_path / "out", "--scheduler", address, "--no-plots",
               "--connect-timeout", "3"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    processes.append(p)
    csv_path = tmp_path / "out" / "sweep.csv"
    deadline = time.monotonic() + 90
    while not (csv_path.exists() and len(rows(csv_path)) >= 1) and time.monotonic() < deadline:
        time.sleep(0.05)
    os.killpg(worker.pid, signal.SIGKILL)
    killed = time.monotonic()
    out, err = p.communicate(timeout=90)
    assert p.returncode == 1, err
    assert "has had no worker for 3 s" in err
    assert time.monotonic() - killed < 3 + 10      # the bound, and the watch's polls on a loaded machine
    info = json.loads((tmp_path / "out" / "sweep.json").read_text())
    assert info["state"] == "failed" and "no worker" in info["reason"], info
    kept = rows(csv_path)
    assert 1 <= len(kept) < 10 and {r["status"] for r in kept} == {"ok"}
