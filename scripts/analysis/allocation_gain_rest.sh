#!/usr/bin/env bash
# D with perfect knowledge (estimator = curve): where the gain rule and the thesis rule end, at
# the scenarios' 10 periods and at 20 and 30, and what each of the two choices behind the gain
# rule's rest does (curve_shape, d.pending), with Eq. 13's door give-up on and off
# (docs/notes/allocation-measurements.md, "The gain rule at rest"). Prints a Markdown table; about two minutes on
# two cores. Usage: scripts/analysis/allocation_gain_rest.sh [path/to/forage-cli]
set -euo pipefail
cli="${1:-target/release/forage-cli}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
echo "| scenario | rule | curve_shape | d.pending | door give-up | steps | delivered (sd) | travels (sd) | distance mean / median | at optimum |"
echo "|---|---|---|---|---|---:|---:|---:|---:|---:|"
row() {  # scenario rule shape pending giveup steps
    local out="$tmp/$RANDOM$RANDOM" extra=()
    [ "$5" = off ] && extra=(--set allocation.decision.give_up.o=-1000)
    "$cli" sweep --scenario "$1" --strategies d --topologies full --steps "$6" --out "$out" \
        --set allocation.decision.estimator=curve --set "allocation.decision.d.rule=$2" \
        --set "allocation.decision.curve_shape=$3" --set "allocation.decision.d.pending=$4" \
        "${extra[@]}" >/dev/null 2>&1
    grep '^| d |' "$out/allocation.md" | awk -F'|' -v a="$1" -v b="$2" -v c="$3" -v d="$4" -v e="$5" -v f="$6" \
        '{printf "| %s | %s | %s | %s | %s | %s |%s|%s|%s|%s|\n", a, b, c, d, e, f, $5, $6, $7, $8}'
}
for sc in allocation-small allocation-large; do
    for steps in 10000 20000 30000; do
        row "$sc" gain envelope counted on "$steps"
        row "$sc" thesis envelope counted on "$steps"
    done
    row "$sc" gain envelope counted off 10000
    row "$sc" gain measured counted on 30000
    row "$sc" gain envelope ignored on 30000
    row "$sc" gain measured ignored on 30000
done
