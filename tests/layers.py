#!/usr/bin/python3
"""The runtime's layers (README "How it is built", docs/architecture.md):

    dynamics, io <- plant <- integration, analysis <- run <- scene <- cli

(plant, integration, analysis and run are the simulation layer's rooms).  The include roots of the
CMake targets already refuse a flexsim header of a higher layer; this check refuses the
third-party headers of a higher layer too, which live in /usr/include where no include path can
hide them: SUNDIALS only in integration/'s sources and private headers (the method families,
serial_ops), never in a public flexsim/ header; yaml-cpp only in scene/; the JSON library
(nlohmann-json, flexsim/json.hpp) only where io's headers are seen: io, analysis, run, scene, cli.
And no include cycle between two files of the runtime (NAME.cpp with flexsim/NAME.hpp).

    /usr/bin/python3 tests/layers.py SOURCE_DIR       (exit 1 and the offending lines)
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
# layer -> (flexsim layers it may include, third-party prefixes it may include)
SUNDIALS = ("arkode/", "cvode/", "nvector/", "sundials/", "sunlinsol/", "sunmatrix/")
JSON = ("nlohmann/",)   # header-only, and in public headers too (flexsim/json.hpp)
SIMULATION = {"dynamics", "io", "plant", "integration", "analysis", "run"}
ALLOWED = {
    "dynamics": ({"dynamics"}, ()),
    "io": ({"io"}, JSON),
    "plant": ({"dynamics", "plant"}, ()),
    "integration": ({"dynamics", "plant", "integration"}, SUNDIALS),
    "analysis": ({"dynamics", "io", "plant", "analysis"}, JSON),
    "run": (SIMULATION, JSON),
    "scene": (SIMULATION | {"scene"}, ("yaml-cpp/",) + JSON),
    "cli": (SIMULATION | {"scene", "cli"}, JSON),
}
FOREIGN = SUNDIALS + ("yaml-cpp/",) + JSON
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
            if inc.startswith(FOREIGN) and (not inc.startswith(third_party) or (is_header and not inc.startswith(JSON))):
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
# no include cycle between a room's files: a file NAME.cpp with its header flexsim/NAME.hpp is one
# node, its includes of the others' headers its edges (run.cpp and error_estimate.cpp were one)
nodes = {f.stem: (f, f.parent / "flexsim" / (f.stem + ".hpp")) for f in (ROOT / "runtime").glob("*/*.cpp")
         if (f.parent / "flexsim" / (f.stem + ".hpp")).exists()}
edges = {n: {m.group(1)[len("flexsim/"):-len(".hpp")] for f in files for m in map(INCLUDE.match, f.read_text().splitlines())
             if m and m.group(1).startswith("flexsim/")} & (nodes.keys() - {n}) for n, files in nodes.items()}
for start in sorted(nodes):
    paths = [[start]]
    while paths:
        path = paths.pop()
        if start in edges[path[-1]]:
            bad.append("include cycle: " + " -> ".join(f"{n}.cpp" for n in path + [start]))
            break
        paths += [path + [n] for n in edges[path[-1]] if n not in path]
if bad:
    print("\n".join(bad))
    sys.exit(1)
print(f"layers ok: {len(headers)} headers in {len(ALLOWED)} layers")
