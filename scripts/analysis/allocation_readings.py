#!/usr/bin/env python3
"""The task-allocation comparison under the defaults, each reading of MODEL.md §3.4 switched
alone, and the two bounds (issue 25; docs/notes/allocation-readings.md).

Runs `forage-cli sweep` on allocation-small and allocation-large (30 replicates, the learned
estimator, the comparison's default seed 1):

- `defaults`: the 21 configurations (7 strategies x full, regular:3, ring);
- each reading alone, on the strategies that read it: `d.min_one = true` and `phi = 1` (D),
  `phi_l = 1` (SS, SS-S, SS-TAM, SS-TAM-S), `give_up.draw = once` (every learning strategy),
  `p.thresholds = printed` (P, P-S), `door_search.learning = set-off` (every learning
  strategy: the reading before session 19's review);
- the bounds: `stay` (nobody moves) and D with `estimator = curve` (the reference curves:
  perfect knowledge of f), over `full` (neither reads a robot's links).

Writes each sweep folder under OUT (default runs/allocation-readings), then OUT/readings.csv
(one row per scenario, reading and configuration: the columns of the sweeps' allocation.csv)
and prints the Markdown tables: per scenario, reading and strategy, the means over the three
structures (90 episodes; 30 for a bound). Standard library only.

Usage: scripts/analysis/allocation_readings.py [path/to/forage-cli] [OUT]
"""
import csv
import os
import subprocess
import sys

cli = sys.argv[1] if len(sys.argv) > 1 else "target/release/forage-cli"
out = sys.argv[2] if len(sys.argv) > 2 else "runs/allocation-readings"

LEARNING = ["d", "ss", "ss-s", "ss-tam", "ss-tam-s", "p", "p-s"]
STRUCTURES = ["full", "regular:3", "ring"]
# (name, the key it sets or None, strategies, structures)
READINGS = [
    ("defaults", None, LEARNING, STRUCTURES),
    ("d.min_one = true", "allocation.decision.d.min_one=true", ["d"], STRUCTURES),
    ("phi = 1", "allocation.decision.phi=1", ["d"], STRUCTURES),
    ("phi_l = 1", "allocation.decision.phi_l=1", ["ss", "ss-s", "ss-tam", "ss-tam-s"],
     STRUCTURES),
    ("give_up.draw = once", "allocation.decision.give_up.draw=once", LEARNING, STRUCTURES),
    ("p.thresholds = printed", "allocation.decision.p.thresholds=printed", ["p", "p-s"],
     STRUCTURES),
    ("door_search.learning = set-off", "allocation.door_search.learning=set-off", LEARNING,
     STRUCTURES),
    ("bound: stay", None, ["stay"], ["full"]),
    ("bound: D, estimator = curve", "allocation.decision.estimator=curve", ["d"], ["full"]),
]
SCENARIOS = ["allocation-small", "allocation-large"]


def slug(text):
    return "".join(c if c.isalnum() else "-" for c in text).strip("-")


def sweep(scenario, name, key, strategies, structures):
    folder = os.path.join(out, scenario, slug(name))
    if not os.path.exists(os.path.join(folder, "allocation.csv")):
        args = [cli, "sweep", "--scenario", scenario, "--strategies", ",".join(strategies),
                "--topologies", ",".join(structures), "--reps", "30", "--out", folder,
                "--quiet"]
        if key:
            args += ["--set", key]
        subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(folder, "allocation.csv")) as f:
        return list(csv.DictReader(f))


def pooled(rows):
    """Means over configurations of equal n: delivered, travels, set-offs, give-ups, distance,
    the share at the optimum, the settled share and the mean settling period of the settled."""
    n = len(rows)
    mean = lambda k: sum(float(r[k]) for r in rows) / n
    settled = [(float(r["settled_share"]), r["settling_mean"]) for r in rows]
    weight = sum(s for s, _ in settled)
    settling = (sum(s * float(m) for s, m in settled if m) / weight) if weight else None
    return {
        "delivered": mean("delivered_mean"),
        "travels": mean("travels_mean"),
        "set_offs": mean("set_offs_mean"),
        "door_give_ups": mean("door_give_ups_mean"),
        "distance": mean("distance_mean"),
        "at_optimum": mean("at_optimum_share"),
        "settled": mean("settled_share"),
        "settling": settling,
    }


os.makedirs(out, exist_ok=True)
table = []
for scenario in SCENARIOS:
    for name, key, strategies, structures in READINGS:
        for r in sweep(scenario, name, key, strategies, structures):
            table.append({"scenario": scenario, "reading": name, **r})
with open(os.path.join(out, "readings.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(table[0].keys()), lineterminator="\n")
    w.writeheader()
    w.writerows(table)

for scenario in SCENARIOS:
    print(f"\n### {scenario}\n")
    print("| reading | strategy | delivered | travels | set-offs | door give-ups "
          "| distance (mean) | at optimum | settled (mean period) |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|")
    for name, _, strategies, _ in READINGS:
        for s in strategies:
            rows = [r for r in table
                    if r["scenario"] == scenario and r["reading"] == name and r["strategy"] == s]
            p = pooled(rows)
            settling = "-" if p["settling"] is None else f"{p['settling']:.1f}"
            print(f"| {name} | {s} | {p['delivered']:.1f} | {p['travels']:.1f} "
                  f"| {p['set_offs']:.1f} | {p['door_give_ups']:.1f} | {p['distance']:.2f} "
                  f"| {100 * p['at_optimum']:.0f} % | {100 * p['settled']:.0f} % ({settling}) |")
