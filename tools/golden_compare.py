#!/usr/bin/env python3
"""Golden runs (scripts/golden-runs.sh): digests of bench JSONL runs, and their comparison.

  golden_compare.py --digest RUNS.jsonl    one line per run: planner, store, scenario, seed, status,
                                           iterations, tree nodes, SHA-256 of the path (TSV on stdout)
  golden_compare.py A/digest.tsv B/digest.tsv
                                           the runs whose outcome differs; exit 1 when any does
"""
import hashlib
import json
import sys


def digest(runs_file):
    rows = []
    with open(runs_file) as f:
        for line in f:
            r = json.loads(line)
            path = json.dumps(r["path"], separators=(",", ":"))
            store = r.get("params", {}).get("store", "-")
            # The scenario by its folder and file (2018b and 2020a hold files of one benchmark id).
            scenario = "/".join(r["scenario"].split("/")[-2:])
            rows.append("\t".join([r["planner"], str(store), scenario, str(r["seed"]), r["status"],
                                   str(r["iterations"]), str(r["tree_nodes"]),
                                   hashlib.sha256(path.encode()).hexdigest()]))
    return sorted(rows)


def load(tsv):
    out = {}
    with open(tsv) as f:
        for line in f:
            cols = line.rstrip("\n").split("\t")
            out[tuple(cols[:4])] = cols[4:]
    return out


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "--digest":
        print("\n".join(digest(sys.argv[2])))
        return 0
    if len(sys.argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    a, b = load(sys.argv[1]), load(sys.argv[2])
    differ = 0
    for key in sorted(set(a) | set(b)):
        if a.get(key) != b.get(key):
            differ += 1
            print(" ".join(key), ":", a.get(key), "->", b.get(key))
    print(f"golden_compare: {len(a)} runs before, {len(b)} after, {differ} differ")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
