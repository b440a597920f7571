"""pip install of the Python module into a virtual environment (ctest pip_venv; docs/install.md).

    /usr/bin/python3 tests/pip_venv.py BUILD SOURCE

Makes a venv with --system-site-packages from Debian's /usr/bin/python3 in a temporary folder,
pip-installs SOURCE into it without a package index (`--no-index --no-build-isolation`; setup.py
builds the module in BUILD, already built, so nothing is compiled again), and from another folder:
  - `import flexsim` is the venv's, with the files `cmake --install --component python` installs;
  - a 20 s run of case 1 gives the rows the build tree's module gives.
"""

import pathlib
import sys
import tempfile
import time

from installed import clean_env, run

T_END = "20"   # s of case 1

PYTHON_RUN = """
import sys, flexsim
print(flexsim.__file__)
res = flexsim.Simulation(flexsim.Scene.load(sys.argv[1])).run(t_end=float(sys.argv[2]))
print(",".join(res.columns))
for row in res.rows:
    print(",".join("%.15g" % v for v in row))
"""


def package_files(folder):
    return sorted(p.name for p in folder.iterdir() if p.name != "__pycache__")


def main():
    build, source = (pathlib.Path(a).resolve() for a in sys.argv[1:3])
    scene = source / "scenes" / "case1.yaml"
    with tempfile.TemporaryDirectory(prefix="flexsim_pip_") as tmp:
        tmp = pathlib.Path(tmp)
        elsewhere = tmp / "elsewhere"
        elsewhere.mkdir()
        t0 = time.monotonic()
        run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", tmp / "venv"], env=clean_env())
        t1 = time.monotonic()
        run([tmp / "venv" / "bin" / "python", "-m", "pip", "install", "--no-index", "--no-build-isolation", source],
            cwd=elsewhere, env=clean_env(FLEXSIM_BUILD_DIR=str(build)))
        print(f"venv made in {t1 - t0:.1f} s, flexsim pip-installed in {time.monotonic() - t1:.1f} s")
        out = run([tmp / "venv" / "bin" / "python", "-c", PYTHON_RUN, scene, T_END], cwd=elsewhere, env=clean_env())
        where, rows = out.split("\n", 1)
        installed = pathlib.Path(where).parent
        assert installed.is_relative_to(tmp / "venv"), f"import flexsim found {where}, not the venv's"
        run(["cmake", "--install", build, "--component", "python", "--prefix", tmp / "cmake"])
        cmake_installed = next((tmp / "cmake").glob("**/flexsim"))
        assert package_files(installed) == package_files(cmake_installed), \
            f"pip installed {package_files(installed)}, cmake --install {package_files(cmake_installed)}"
        expected = run(["/usr/bin/python3", "-c", PYTHON_RUN, scene, T_END], cwd=elsewhere,
                       env=clean_env(PYTHONPATH=str(build / "python"))).split("\n", 1)[1]
        assert rows == expected, f"the venv's module gives other rows than the build's:\n{rows}\n--\n{expected}"
        print(f"import flexsim: {where}, its files cmake --install's, the build's rows")
    print("pip_venv: ok")


if __name__ == "__main__":
    main()
