"""``python3 -m flexsim sweep SWEEP.yaml --out DIR ...`` and ``python3 -m flexsim animate DIR --out
FILE``: the commands written in Python (what ``flexsim sweep`` and ``flexsim animate`` run)."""

import sys

if __name__ == "__main__":
    if len(sys.argv) >= 2 and sys.argv[1] == "sweep":
        from .sweeps import main
    elif len(sys.argv) >= 2 and sys.argv[1] == "animate":
        from .animate import main
    else:
        print("usage: python3 -m flexsim sweep SWEEP.yaml --out DIR [--workers N] [--scheduler ADDRESS]\n"
              "       python3 -m flexsim animate DIR --out FILE.gif|.mp4 [--magnify M] [--duration S] [--fps N]",
              file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[2:]))
