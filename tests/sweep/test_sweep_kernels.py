"""A sweep on two Dask worker processes over a scene beyond the catalogue (a fixed unit with 5
transverse modes): the client and the workers share one fresh kernel cache folder; the shape set
is built once there (the entry's lock, runtime/dynamics/kernel_provider.cpp) and every case runs."""

import flexsim

SCENE = {"environment": {"type": "ground", "gravity": "none"},
         "units": [{"slewing": {"mass": 200, "length": 7.5, "EI": 5.5e5}, "modes": 5,
                    "alpha": {"initial_deg": 0, "mode": "locked"},
                    "deflection": {"initial": [0.05, 0, 0, 0, 0]}}],
         "simulation": {"t_end": 0.2, "output_dt": 0.1, "integrator": "bdf", "rtol": 1e-8}}


def test_workers_share_the_kernel_cache(tmp_path, monkeypatch, capfd):
    cache = tmp_path / "kernels"
    monkeypatch.setenv("FLEXSIM_KERNEL_CACHE", str(cache))   # before the cluster's processes start
    spec = {"scene": SCENE, "grid": {"units[0].slewing.mass": [150, 200, 250, 300]},
            "metrics": {"final_tip": "final(tip_defl_1)"}}
    df = flexsim.sweep(spec, workers=2)
    assert list(df["status"]) == ["ok"] * 4, df["message"].tolist()
    assert df["final_tip"].nunique() == 4   # the mass changes the motion
    entries = [p.name for p in cache.iterdir() if p.is_dir() and p.name.startswith("unit_s5_r0_fixed-")]
    assert len(entries) == 1, entries
    assert capfd.readouterr().err.count("flexsim kernels: unit_s5_r0_fixed: building it into") == 1
