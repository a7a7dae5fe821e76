#!/usr/bin/env python3
"""Runs the one-at-a-time sensitivity of sweeps/docking-sensitivity.toml
with `armyant run` (until `armyant sweep` is on main) and prints the table
of docs/results/docking.md.

    python3 scripts/docking-sensitivity.py [--bin target/release/armyant] [--out DIR]

Every cell is the base scenario plus the sweep's [set] overrides plus one
`--set key=value` from [vary] (the first alternative of each key is the
default, so the base cell is run once, as `default`), once per run seed in
`seeds`. A cell's figure is the median over run seeds of the metric, with
the lowest and highest run seed's value beside it. Nothing here is a
result of its own: every number is read from the run folders'
summary.json.
"""

import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import tomllib


def toml_value(v):
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}={toml_value(x)}" for k, x in v.items()) + "}"
    return repr(v)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sweep", default="sweeps/docking-sensitivity.toml")
    ap.add_argument("--bin", default="target/release/armyant")
    ap.add_argument("--out", default="runs/docking-sensitivity")
    ap.add_argument("--threads", default="2")
    args = ap.parse_args()
    sweep = tomllib.loads(pathlib.Path(args.sweep).read_text())
    base_sets = [f"{k}={toml_value(v)}" for k, v in sweep.get("set", {}).items()]
    cells = [("default", None, [])]
    for key, alts in sweep["vary"].items():
        for alt in alts[1:]:
            cells.append((key, alt, [f"{key}={toml_value(alt)}"]))
    out = pathlib.Path(args.out)
    rows = []
    for key, alt, sets in cells:
        per_seed = []
        for seed in sweep["seeds"]:
            name = "default" if alt is None else f"{key}={toml_value(alt)}"
            safe = "".join(c if c.isalnum() or c in "._=-" else "_" for c in name)
            folder = out / f"{safe}-seed{seed}"
            if not (folder / "summary.json").exists():
                cmd = [args.bin, "run", sweep["scenario"], "--seed", str(seed), "--out", str(folder),
                       "--threads", args.threads]
                for s in base_sets + sets:
                    cmd += ["--set", s]
                r = subprocess.run(cmd, capture_output=True, text=True)
                if r.returncode != 0:
                    print(f"{name} seed {seed}: {r.stderr.strip()}", file=sys.stderr)
                    per_seed.append(None)
                    continue
            summary = json.loads((folder / "summary.json").read_text())
            per_seed.append(summary["metrics"])
        rows.append((key, alt, per_seed))
    metrics = sweep["metrics"]
    print("| choice | alternative | " + " | ".join(f"`{m}`" for m in metrics) + " |")
    print("|---|---|" + "---|" * len(metrics))
    for key, alt, per_seed in rows:
        cellv = []
        for m in metrics:
            xs = [p[m] for p in per_seed if p is not None and m in p]
            if not xs:
                cellv.append("–")
                continue
            cellv.append(f"{statistics.median(xs):.2f} [{min(xs):.2f}–{max(xs):.2f}]")
        label = "(defaults)" if alt is None else f"`{key}`"
        print(f"| {label} | {'' if alt is None else toml_value(alt)} | " + " | ".join(cellv) + " |")


if __name__ == "__main__":
    main()
