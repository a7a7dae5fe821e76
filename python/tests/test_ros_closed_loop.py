"""Closed loop (issue 18): `armyant robot` against `armyant sim-robot
--lockstep` on loopback reproduces, step for step, the trajectory that
`armyant run` records in-process for the same controller and seed — the
hand-coded animat rules, and learned rule files (strength-based LCS and
QLCS). In-process the animat senses by ray casts and moves by its treads;
in the loop every step goes through a LaserScan, an Odometry and a Twist
over Zenoh, CDR and the scan-to-sensor mapping."""

import csv
import pathlib

import pytest

from ros_support import armyant, free_port, spawned, summary

SEED = 7


def in_process(tmp, name, *sets, scenario="animat", controller="baseline"):
    """The trajectory of repetition 0, trial 0 of `controller`, from `armyant run`."""
    out = tmp / name
    armyant(
        "run", scenario, "--seed", SEED, "--out", out,
        "--set", "scenario.seeds=1", "--set", "scenario.trials=1", *sets,
    )
    rows = [r for r in csv.DictReader(open(out / "trajectories.csv")) if r["controller"] == controller]
    assert rows, f"no trajectory for {controller}"
    trial = rows[0]["trial"]
    return [(float(r["x"]), float(r["y"])) for r in rows if r["trial"] == trial]


def closed_loop(tmp, steps, *robot_extra):
    port = free_port()
    sim_trace, robot_trace = tmp / "sim.csv", tmp / "robot.csv"
    common = ["--seed", SEED]
    with spawned("sim-robot", "animat", "--listen", f"tcp/127.0.0.1:{port}", "--lockstep",
                 "--steps", steps, "--idle-exit", 30, "--trace", sim_trace, *common) as sim:
        with spawned("robot", "animat", "--connect", f"tcp/127.0.0.1:{port}", "--lockstep",
                     "--steps", steps, "--idle-exit", 30, "--trace", robot_trace,
                     *common, *robot_extra) as rob:
            r_out, r_err = rob.communicate(timeout=240)
            assert rob.returncode == 0, r_err
        s_out, s_err = sim.communicate(timeout=30)
        assert sim.returncode == 0, s_err
    path = [(float(r["x"]), float(r["y"])) for r in csv.DictReader(open(sim_trace))]
    return path, summary(r_out), summary(s_out), list(csv.DictReader(open(robot_trace)))


def assert_same_path(reference, looped):
    assert len(looped) == len(reference), (len(looped), len(reference))
    worst = max(abs(a - c) + abs(b - d) for (a, b), (c, d) in zip(reference, looped))
    assert worst < 1e-6, f"largest |Δx|+|Δy| = {worst}"
    return worst


def check(tmp, reference, *robot_extra):
    steps = len(reference) - 1
    looped, rob, sim, trace = closed_loop(tmp, steps, *robot_extra)
    worst = assert_same_path(reference, looped)
    travelled = sum(abs(a - c) + abs(b - d) for (a, b), (c, d) in zip(looped, looped[1:]))
    assert travelled > 100.0, f"the robot hardly moved ({travelled} world units)"
    assert rob["decisions"] == steps and sim["steps"] == steps
    assert rob["undecodable"] == {"scan": 0, "odometry": 0} and sim["undecodable_commands"] == 0
    # The robot saw the pose the simulator was in at every step.
    for k, row in enumerate(trace):
        assert abs(float(row["x"]) - looped[k][0]) + abs(float(row["y"]) - looped[k][1]) < 1e-6
    print(f"\n{steps} steps agree; largest position difference {worst:.2e} world units; "
          f"robot latency median {rob['latency_us']['median']} µs, p99 {rob['latency_us']['p99']} µs")
    return steps


def test_hand_coded_rules_reproduce_the_in_process_trajectory(tmp_path):
    ref = in_process(tmp_path, "ref")
    assert check(tmp_path, ref) >= 20


def learned_rules(tmp, scenario, controller, trials):
    out = tmp / f"train-{scenario}"
    armyant("run", scenario, "--seed", SEED, "--out", out,
            "--set", "scenario.seeds=1", "--set", f"scenario.trials={trials}")
    rules = out / "rules" / controller / "rep-000.rules"
    assert rules.exists()
    return rules.resolve()


@pytest.mark.parametrize("scenario,controller,trials", [("animat", "lcs", 30), ("animat-qlcs", "qlcs", 30)],
                         ids=["strength-lcs", "qlcs"])
def test_a_learned_rule_file_reproduces_the_in_process_trajectory(tmp_path, scenario, controller, trials):
    rules = learned_rules(tmp_path, scenario, controller, trials)
    # In-process: the animat scenario's fixed-rules controller given the learned rule base.
    ref = in_process(tmp_path, "ref", "--set", f'controllers.baseline.rules="{rules}"')
    check(tmp_path, ref, "--rules", rules)


