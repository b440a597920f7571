"""``python3 -m flexsim sweep SWEEP.yaml --out DIR ...``: the commands written in Python (what
``flexsim sweep`` runs)."""

import sys

from .sweeps import main

if __name__ == "__main__":
    if len(sys.argv) < 2 or sys.argv[1] != "sweep":
        print("usage: python3 -m flexsim sweep SWEEP.yaml --out DIR [--workers N] [--scheduler ADDRESS]",
              file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[2:]))
