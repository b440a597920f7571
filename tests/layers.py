#!/usr/bin/python3
"""The runtime's layers (README "How it is built", docs/architecture.md):

    dynamics, io <- plant <- integration, analysis <- run <- scene <- cli

(plant, integration, analysis and run are the simulation layer's rooms).  The include roots of the
CMake targets already refuse a flexsim header of a higher layer; this check refuses the
third-party headers of a higher layer too, which live in /usr/include where no include path can
hide them: SUNDIALS only in integration/'s sources and private headers (the method families,
serial_ops), never in a public flexsim/ header; yaml-cpp only in scene/.

    /usr/bin/python3 tests/layers.py SOURCE_DIR       (exit 1 and the offending lines)
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
# layer -> (flexsim layers it may include, third-party prefixes it may include)
SUNDIALS = ("arkode/", "cvode/", "nvector/", "sundials/", "sunlinsol/", "sunmatrix/")
SIMULATION = {"dynamics", "io", "plant", "integration", "analysis", "run"}
ALLOWED = {
    "dynamics": ({"dynamics"}, ()),
    "io": ({"io"}, ()),
    "plant": ({"dynamics", "plant"}, ()),
    "integration": ({"dynamics", "plant", "integration"}, SUNDIALS),
    "analysis": ({"dynamics", "io", "plant", "analysis"}, ()),
    "run": (SIMULATION, ()),
    "scene": (SIMULATION | {"scene"}, ("yaml-cpp/",)),
    "cli": (SIMULATION | {"scene", "cli"}, ()),
}
FOREIGN = SUNDIALS + ("yaml-cpp/",)
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]')

headers = {}   # "flexsim/NAME.hpp" -> layer
for layer in ALLOWED:
    for h in (ROOT / "runtime" / layer / "flexsim").rglob("*.hpp"):   # flexsim/spatial/ too
        headers["flexsim/" + h.relative_to(ROOT / "runtime" / layer / "flexsim").as_posix()] = layer

bad = []
for layer, (layers, third_party) in ALLOWED.items():
    for f in sorted((ROOT / "runtime" / layer).rglob("*.[ch]pp")):
        is_header = f.parent.name == "flexsim"
        for n, line in enumerate(f.read_text().splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            inc = m.group(1)
            if inc in headers and headers[inc] not in layers:
                bad.append(f"{f}:{n}: {layer} includes {inc} of the {headers[inc]} layer")
            # third-party headers of a higher layer; a public header never includes SUNDIALS
            if inc.startswith(FOREIGN) and (not inc.startswith(third_party) or is_header):
                bad.append(f"{f}:{n}: {layer} includes {inc}")
# every source file is named in its room's row of the README's table ("How it is built")
readme = (ROOT / "README.md").read_text()
for layer in ALLOWED:
    row = next((l for l in readme.splitlines() if l.startswith(f"| `runtime/{layer}/`")), None)
    if row is None:
        bad.append(f"README.md: no row for runtime/{layer}/ in the table of rooms")
        continue
    for f in sorted((ROOT / "runtime" / layer).rglob("*.cpp")):   # spatial/model.cpp by its path in the room
        name = f.relative_to(ROOT / "runtime" / layer).as_posix()
        if f"`{name}`" not in row:
            bad.append(f"README.md: runtime/{layer}/{name} is not named in its room's row")
if bad:
    print("\n".join(bad))
    sys.exit(1)
print(f"layers ok: {len(headers)} headers in {len(ALLOWED)} layers")