def test_the_dds_bridge_key_style_closes_the_loop_too(tmp_path):
    ref = in_process(tmp_path, "ref")[:31]
    # Both ends in the bridge style (plain keys, no attachment, no liveliness).
    port = free_port()
    style = ["--bridge", "dds", "--namespace", "robot1", "--seed", SEED]
    with spawned("sim-robot", "animat", "--listen", f"tcp/127.0.0.1:{port}", "--lockstep",
                 "--steps", 30, "--idle-exit", 30, "--trace", tmp_path / "sim.csv", *style) as sim:
        with spawned("robot", "animat", "--connect", f"tcp/127.0.0.1:{port}", "--lockstep",
                     "--steps", 30, "--idle-exit", 30, *style) as rob:
            _, err = rob.communicate(timeout=120)
            assert rob.returncode == 0, err
            assert "robot1/cmd_vel" in err and "::msg::" not in err.split("publishing")[1].split(";")[0]
        sim.communicate(timeout=30)
    looped = [(float(r["x"]), float(r["y"])) for r in csv.DictReader(open(tmp_path / "sim.csv"))]
    assert_same_path(ref, looped)


def test_real_time_sim_robot_is_driven_by_the_robot(tmp_path):
    """No lock-step: the simulator integrates at 20 Hz in wall-clock time and
    the robot decides at 5 Hz on the newest scan for 3 s."""
    port = free_port()
    with spawned("sim-robot", "animat", "--listen", f"tcp/127.0.0.1:{port}", "--rate", 20,
                 "--hz", 5, "--idle-exit", 20, "--trace", tmp_path / "sim.csv") as sim:
        with spawned("robot", "animat", "--connect", f"tcp/127.0.0.1:{port}", "--hz", 5,
                     "--steps", 15, "--idle-exit", 20) as rob:
            out, err = rob.communicate(timeout=60)
            assert rob.returncode == 0, err
        sim.terminate()
        s_out, _ = sim.communicate(timeout=30)
    s = summary(out)
    assert s["decisions"] == 15 and s["undecodable"] == {"scan": 0, "odometry": 0}
    assert s["stale_stops"] == 0
    rows = list(csv.DictReader(open(tmp_path / "sim.csv")))
    first, last = rows[0], rows[-1]
    moved = abs(float(last["x"]) - float(first["x"])) + abs(float(last["y"]) - float(first["y"]))
    turned = abs(float(last["theta"]) - float(first["theta"]))
    assert moved > 5.0 or turned > 0.5, (first, last)
    assert summary(s_out)["undecodable_commands"] == 0


def test_sim_robot_counts_garbage_commands_and_keeps_stepping():
    import json as _json
    import time

    import zenoh

    from ros_support import TS, T, cdr

    port = free_port()
    with spawned("sim-robot", "animat", "--listen", f"tcp/127.0.0.1:{port}", "--lockstep",
                 "--steps", 3, "--idle-exit", 20) as sim:
        c = zenoh.Config()
        c.insert_json5("mode", '"peer"')
        c.insert_json5("connect/endpoints", _json.dumps([f"tcp/127.0.0.1:{port}"]))
        c.insert_json5("listen/endpoints", "[]")
        c.insert_json5("scouting/multicast/enabled", "false")
        s = zenoh.open(c)
        try:
            scans = []
            s.declare_subscriber("0/scan/sensor_msgs::msg::dds_::LaserScan_/*",
                                 lambda smp: scans.append(smp.payload.to_bytes()))
            h = TS.hash_rihs01("geometry_msgs/msg/Twist")
            pub = s.declare_publisher(f"0/cmd_vel/geometry_msgs::msg::dds_::Twist_/{h}")
            deadline = time.monotonic() + 20
            while not scans and time.monotonic() < deadline:
                time.sleep(0.05)
            assert scans, "no scan from sim-robot"
            garbage = [b"", b"\x00\x01\x00\x00", b"\x01" * 52, b"\x00\x01\x00\x00" + b"\x00" * 47]
            for g in garbage:
                pub.put(g)
            v = T["geometry_msgs/msg/Vector3"]
            tw = T["geometry_msgs/msg/Twist"](linear=v(x=0.1, y=0.0, z=0.0), angular=v(x=0.0, y=0.0, z=0.2))
            for _ in range(3):
                pub.put(cdr(tw))
            out, err = sim.communicate(timeout=30)
        finally:
            s.close()
    assert sim.returncode == 0, err
    got = summary(out)
    assert got["steps"] == 3 and got["undecodable_commands"] == len(garbage), got
    assert "panicked" not in err


def test_an_xcs_population_trained_on_the_animat_drives_the_robot_as_in_python(tmp_path):
    import numpy as np

    import armyant as ay

    env = ay.make("animat", overrides={"environment.max_steps": 300})
    xcs = ay.XCS(random_state=0)
    xcs.learn(env, episodes=15, seed=SEED)
    population = tmp_path / "animat-xcs.json"
    xcs.save_population(population)
    # The reference: the same population, greedily, from repetition 0's first start of run seed SEED.
    obs, info = env.reset(seed=SEED)
    ref = [(info["x"], info["y"])]
    for _ in range(120):
        obs, _, te, tr, info = env.step(xcs.predict(np.asarray(obs)))
        ref.append((info["x"], info["y"]))
        if te or tr:
            break
    check(tmp_path, ref, "--xcs", population)
