"""flexsim installed like a library (ctest install_tree; docs/install.md).

    /usr/bin/python3 tests/install_tree.py BUILD SOURCE

Installs the build tree into a temporary prefix (`cmake --install`), moves it elsewhere (the
package must be relocatable), and from outside the source tree:
  - every public header of the build is in include/flexsim/, and the man page is there;
  - a small CMake project (tests/install_consumer) finds the package, builds against
    flexsim::scene, and runs case 1 for 20 s: its rows are the installed `flexsim run`'s
    timeseries.csv, byte for byte;
  - /usr/bin/python3 imports the installed Python package and its run gives the same rows;
  - the installed `flexsim sweep --help` finds the installed package by itself (no PYTHONPATH).
"""

import pathlib
import shutil
import sys
import tempfile
import time

from installed import clean_env, run

T_END = "20"   # s of case 1: ten output rows


def public_headers(source):
    roots = [source / "generated" / "include"] + sorted((source / "runtime").glob("*"))
    return sorted(h.name for root in roots for h in (root / "flexsim").glob("*.hpp"))


def check_layout(prefix, source):
    installed = sorted(h.name for h in (prefix / "include" / "flexsim").glob("*.hpp"))
    assert installed == public_headers(source), f"include/flexsim/ {installed} != the build's {public_headers(source)}"
    man = (prefix / "share" / "man" / "man1" / "flexsim.1").read_text()
    assert man.startswith(".TH FLEXSIM 1"), "share/man/man1/flexsim.1 is not a man page"
    for scene in ("case1.yaml", "case3.yaml"):
        assert (prefix / "share" / "flexsim" / "scenes" / scene).is_file(), f"share/flexsim/scenes/{scene} missing"


def check_consumer(prefix, source, tmp, reference_csv):
    build = tmp / "consumer"
    t0 = time.monotonic()
    run(["cmake", "-S", source / "tests" / "install_consumer", "-B", build, "-DCMAKE_BUILD_TYPE=Release",
         f"-DCMAKE_PREFIX_PATH={prefix}"], cwd=tmp, env=clean_env())
    run(["cmake", "--build", build], cwd=tmp, env=clean_env())
    print(f"consumer project configured and built in {time.monotonic() - t0:.1f} s")
    rows = run([build / "consumer", prefix / "share" / "flexsim" / "scenes" / "case1.yaml", T_END], cwd=tmp)
    assert rows == reference_csv, f"the consumer's rows differ from flexsim run's:\n{rows}\n--\n{reference_csv}"
    print(f"consumer: {len(rows.splitlines()) - 1} rows, the installed flexsim run's to the byte")


PYTHON_RUN = """
import sys, flexsim
print(flexsim.__file__)
res = flexsim.Simulation(flexsim.Scene.load(sys.argv[1])).run(t_end=float(sys.argv[2]))
print(",".join(res.columns))
for row in res.rows:
    print(",".join("%.15g" % v for v in row))
"""


def check_python(prefix, tmp, reference_csv):
    site = prefix / "lib" / "python3" / "dist-packages"
    out = run(["/usr/bin/python3", "-c", PYTHON_RUN, prefix / "share" / "flexsim" / "scenes" / "case1.yaml", T_END],
              cwd=tmp, env=clean_env(PYTHONPATH=str(site)))
    where, rows = out.split("\n", 1)
    assert pathlib.Path(where).is_relative_to(site), f"imported flexsim from {where}, not from {site}"
    assert rows == reference_csv, f"the installed Python package's rows differ from flexsim run's:\n{rows}\n--\n{reference_csv}"
    print(f"python: flexsim from {where}, the same rows")
    helptext = run([prefix / "bin" / "flexsim", "sweep", "--help"], cwd=tmp, env=clean_env())
    assert "usage: flexsim sweep" in helptext, helptext


KERNEL_SCENE = """name: five_modes
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 5
    alpha: {initial_deg: 0, mode: locked}
simulation: {t_end: 1, output_dt: 0.1}
"""


def check_kernels(prefix, tmp):
    """An installed flexsim builds a kernel on demand with its own generator and kernels' header
    (share/flexsim/codegen, include/), not the source tree's, wherever the tree was moved."""
    env = clean_env(FLEXSIM_KERNEL_CACHE=str(tmp / "kernel_cache"))
    for var in ("FLEXSIM_CODEGEN_DIR", "FLEXSIM_KERNEL_INCLUDE"):
        env.pop(var, None)
    listing = run([prefix / "bin" / "flexsim", "kernels", "list"], cwd=tmp, env=env)
    expected = f"generator {prefix / 'share' / 'flexsim' / 'codegen'}, kernels' header in {prefix / 'include'}"
    assert expected in listing, f"flexsim kernels list: {listing!r}, expected {expected!r}"
    scene = tmp / "five_modes.yaml"
    scene.write_text(KERNEL_SCENE)
    t0 = time.monotonic()
    run([prefix / "bin" / "flexsim", "kernels", "build", scene], cwd=tmp, env=env)
    print(f"kernels: unit_s5_r0_fixed built on demand from the installed generator in {time.monotonic() - t0:.1f} s")
    run([prefix / "bin" / "flexsim", "run", scene, "--out", tmp / "five_modes"], cwd=tmp, env=env)


def main():
    build, source = (pathlib.Path(a).resolve() for a in sys.argv[1:3])
    with tempfile.TemporaryDirectory(prefix="flexsim_install_") as tmp:
        tmp = pathlib.Path(tmp)
        t0 = time.monotonic()
        run(["cmake", "--install", build, "--prefix", tmp / "staged"])
        print(f"installed in {time.monotonic() - t0:.1f} s")
        prefix = tmp / "moved" / "prefix"   # relocatable: nothing may point at where it was installed
        prefix.parent.mkdir()
        shutil.move(tmp / "staged", prefix)
        check_layout(prefix, source)
        run([prefix / "bin" / "flexsim", "run", prefix / "share" / "flexsim" / "scenes" / "case1.yaml",
             "--out", tmp / "case1", "--t-end", T_END], cwd=tmp, env=clean_env())
        reference_csv = (tmp / "case1" / "timeseries.csv").read_text()
        check_consumer(prefix, source, tmp, reference_csv)
        check_python(prefix, tmp, reference_csv)
        check_kernels(prefix, tmp)
    print("install_tree: ok")


if __name__ == "__main__":
    main()
