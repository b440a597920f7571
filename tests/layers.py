#!/usr/bin/python3
"""The runtime's layers (README "How it is built"): dynamics <- simulation <- scene <- cli.

The include roots of the CMake targets already refuse a flexsim header of a higher layer; this
check refuses the third-party headers of a higher layer too, which live in /usr/include where no
include path can hide them: SUNDIALS only in simulation/'s sources and private headers (the
integrator's families, serial_ops), never in a public flexsim/ header; yaml-cpp only in scene/.

    /usr/bin/python3 tests/layers.py SOURCE_DIR       (exit 1 and the offending lines)
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
# layer -> (flexsim layers it may include, third-party prefixes it may include)
SUNDIALS = ("arkode/", "cvode/", "nvector/", "sundials/", "sunlinsol/", "sunmatrix/")
ALLOWED = {
    "dynamics": ({"dynamics"}, ()),
    "simulation": ({"dynamics", "simulation"}, SUNDIALS),
    "scene": ({"dynamics", "simulation", "scene"}, ("yaml-cpp/",)),
    "cli": ({"dynamics", "simulation", "scene", "cli"}, ()),
}
FOREIGN = SUNDIALS + ("yaml-cpp/",)
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]')

headers = {}   # "flexsim/NAME.hpp" -> layer
for layer in ALLOWED:
    for h in (ROOT / "runtime" / layer / "flexsim").glob("*.hpp"):
        headers["flexsim/" + h.name] = layer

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
if bad:
    print("\n".join(bad))
    sys.exit(1)
print(f"layers ok: {len(headers)} headers in {len(ALLOWED)} layers")
