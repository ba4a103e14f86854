#!/usr/bin/env python3
"""Mutated copies of configs/*.yaml through `ttlab validate`: counts how each run ended.

Each mutant is one config with a few byte flips, a cut or a splice with another config, written
next to the originals' folder layout (so relative model paths still resolve). A run must end with
exit 0 (it parses) or 2 (a located config error); a signal, a timeout, another exit code or an
uncaught-exception text is a finding, and its input is kept in --keep.

  tests/fuzz/mutate_configs.py --ttlab build/bin/ttlab --count 300 --seed 1 [--keep DIR]
"""
import argparse
import glob
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile

LOCATED = re.compile(r"^ttlab: .*:\d+:\d+: |^ttlab: [^:]+: ", re.M)


def mutate(rng, text, others):
    data = bytearray(text)
    kind = rng.choice(["flip", "cut", "splice", "dup"])
    if kind == "flip" or not data:
        for _ in range(rng.randint(1, 4)):
            if not data:
                break
            i = rng.randrange(len(data))
            data[i] = rng.choice([ord(c) for c in ".:-[]{},\"'#&*!|>% \n\t0123456789ae"] +
                                 [rng.randrange(256)])
    elif kind == "cut":
        a = rng.randrange(len(data))
        b = min(len(data), a + rng.randint(1, 80))
        del data[a:b]
    elif kind == "splice":
        other = rng.choice(others)
        a = rng.randrange(len(data) + 1)
        b = rng.randrange(len(other) + 1)
        data = data[:a] + other[b:b + rng.randint(1, 200)] + data[a:]
    else:
        lines = data.split(b"\n")
        i = rng.randrange(len(lines))
        lines.insert(rng.randrange(len(lines) + 1), lines[i])
        data = bytearray(b"\n".join(lines))
    return bytes(data), kind


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ttlab", required=True)
    ap.add_argument("--configs", default=os.path.join(os.path.dirname(__file__), "../../configs"))
    ap.add_argument("--count", type=int, default=300)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=30.0)
    ap.add_argument("--keep", help="folder for the inputs of findings")
    args = ap.parse_args()
    sources = sorted(glob.glob(os.path.join(args.configs, "*.yaml")))
    texts = [open(p, "rb").read() for p in sources]
    rng = random.Random(args.seed)
    tally = {}
    findings = []
    work = tempfile.mkdtemp(prefix="ttlab_mutants_", dir=os.path.dirname(os.path.abspath(sources[0])))
    try:
        for n in range(args.count):
            i = rng.randrange(len(sources))
            data, kind = mutate(rng, texts[i], texts)
            path = os.path.join(work, "m%04d_%s" % (n, os.path.basename(sources[i])))
            with open(path, "wb") as f:
                f.write(data)
            try:
                r = subprocess.run([args.ttlab, "validate", path], capture_output=True,
                                   timeout=args.timeout)
                code = r.returncode
                err = r.stderr.decode(errors="replace")
            except subprocess.TimeoutExpired:
                code, err = "timeout", ""
            if code == 0:
                outcome = "ok"
            elif code == 2 and LOCATED.search(err) and "terminate called" not in err:
                outcome = "located error (exit 2)"
            elif isinstance(code, int) and code < 0:
                outcome = "signal %d" % -code
            else:
                outcome = "other (%s)" % code
            tally[outcome] = tally.get(outcome, 0) + 1
            if outcome not in ("ok", "located error (exit 2)"):
                findings.append((path, kind, outcome, err.strip().splitlines()[-1:] or [""]))
                if args.keep:
                    os.makedirs(args.keep, exist_ok=True)
                    shutil.copy(path, args.keep)
    finally:
        shutil.rmtree(work)
    for outcome, count in sorted(tally.items()):
        print("%-28s %d" % (outcome, count))
    for path, kind, outcome, last in findings:
        print("finding: %s (%s): %s: %s" % (os.path.basename(path), kind, outcome, last[0][:160]))
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
