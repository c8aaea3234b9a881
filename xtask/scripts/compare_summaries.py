#!/usr/bin/env python3
# Usage: compare_summaries.py BEFORE/summary.json AFTER/summary.json
"""Max relative change per metric between two reproduce summary.json files;
claims' pass/fail must not change."""
import json, sys, math
a = json.load(open(sys.argv[1])); b = json.load(open(sys.argv[2]))
ea = {e["id"]: e for e in a["experiments"]}; eb = {e["id"]: e for e in b["experiments"]}
if ea.keys() != eb.keys():
    print(f"only before: {sorted(set(ea) - set(eb)) or 'none'}; only after: {sorted(set(eb) - set(ea)) or 'none'} (not compared)")
def leaves(x, path=""):
    if isinstance(x, dict):
        for k, v in x.items(): yield from leaves(v, f"{path}.{k}" if path else k)
    elif isinstance(x, list):
        for i, v in enumerate(x): yield from leaves(v, f"{path}[{i}]")
    else:
        yield path, x
per_metric = {}   # metric name (without indices) -> (max rel, where)
flips = []; changed_nonnum = []; n_total = n_changed = 0
for id_ in [i for i in ea if i in eb]:
    x, y = ea[id_], eb[id_]
    if x.get("pass") != y.get("pass"): flips.append((id_, x.get("pass"), y.get("pass")))
    lx = dict(leaves(x.get("metrics", {}))); ly = dict(leaves(y.get("metrics", {})))
    assert lx.keys() == ly.keys(), (id_, set(lx) ^ set(ly))
    for k in lx:
        u, v = lx[k], ly[k]
        if isinstance(u, bool) or not isinstance(u, (int, float)) or u is None:
            if u != v: changed_nonnum.append((id_, k, u, v))
            continue
        n_total += 1
        if u == v or (isinstance(u, float) and math.isnan(u) and math.isnan(v)): rel = 0.0
        else:
            n_changed += 1
            rel = abs(v - u) / max(abs(u), abs(v), 1e-300)
        name = k.split("[")[0]
        if rel >= per_metric.get(name, (-1,))[0]: per_metric[name] = (rel, f"{id_}:{k}", u, v)
print(f"{n_changed} of {n_total} numbers changed; pass/fail flips: {flips or 'none'}")
if changed_nonnum: print("non-numeric changes:", changed_nonnum[:10])
for name, (rel, where, u, v) in sorted(per_metric.items(), key=lambda t: -t[1][0]):
    if rel > 0: print(f"{rel:9.2e}  {name:45s} {where}  {u!r} -> {v!r}")
