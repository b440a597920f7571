"""The Debian package (ctest deb_package; make deb; docs/install.md).

    /usr/bin/python3 tests/deb_package.py BUILD

Packs the build tree with CPack's DEB generator into a temporary folder, then:
  - apt-get resolves its installation (`apt-get install --simulate ./flexsim_*.deb`);
  - the Python package lands in a folder on Debian's /usr/bin/python3's own sys.path, so that
    `import flexsim` works from any folder once installed;
  - unpacked into a temporary root (`dpkg -x`), the installed files alone do a demo's work:
    `flexsim run` of the packaged case 1, `flexsim view` of its folder, the Python package's run of
    the same scene (the same rows) and `flexsim sweep --help`, which finds the package itself.
"""

import pathlib
import sys
import tempfile
import time

from installed import clean_env, run

T_END = "20"   # s of case 1


def pack(build, tmp):
    t0 = time.monotonic()
    run(["cpack", "--config", build / "CPackConfig.cmake", "-B", tmp / "pack"], cwd=tmp)
    debs = sorted((tmp / "pack").glob("flexsim_*.deb"))
    assert len(debs) == 1, f"cpack made {debs}, not one flexsim_*.deb"
    print(f"{debs[0].name} packed in {time.monotonic() - t0:.1f} s")
    return debs[0]


def check_python_dir(root):
    """The folder of the packaged Python package must be one /usr/bin/python3 searches by itself."""
    inits = list(root.glob("usr/**/flexsim/__init__.py"))
    assert len(inits) == 1, f"the package holds {inits}, not one flexsim/__init__.py"
    site = "/" + str(inits[0].parent.parent.relative_to(root))
    path = run(["/usr/bin/python3", "-c", "import sys; print('\\n'.join(sys.path))"], env=clean_env()).split()
    assert site in path, f"the package installs flexsim into {site}, which /usr/bin/python3 does not search: {path}"
    return site


PYTHON_RUN = """
import sys, flexsim
res = flexsim.Simulation(flexsim.Scene.load(sys.argv[1])).run(t_end=float(sys.argv[2]))
print(",".join(res.columns))
for row in res.rows:
    print(",".join("%.15g" % v for v in row))
"""


def smoke_run(root, site, tmp):
    """A demo's work from the unpacked files (the paths of an installed package under root)."""
    flexsim, scene = root / "usr" / "bin" / "flexsim", root / "usr" / "share" / "flexsim" / "scenes" / "case1.yaml"
    run([flexsim, "run", scene, "--out", tmp / "case1", "--t-end", T_END], cwd=tmp, env=clean_env())
    run([flexsim, "view", tmp / "case1"], cwd=tmp, env=clean_env())
    assert (tmp / "case1" / "view.html").stat().st_size > 0, "flexsim view wrote no view.html"
    csv = (tmp / "case1" / "timeseries.csv").read_text()
    rows = run(["/usr/bin/python3", "-c", PYTHON_RUN, scene, T_END], cwd=tmp,
               env=clean_env(PYTHONPATH=str(root / site.lstrip("/"))))
    assert rows == csv, f"the packaged Python module's rows differ from the packaged flexsim run's:\n{rows}\n--\n{csv}"
    helptext = run([flexsim, "sweep", "--help"], cwd=tmp, env=clean_env())
    assert "usage: flexsim sweep" in helptext, helptext
    print(f"unpacked: flexsim run ({len(csv.splitlines()) - 1} rows), view, the Python run (the same rows), sweep --help")


def main():
    build = pathlib.Path(sys.argv[1]).resolve()
    with tempfile.TemporaryDirectory(prefix="flexsim_deb_") as tmp:
        tmp = pathlib.Path(tmp)
        deb = pack(build, tmp)
        depends = run(["dpkg-deb", "--field", deb, "Depends"])
        print(f"Depends: {depends.strip()}")
        run(["apt-get", "install", "--simulate", "-qq", f"./{deb.name}"], cwd=deb.parent)
        root = tmp / "root"
        run(["dpkg", "-x", deb, root])
        site = check_python_dir(root)
        smoke_run(root, site, tmp)
    print("deb_package: ok")


if __name__ == "__main__":
    main()
