#!/usr/bin/env bash
# One command per sensitivity table of docs/results/{animat,dlcs,docking}.md:
#
#   bash scripts/sensitivity.sh dlcs      # or animat, docking
#
# Runs sweeps/<name>-sensitivity.toml with `armyant sweep --local`
# (resumable: a finished run is never rerun), then `armyant sweep collect`
# once per metric the sweep file lists, and writes every metric's table,
# one after the other, to sweeps-runs/<name>-sensitivity/sensitivity-all.md
# and the same tables side by side to sensitivity-wide.md (plots:
# sweeps-runs/<name>-sensitivity/plots/<metric>-vs-<key>.{svg,png}).
# Every number in the tables is read from the runs' summary.json by
# `armyant sweep collect`; this script computes nothing.
#
# ARMYANT_BIN picks the binary (default target/release/armyant);
# SWEEPS_DIR the root folder (default sweeps-runs).
set -euo pipefail
name="${1:?usage: scripts/sensitivity.sh animat|dlcs|docking}"
bin="${ARMYANT_BIN:-target/release/armyant}"
root="${SWEEPS_DIR:-sweeps-runs}"
file="sweeps/${name}-sensitivity.toml"
[ -f "$file" ] || { echo "no sweep file $file" >&2; exit 2; }
"$bin" sweep "$file" --local --sweeps-dir "$root"
dir="$root/${name}-sensitivity"
out="$dir/sensitivity-all.md"
tmp="$out.partial"
: > "$tmp"
python3 -c 'import sys, tomllib; print("\n".join(tomllib.load(open(sys.argv[1], "rb"))["metrics"]))' "$file" |
while read -r metric; do
    "$bin" sweep collect "$dir" --metric "$metric" > /dev/null
    cat "$dir/sensitivity.md" >> "$tmp"
    echo >> "$tmp"
done
mv "$tmp" "$out"
# The same tables side by side (one column per metric, the base value's
# repeated rows left out): a rearrangement of the text above, no numbers of
# its own. This is the table pasted into docs/results/<name>.md.
python3 - "$out" "$dir/sensitivity-wide.md" <<'PY'
import sys
tables, order, metrics = {}, [], []
metric = None
for line in open(sys.argv[1], encoding="utf-8"):
    if line.startswith("| key |"):
        metric = line.split("|")[3].strip().removesuffix(" mean ± sd (n)")
        metrics.append(metric)
    elif line.startswith("| ") and metric:
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if "(the base value)" in cells[1]:
            continue
        row = (cells[0], cells[1])
        if row not in tables:
            tables[row] = {}
            order.append(row)
        tables[row][metric] = cells[2]
with open(sys.argv[2], "w", encoding="utf-8") as f:
    f.write("| choice | alternative | " + " | ".join(f"`{m}`" for m in metrics) + " |\n")
    f.write("|---|---|" + "---|" * len(metrics) + "\n")
    for row in order:
        cols = [tables[row].get(m, "") for m in metrics]
        f.write(f"| {row[0]} | {row[1]} | " + " | ".join(cols) + " |\n")
PY
echo "$out"
echo "$dir/sensitivity-wide.md"
