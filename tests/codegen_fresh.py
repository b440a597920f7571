#!/usr/bin/python3
"""Freshness of generated/: regenerate into a temporary folder and compare byte for byte.

Usage: codegen_fresh.py SOURCE_DIR.  Fails, printing a diff and the update command, when a
committed kernel differs from what codegen/ now produces (SymForce's compare_or_update).
"""
import difflib
import filecmp
import os
import subprocess
import sys
import tempfile


def main():
    src = os.path.abspath(sys.argv[1])
    committed = os.path.join(src, 'generated')
    with open(os.path.join(committed, 'src', 'registry.cpp'), encoding='utf-8') as fh:
        header = fh.read(600)
    # regenerate with the arguments recorded in the committed preamble
    args = header.split('(/usr/bin/python3 codegen/generate.py', 1)[1].split(')')[0].split()
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, 'generated')
        i = args.index('--out')
        args[i + 1] = out
        env = dict(os.environ, PYTHONHASHSEED='0')
        subprocess.run(['/usr/bin/python3', os.path.join(src, 'codegen', 'generate.py')] + args + ['--jobs', '2'],
                       check=True, env=env)
        bad = []
        for root, _, files in os.walk(out):
            for name in files:
                rel = os.path.relpath(os.path.join(root, name), out)
                mine = os.path.join(committed, rel)
                if not os.path.exists(mine) or not filecmp.cmp(mine, os.path.join(root, name), shallow=False):
                    bad.append(rel)
        for root, _, files in os.walk(committed):
            for name in files:
                rel = os.path.relpath(os.path.join(root, name), committed)
                if not os.path.exists(os.path.join(out, rel)):
                    bad.append(rel + ' (stale: no longer generated)')
        if bad:
            for rel in bad[:5]:
                a = os.path.join(committed, rel)
                b = os.path.join(out, rel)
                if os.path.exists(a) and os.path.exists(b):
                    with open(a, encoding='utf-8') as fa, open(b, encoding='utf-8') as fb:
                        sys.stdout.writelines(list(difflib.unified_diff(fa.readlines(), fb.readlines(),
                                                                        'committed/' + rel, 'fresh/' + rel))[:60])
            print(f"\n{len(bad)} generated file(s) differ from a fresh generation: {bad[:10]}")
            print("Regenerate and commit: make generate")
            return 1
    print("generated/ is fresh")
    return 0


if __name__ == '__main__':
    sys.exit(main())
