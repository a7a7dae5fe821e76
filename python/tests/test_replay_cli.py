"""`armyant replay` / `armyant report` on bad input, the index of runs and
`armyant run --report` (no browser needed here)."""

import json

from replay_support import armyant


def listing(d):
    return sorted(p.relative_to(d) for p in d.rglob("*"))


def test_a_folder_that_is_not_a_run_is_bad_input(tmp_path):
    d = tmp_path / "notarun"
    d.mkdir()
    (d / "x.txt").write_text("hello")
    before = listing(tmp_path)
    p = armyant("replay", d, check=False)
    assert p.returncode == 2
    assert "not a run folder" in p.stderr
    p = armyant("replay", d, "--out", tmp_path / "out.html", check=False)
    assert p.returncode == 2
    assert listing(tmp_path) == before  # nothing written


def test_a_run_without_trajectories_is_bad_input(tmp_path):
    run = tmp_path / "run"
    armyant(
        "run", "animat", "--set", "scenario.seeds=1", "--set", "scenario.trials=2",
        "--set", "scenario.trajectory_reps=0", "--out", run,
    )
    before = listing(tmp_path)
    p = armyant("replay", run, check=False)
    assert p.returncode == 2
    assert "no trajectories" in p.stderr
    assert listing(tmp_path) == before


def test_a_family_without_a_world_is_bad_input(tmp_path):
    run = tmp_path / "hb"
    armyant("run", "heartbeat", "--out", run)
    assert not (run / "world.json").exists()
    p = armyant("replay", run, check=False)
    assert p.returncode == 2 and "no trajectories" in p.stderr
    assert not (run / "replay.html").exists()
    # Its report still works, saying there is no replay.
    armyant("report", run)
    assert "No replay" in (run / "report.html").read_text()


def test_a_selection_that_was_not_recorded_is_bad_input(tmp_path):
    run = tmp_path / "run"
    armyant("run", "animat", "--set", "scenario.seeds=1", "--set", "scenario.trials=2", "--out", run)
    for args in (["--controller", "nobody"], ["--rep", "7"], ["--trial", "99"]):
        p = armyant("replay", run, *args, check=False)
        assert p.returncode == 2, args
        assert "nothing recorded" in p.stderr
    assert not (run / "replay.html").exists()


def test_run_report_and_the_index_of_runs(tmp_path):
    root = tmp_path / "runs"
    a, b = root / "animat" / "a", root / "animat" / "b"
    base = ["animat", "--set", "scenario.seeds=1", "--set", "scenario.trials=3"]
    armyant("run", *base, "--out", a, "--report")
    armyant("run", *base, "--set", "environment.max_steps=50", "--out", b)
    assert (a / "report.html").is_file() and (a / "replay.html").is_file()
    assert not (b / "report.html").exists()
    p = armyant("report", root)
    assert "index.html" in p.stdout
    index = (root / "index.html").read_text()
    assert "animat/a/report.html" in index and "animat/b/summary.json" in index
    # The setting that differs between the two runs is a column.
    assert "environment.max_steps" in index
    for m in json.loads((a / "summary.json").read_text())["metrics"]:
        assert m in index
    p = armyant("report", tmp_path / "nothing-here", check=False)
    assert p.returncode == 2
