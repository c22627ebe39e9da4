#!/usr/bin/env python3
"""Logic depth of a synthesized morton_store netlist, per pipeline stage (docs/hardware.md, "Synthesis").

Reads the JSON netlist `yosys write_json` wrote after technology mapping to a gate library (every
combinational cell one gate), and counts gate levels on the longest path into each group of
endpoints. Paths start at module inputs, register outputs and memory read data (the data array is an
SRAM macro: its read is an access of its own, so its output starts a path and its address ends one);
they end at register inputs (D, enable, reset), memory inputs and module outputs. Endpoints are grouped
by the register's (or memory's) name, without bit indices.

  depth.py NETLIST.json [--json OUT.json]

Prints, per group, the depth of its longest path, and the stages:
  stage 1 (match and select): the CAM's own registers: tags, valid bits, LRU ranks, the line count,
          and the stage-1/stage-2 pipeline registers s2_*;
  match:  the depth at which the hit signal is ready (the tag compare and the OR of the match lines);
  stage 2 (line access): the response registers d_* and the data array's write port.
The read ports of the data array take their address at the end of stage 1 (yosys merges the s2_slot
register into them: a synchronous read, as an SRAM macro's); they count to stage 1.
"""
import argparse
import json
import re
import sys
from collections import defaultdict

GATE_INPUTS = {"A", "B", "C", "D", "S"}
FF_INPUT_PORTS = {"D", "E", "R", "S", "EN", "SRST", "ARST", "CE"}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("netlist")
    ap.add_argument("--json")
    ap.add_argument("--path", help="print the named nets on the longest path into this endpoint group")
    args = ap.parse_args()
    doc = json.load(open(args.netlist))
    mod = doc["modules"]["morton_store"]

    # bit -> a readable name (the public net names first)
    name_of = {}
    for name, n in sorted(mod["netnames"].items(), key=lambda kv: kv[1].get("hide_name", 0)):
        base = re.sub(r"\[\d+\]$", "", name.lstrip("\\"))
        for b in n["bits"]:
            if isinstance(b, int) and b not in name_of:
                name_of[b] = base

    driver = {}  # bit -> gate cell index
    gates = []  # (inputs, outputs)
    sources = set()
    sinks = defaultdict(set)  # group -> bits
    for cname, c in mod["cells"].items():
        t = c["type"]
        conns = c["connections"]
        dirs = c.get("port_directions", {})
        if t.startswith("$_") and "DFF" not in t and "DLATCH" not in t:
            ins = [b for p, bits in conns.items() if dirs.get(p) == "input" for b in bits if isinstance(b, int)]
            outs = [b for p, bits in conns.items() if dirs.get(p) == "output" for b in bits if isinstance(b, int)]
            for b in outs:
                driver[b] = len(gates)
            gates.append((ins, outs))
        elif "DFF" in t or "DLATCH" in t:
            q = [b for b in conns.get("Q", []) if isinstance(b, int)]
            group = name_of.get(q[0], cname) if q else cname
            for b in q:
                sources.add(b)
            for p, bits in conns.items():
                if p in FF_INPUT_PORTS or (dirs.get(p) == "input" and p not in ("C", "CLK")):
                    for b in bits:
                        if isinstance(b, int):
                            sinks[group].add(b)
        elif t.startswith("$mem"):
            memid = c.get("parameters", {}).get("MEMID", cname).lstrip("\\")
            for p, bits in conns.items():
                if dirs.get(p) == "output":
                    sources.update(b for b in bits if isinstance(b, int))
                elif p.startswith("RD_") and not p.endswith("CLK"):
                    # a read port: its address (registered into the port: a synchronous read) is where
                    # stage 1 ends
                    sinks["memrd:" + memid].update(b for b in bits if isinstance(b, int))
                elif not p.endswith("CLK"):
                    sinks["memwr:" + memid].update(b for b in bits if isinstance(b, int))
        else:
            sys.exit(f"depth.py: unexpected cell type {t} (map to gates first)")
    for pname, p in mod["ports"].items():
        bits = [b for b in p["bits"] if isinstance(b, int)]
        if p["direction"] == "input":
            sources.update(bits)
        else:
            sinks["out:" + pname].update(bits)

    # Longest path (in gates) to every bit: memoized DFS over the driving gates.
    sys.setrecursionlimit(1_000_000)
    depth = {}

    def d(bit):
        if bit in depth:
            return depth[bit]
        g = driver.get(bit)
        if g is None:
            depth[bit] = 0  # a source, a constant, or undriven
            return 0
        depth[bit] = -1  # cycle guard
        ins, _ = gates[g]
        v = 1 + max((d(b) for b in ins), default=0)
        depth[bit] = v
        return v

    groups = {g: max((d(b) for b in bits), default=0) for g, bits in sinks.items()}
    hit_bits = [b for b, n in name_of.items() if n == "hit"]
    match_depth = max((d(b) for b in hit_bits), default=None)
    stage1_groups = [g for g in groups if re.match(r"^(tags|valid|rank|used|s2_|memrd:)", g)]
    stage2_groups = [g for g in groups if re.match(r"^(d_|out_valid|memwr:)", g)]
    result = {
        "gates": len(gates),
        "match_depth": match_depth,
        "stage1_depth": max((groups[g] for g in stage1_groups), default=0),
        "stage2_depth": max((groups[g] for g in stage2_groups), default=0),
        "groups": dict(sorted(groups.items(), key=lambda kv: -kv[1])),
    }
    for g, v in list(result["groups"].items())[:12]:
        print(f"  {g:24s} {v:4d} gate levels")
    print(f"match (hit ready): {match_depth}; stage 1: {result['stage1_depth']}; stage 2: {result['stage2_depth']}")
    if args.path:
        bit = max(sinks[args.path], key=d)
        trail = []
        while True:
            trail.append(name_of.get(bit, "?"))
            g = driver.get(bit)
            if g is None:
                break
            bit = max(gates[g][0], key=d)
        names = [n for i, n in enumerate(reversed(trail)) if not n.startswith("$") or i == 0]
        print(" <- ".join(reversed(names)))
    if args.json:
        json.dump(result, open(args.json, "w"), indent=1)


if __name__ == "__main__":
    main()
