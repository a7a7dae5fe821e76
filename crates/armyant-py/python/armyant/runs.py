"""Run folders: run a scenario with the CLI, read a run folder back."""

import csv
import json
import os
import pathlib
import shutil
import subprocess
import tempfile

from armyant._overrides import to_sets


class Run:
    """A run folder read back: ``path``, ``meta`` (meta.json), ``summary``
    (summary.json), ``metrics`` (summary's ``metrics``: ``"<controller>.<metric>"``
    → number), ``tables`` (every ``*.csv`` as a list of dict rows, by file
    stem, e.g. ``tables["metrics"]``), ``scenario_toml`` and ``world`` (world.json:
    the run's shapes, goals, beacons, robot bodies and sensor layouts; ``None``
    for a family without a spatial world)."""

    def __init__(self, path):
        self.path = pathlib.Path(path)
        if not (self.path / "meta.json").is_file():
            raise FileNotFoundError(f"{self.path}: not a run folder (no meta.json)")
        self.meta = json.loads((self.path / "meta.json").read_text())
        summary = self.path / "summary.json"
        self.summary = json.loads(summary.read_text()) if summary.is_file() else {}
        self.metrics = self.summary.get("metrics", {})
        self.tables = {}
        for f in sorted(self.path.glob("*.csv")):
            with open(f, newline="") as fh:
                self.tables[f.stem] = list(csv.DictReader(fh))
        toml = self.path / "scenario.resolved.toml"
        self.scenario_toml = toml.read_text() if toml.is_file() else None
        world = self.path / "world.json"
        self.world = json.loads(world.read_text()) if world.is_file() else None

    def __repr__(self):
        return f"Run({str(self.path)!r}, {len(self.metrics)} metrics, tables {sorted(self.tables)})"


def load_run(path):
    """Reads a run folder written by ``armyant run``."""
    return Run(path)


def _binary(binary):
    b = binary or os.environ.get("ARMYANT_BIN") or shutil.which("armyant")
    if not b:
        raise FileNotFoundError(
            "armyant.run needs the armyant CLI: build it (cargo build --release) and put it on PATH "
            "or set ARMYANT_BIN"
        )
    return b


def run(scenario, overrides=None, seed=None, out=None, binary=None, threads=None):
    """Runs a scenario with the armyant CLI (``armyant run``; from ``binary``,
    ``$ARMYANT_BIN`` or ``PATH``) and returns the run folder read back
    (:class:`Run`: its metrics and path). ``out`` defaults to a new
    temporary folder. A bad scenario raises ``armyant.ScenarioError`` with
    the CLI's text."""
    from armyant import ScenarioError

    cmd = [_binary(binary), "run", str(scenario)]
    for s in to_sets(overrides):
        cmd += ["--set", s]
    if seed is not None:
        cmd += ["--seed", str(int(seed))]
    if threads is not None:
        cmd += ["--threads", str(int(threads))]
    out = pathlib.Path(out) if out is not None else pathlib.Path(tempfile.mkdtemp(prefix="armyant-run-")) / "run"
    cmd += ["--out", str(out)]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        msg = p.stderr.strip()
        msg = msg[len("error: "):] if msg.startswith("error: ") else msg
        if p.returncode == 2:
            raise ScenarioError(msg)
        raise RuntimeError(f"armyant run failed ({p.returncode}): {msg}")
    return Run(out)
