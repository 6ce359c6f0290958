#!/usr/bin/env python3
"""The give-up readings compared (issue: G? per look vs one threshold per activity).

Reads the sweep folders made by

    forage-cli sweep --strategies m-2011,m-sgu,m-agu,oracle,greedy --topologies none,full \
        --robots 10,30 --challenge constant-short,constant-long,step-down \
        --grid decision.give_up.draw=per-look,threshold --reps 20 --out runs/gu-sweep
    forage-cli sweep --scenario partition-small --robots 8 ... --out runs/gu-small

and the step-down time series (forage-cli run --timeseries, seeds 1-20) in runs/gu-ts, and
prints the Markdown tables of docs/notes/give_up.md. Standard library only.
"""
import csv
import glob
import os
import statistics as st
import sys
from collections import defaultdict

root = sys.argv[1] if len(sys.argv) > 1 else "runs"
rows = []
for folder in ("gu-sweep", "gu-small"):
    with open(os.path.join(root, folder, "episodes.csv")) as f:
        rows.extend(csv.DictReader(f))

cells = defaultdict(list)
for r in rows:
    key = (r["scenario"], int(r["robots"]), r["strategy"], r["challenge"], r["topology"],
           r["decision.give_up.draw"])
    cells[key].append(r)

quarters = defaultdict(list)
for path in glob.glob(os.path.join(root, "gu-ts", "*.csv")):
    name = os.path.basename(path)[:-4]
    parts = name.split("-")
    # partition-sweep-10-m-2011-per-look-none-1 -> scenario, robots, strategy, draw, topo, seed
    scenario = "-".join(parts[:2])
    robots = int(parts[2])
    rest = parts[3:]
    seed = rest[-1]
    topo = rest[-2]
    if rest[-3] == "threshold":
        draw, strat = "threshold", "-".join(rest[:-3])
    else:
        draw, strat = "per-look", "-".join(rest[:-4])
    with open(path) as f:
        ts = list(csv.DictReader(f))
    steps = int(ts[-1]["step"])
    q = [[] for _ in range(4)]
    for row in ts[1:]:
        k = min(3, (int(row["step"]) - 1) * 4 // steps)
        q[k].append(int(row["partitioning"]) / robots)
    quarters[(scenario, robots, strat, topo, draw)].append([st.mean(x) for x in q])


def fmt(x, d=1):
    return f"{x:.{d}f}"


def cell(key):
    rs = cells.get(key, [])
    if not rs:
        return None
    dl = [float(r["delivered"]) for r in rs]
    gu = [float(r["give_up_share"]) for r in rs]
    med = [float(r["median_give_up_steps"]) for r in rs if float(r["give_ups"]) > 0]
    part = [float(r["partitioning_share"]) for r in rs]
    return {
        "n": len(rs),
        "delivered": (st.mean(dl), st.stdev(dl) if len(dl) > 1 else 0.0),
        "give_up_share": st.mean(gu),
        "median_wait": st.median(med) if med else float("nan"),
        "partitioning": st.mean(part),
    }


setups = [("partition-sweep", 10), ("partition-sweep", 30), ("partition-small", 8)]
strategies = ["m-2011", "m-sgu", "m-agu", "oracle", "greedy"]
challenges = ["constant-short", "constant-long", "step-down"]
for scenario, robots in setups:
    print(f"\n### {scenario}, {robots} robots (20 replicates)\n")
    print("| strategy | challenge | topology | delivered per-look (sd) | delivered threshold (sd) "
          "| ratio | give-up share PL / T | median wait at give-up PL / T | partitioning PL / T |")
    print("|---|---|---|---|---|---|---|---|---|")
    for s in strategies:
        for c in challenges:
            for t in ["none", "full"]:
                a = cell((scenario, robots, s, c, t, "per-look"))
                b = cell((scenario, robots, s, c, t, "threshold"))
                if not a or not b:
                    continue
                part = f"{fmt(a['partitioning'], 2)} / {fmt(b['partitioning'], 2)}"
                if c == "step-down":
                    qa = quarters.get((scenario, robots, s, t, "per-look"))
                    qb = quarters.get((scenario, robots, s, t, "threshold"))
                    if qa and qb:
                        ma = [st.mean(x[i] for x in qa) for i in range(4)]
                        mb = [st.mean(x[i] for x in qb) for i in range(4)]
                        part = (" ".join(fmt(x, 2) for x in ma) + " / "
                                + " ".join(fmt(x, 2) for x in mb))
                print(f"| {s} | {c} | {t} | {fmt(a['delivered'][0])} ({fmt(a['delivered'][1])}) "
                      f"| {fmt(b['delivered'][0])} ({fmt(b['delivered'][1])}) "
                      f"| {fmt(a['delivered'][0] / b['delivered'][0], 2) if b['delivered'][0] else '-'} "
                      f"| {fmt(100 * a['give_up_share'])}% / {fmt(100 * b['give_up_share'])}% "
                      f"| {fmt(a['median_wait'], 0)} / {fmt(b['median_wait'], 0)} | {part} |")
