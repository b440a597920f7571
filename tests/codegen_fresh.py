#!/usr/bin/python3
"""Freshness of generated/.

    codegen_fresh.py SOURCE_DIR           quick (seconds): generated/catalogue.json against the
                                          generator's inputs now and the files committed
    codegen_fresh.py SOURCE_DIR --full    regenerate into a temporary folder, compare byte for byte

The quick check fails when codegen/ (a .py file or a template), the tools' versions or the
arguments differ from those the catalogue was generated from (the recorded input hash), when a
committed file differs from the output hash recorded for it (an edit by hand), or when a file is
missing or stale.  It trusts that the generator is deterministic given its inputs, which the full
check (ctest label `full`, CI) verifies.  Either prints the update command on failure.
"""
import difflib
import filecmp
import hashlib
import json
import os
import subprocess
import sys
import tempfile


def files_under(folder):
    out = []
    for root, _, files in os.walk(folder):
        for name in files:
            out.append(os.path.relpath(os.path.join(root, name), folder).replace(os.sep, '/'))
    return sorted(out)


def quick(src, committed):
    sys.path.insert(0, os.path.join(src, 'codegen'))
    import generate   # noqa: E402  (the generator's own fingerprint of its inputs)
    with open(os.path.join(committed, 'catalogue.json'), encoding='utf-8') as fh:
        record = json.load(fh)
    now = generate.fingerprint(record['command'])
    problems = []
    if now['inputs'] != record['inputs']:
        problems.append(f"the generator's inputs changed since generation (codegen/*.py, templates or tools: "
                        f"{now['tools']}; recorded {record['tools']})")
    for rel in files_under(committed):
        if rel == 'catalogue.json':
            continue
        if rel not in record['outputs']:
            problems.append(f"{rel}: stale (not generated)")
            continue
        with open(os.path.join(committed, rel), 'rb') as fh:
            if hashlib.sha256(fh.read()).hexdigest() != record['outputs'][rel]:
                problems.append(f"{rel}: differs from what the generator wrote (edited by hand?)")
    for rel in record['outputs']:
        if not os.path.exists(os.path.join(committed, rel)):
            problems.append(f"{rel}: missing")
    return record['command'], problems


def full(src, committed, command):
    args = command.split('codegen/generate.py', 1)[1].split()
    problems = []
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, 'generated')
        args[args.index('--out') + 1] = out
        env = dict(os.environ, PYTHONHASHSEED='0')
        subprocess.run(['/usr/bin/python3', os.path.join(src, 'codegen', 'generate.py')] + args + ['--jobs', '2'],
                       check=True, env=env)
        mine, fresh = set(files_under(committed)), set(files_under(out))
        for rel in sorted(mine | fresh):
            a, b = os.path.join(committed, rel), os.path.join(out, rel)
            if rel not in fresh:
                problems.append(f"{rel}: stale (no longer generated)")
            elif rel not in mine:
                problems.append(f"{rel}: missing")
            elif not filecmp.cmp(a, b, shallow=False):
                problems.append(f"{rel}: differs from a fresh generation")
                if len(problems) <= 5:
                    with open(a, encoding='utf-8') as fa, open(b, encoding='utf-8') as fb:
                        sys.stdout.writelines(list(difflib.unified_diff(fa.readlines(), fb.readlines(),
                                                                        'committed/' + rel, 'fresh/' + rel))[:60])
    return problems


def main():
    src = os.path.abspath(sys.argv[1])
    committed = os.path.join(src, 'generated')
    command, problems = quick(src, committed)
    if not problems and '--full' in sys.argv[2:]:
        problems = full(src, committed, command)
    make = command.replace('/usr/bin/python3 codegen/generate.py --out generated --modes ', 'make generate MODES=') \
                  .replace(' --long ', ' LONG=')
    if problems:
        for p in problems[:20]:
            print(p)
        print(f"\n{len(problems)} problem(s): generated/ is not what codegen/ makes.  Regenerate and commit: {make}")
        return 1
    print("generated/ is fresh" + (" (full regeneration)" if '--full' in sys.argv[2:] else
                                   " (input and output hashes; --full regenerates)"))
    return 0


if __name__ == '__main__':
    sys.exit(main())
