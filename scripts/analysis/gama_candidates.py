#!/usr/bin/env python3
"""The Gama candidate table of docs/notes/detection.md (the tracking issue).

Reads the `forage-cli detect --strategy greedy,m-agu --robots N --reps 20 --set ...` reports
saved as DIR/<candidate>-<N>.txt (the tracking lines, shortened by runs/cand.sh's sed) and the
ring/full sweep DIR/static/episodes.csv, and prints one Markdown row per candidate, strategy
and team size. Standard library only.
"""
import csv
import glob
import os
import re
import statistics as st
import sys
from collections import defaultdict

d = sys.argv[1] if len(sys.argv) > 1 else "runs/final"
CH = ["constant-short", "constant-long", "step-up", "step-down", "reoccurring"]
rows = []
for path in sorted(glob.glob(os.path.join(d, "*.txt"))):
    cur = None
    for line in open(path):
        m = re.match(r"== (\S+) (\S+) (\d+)", line)
        if m:
            cur = {"cand": m.group(1), "strategy": m.group(2), "n": int(m.group(3))}
            rows.append(cur)
            continue
        m = re.match(r"\s+(\S+)\s+(.*)", line)
        if cur is None or not m or m.group(1) not in CH:
            continue
        ch, rest = m.group(1), m.group(2)
        parts = [p.strip() for p in rest.split("|")]
        pieces = [p for p in parts if re.fullmatch(r"[\d.]+/[\d.]+", p)]
        cur[ch + ":aimed"] = [float(p.split("/")[0]) for p in pieces]
        cur[ch + ":realised"] = [float(p.split("/")[1]) for p in pieces]
        cur[ch + ":changes"] = re.findall(r"(rise|fall) (never|\d+ steps), (\d+)%", rest)
        cur[ch + ":flips"] = float(re.search(r"flips ([\d.]+)", rest).group(1))
        cur[ch + ":delivered"] = float(re.search(r"delivered ([\d.]+)", rest).group(1))

static = defaultdict(list)
sp = os.path.join(d, "static", "episodes.csv")
if os.path.exists(sp):
    for r in csv.DictReader(open(sp)):
        static[(r["strategy"], int(r["robots"]), r["topology"], r["challenge"])].append(
            float(r["delivered"]))


def changes(c):
    return "; ".join(f"{k} {v.replace(' steps', '')} ({p}%)" for k, v, p in c)


print("| candidate | strategy | n | short: realised | long: realised | step-up aimed | "
      "step-down aimed | reoccurring aimed | half the team right: median steps (share within "
      "2,500) | flips short / long | delivered short / long / reoccurring |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
order = {}
for r in rows:
    order.setdefault(r["cand"], len(order))
for r in sorted(rows, key=lambda r: (r["n"], r["strategy"], order[r["cand"]])):
    f = lambda ch, k: r.get(f"{ch}:{k}")
    aim = lambda ch: " / ".join(f"{x:.2f}" for x in f(ch, "aimed"))
    ch_all = (changes(f("step-up", "changes")) + " | " + changes(f("step-down", "changes"))
              + " | " + changes(f("reoccurring", "changes")))
    print(f"| {r['cand']} | {r['strategy']} | {r['n']} | {f('constant-short', 'realised')[0]:.2f} "
          f"| {f('constant-long', 'realised')[0]:.2f} | {aim('step-up')} | {aim('step-down')} "
          f"| {aim('reoccurring')} | {ch_all.replace(' | ', '; ')} "
          f"| {f('constant-short', 'flips'):.2f} / {f('constant-long', 'flips'):.2f} "
          f"| {f('constant-short', 'delivered'):.1f} / {f('constant-long', 'delivered'):.1f} / "
          f"{f('reoccurring', 'delivered'):.1f} |")
for (n, s) in sorted({(r["n"], r["strategy"]) for r in rows}):
    for topo in ["ring", "full"]:
        v = [static.get((s, n, topo, ch)) for ch in ["constant-short", "constant-long", "reoccurring"]]
        if all(v):
            print(f"| {topo} (static) | {s} | {n} | | | | | | | | "
                  f"{st.mean(v[0]):.1f} / {st.mean(v[1]):.1f} / {st.mean(v[2]):.1f} |")
