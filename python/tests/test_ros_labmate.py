"""The Labmate's DCS model on a ROS robot (issue 18): a model trained by
`armyant run labmate-smoke` (`rules/rep-000.json`) drives

- `armyant sim-robot --lockstep` on loopback, reading the sonar fan from
  the LaserScan or from one `sensor_msgs/Range` per sonar, and reproduces
  step for step the trajectory of the simulator's own Labmate (its sonar
  ring on its world, its own step) driven in-process by the same model
  (`armyant robot --in-process`);
- an independent fake robot (eclipse-zenoh + rosbags) whose scans and
  Ranges are scripted, and whose expected Twists are computed here from
  the rule set's JSON by this file's own evaluation of the network and
  sonar ring."""

import csv
import json
import time

import numpy as np
import pytest
import zenoh

from ros_support import TS, T, armyant, cdr, free_port, header, interrupt, laser_scan, spawned, summary, wait_for
from test_ros_fake_robot import FakeRobot, attachment, key

SEED = 3
RADIUS, MIN_R, MAX_R = 0.38, 0.15, 2.0  # the Labmate's rim, sonar blind zone and cut-off (m)
SONAR_DEG = [-15, 15, 45, 90, 150, -150, -90, -45]  # 1..8, as armyant-envs' SONAR_ANGLES
CONE_DEG = [-10, -5, 0, 5, 10]  # the realistic sonar: 20° cone, 5 rays


@pytest.fixture(scope="module")
def model(tmp_path_factory):
    out = tmp_path_factory.mktemp("labmate") / "run"
    armyant("run", "labmate-smoke", "--seed", SEED, "--out", out, "--threads", 1,
            "--set", "scenario.seeds=1", "--set", "scenario.trials=100", timeout=300)
    path = out / "rules" / "rep-000.json"
    rules = json.loads(path.read_text())
    assert len(rules["rules"]) > 5 and rules["links"], "the model should carry its units' links"
    return path


def trace(path):
    return [(float(r["x"]), float(r["y"]), float(r["theta"]), int(r["crashed"]))
            for r in csv.DictReader(open(path))]


def reference(tmp, model, steps, *extra):
    out = tmp / "in-process.csv"
    armyant("robot", "labmate-smoke", "--model", model, "--in-process", "--steps", steps,
            "--seed", SEED, "--trace", out, *extra)
    return trace(out)


def closed_loop(tmp, model, steps, *extra, robot_extra=()):
    port = free_port()
    sim_trace, robot_trace = tmp / "sim.csv", tmp / "robot.csv"
    with spawned("sim-robot", "labmate-smoke", "--listen", f"tcp/127.0.0.1:{port}", "--lockstep",
                 "--steps", steps, "--idle-exit", 30, "--trace", sim_trace, "--seed", SEED,
                 *extra) as sim:
        with spawned("robot", "labmate-smoke", "--model", model, "--connect",
                     f"tcp/127.0.0.1:{port}", "--lockstep", "--steps", steps, "--idle-exit", 30,
                     "--trace", robot_trace, "--seed", SEED, *extra, *robot_extra) as rob:
            r_out, r_err = rob.communicate(timeout=240)
            assert rob.returncode == 0, r_err
        s_out, s_err = sim.communicate(timeout=30)
        assert sim.returncode == 0, s_err
    return trace(sim_trace), summary(r_out), summary(s_out), list(csv.DictReader(open(robot_trace)))


STARTS = {"first test start": (), "facing a wall": ("--start", "10.6,7.2,0.2")}


@pytest.mark.parametrize("start", STARTS)
@pytest.mark.parametrize("source", ["scan", "ranges"])
def test_the_closed_loop_reproduces_the_in_process_trajectory(tmp_path, model, start, source):
    steps = 300
    extra = STARTS[start]
    ref = reference(tmp_path, model, steps, *extra)
    looped, rob, sim, rows = closed_loop(
        tmp_path, model, steps, *extra, robot_extra=("--ranges",) if source == "ranges" else ())
    assert len(looped) == len(ref) == steps + 1
    worst = max(abs(a[0] - b[0]) + abs(a[1] - b[1]) for a, b in zip(ref, looped))
    # The wire carries ranges as f32: the paths agree to well under a millimetre.
    assert worst < 1e-4, f"largest |Δx|+|Δy| = {worst} m"
    assert [r[3] for r in ref] == [r[3] for r in looped], "crashes differ"
    assert rob["decisions"] == steps and sim["steps"] == steps and rob["undecodable"] == 0
    assert rob["ranges" if source == "ranges" else "scans"] >= steps
    travelled = sum(abs(a[0] - b[0]) + abs(a[1] - b[1]) for a, b in zip(looped, looped[1:]))
    assert travelled > 5.0, f"the robot hardly moved ({travelled} m)"
    nearest = min(float(r[f"s{i}"]) for r in rows for i in range(1, 9))
    if start == "facing a wall":
        assert nearest < 0.6, f"the drive met no obstacle (nearest reading {nearest} m)"
    print(f"\nLabmate DCS, {source}, {start}: {steps} steps agree, largest position difference "
          f"{worst:.2e} m, {sum(r[3] for r in looped)} blocked moves, nearest reading {nearest:.2f} m; "
          f"robot latency median {rob['latency_us']['median']} µs, p99 {rob['latency_us']['p99']} µs")


# --- an independent fake robot -------------------------------------------------

def hand_model(path):
    """Three rules (8 sonar inputs, actions v and omega): open floor → fast and
    straight; an obstacle ahead-left (sonars 2, 3 near) → turn right; ahead-right
    (sonars 1, 8 near) → turn left. All linked, so all take part."""
    def rule(centre, v, w):
        return {"centre": centre, "value": 0.0, "action": [v, w], "sigma": [0.1, 0.1],
                "certainty": [10.0, 10.0]}
    far = [MAX_R] * 8
    left = list(far); left[1] = left[2] = 0.3
    right = list(far); right[0] = right[7] = 0.3
    rules = {"width": 0.3, "inputs": [], "actions": [],
             "rules": [rule(far, 1.0, 0.0), rule(left, 0.2, -0.9), rule(right, 0.2, 0.9)],
             "links": [[1, 2], [0, 2], [0, 1]]}
    path.write_text(json.dumps(rules))
    return rules


def evaluate(rules, s):
    """The network's output: nearest rule, its links, Gaussians relative to it."""
    rs = rules["rules"]
    d = [sum((c - x) ** 2 for c, x in zip(r["centre"], s)) for r in rs]
    b = min(range(len(rs)), key=lambda i: (d[i], i))
    inv = 1.0 / (2 * rules["width"] ** 2)
    w = {b: 1.0}
    for j in rules["links"][b]:
        w[j] = np.exp(-(d[j] - d[b]) * inv)
    total = sum(w.values())
    return [sum(w[i] / total * rs[i]["action"][k] for i in w) for k in range(2)]


def sonar_from_scan(ranges, angle_min, inc):
    """The Labmate's ring read along a scan: min over each cone's rays of the
    nearest beam (no return = cut-off), clamped, from the rim."""
    n = len(ranges)
    out = []
    for a in SONAR_DEG:
        t = MAX_R + RADIUS
        for c in CONE_DEG:
            ang = np.radians(a + c)
            k = int(round(((ang - angle_min) % (2 * np.pi)) / inc)) % n
            r = float(ranges[k])
            if np.isfinite(r):
                t = min(t, r)
        out.append(min(max(t, MIN_R + RADIUS), MAX_R + RADIUS) - RADIUS)
    return out


def twist_of(u):
    v = 0.1 + min(max(u[0], 0.0), 1.0) * (0.4 - 0.1)
    return v, min(max(u[1], -1.0), 1.0) * 1.0


def scan_with(lo_deg, hi_deg, dist):
    """360 beams from −180° every 1°, nothing but for [lo, hi]° at `dist` m from the centre."""
    r = np.full(360, np.inf, dtype=np.float32)
    for i in range(360):
        if lo_deg <= i - 180 <= hi_deg:
            r[i] = dist
    return r


@pytest.fixture
def fake():
    f = FakeRobot()
    yield f
    f.close()


def labmate_robot(fake, model_path, *extra):
    return spawned("robot", "labmate-smoke", "--model", model_path, "--connect", fake.endpoint,
                   "--stale-ms", 300, *extra)


def drive_scans(fake, proc, ranges, n, timeout=20.0):
    start = len(fake.received())
    end = time.monotonic() + timeout
    t = 0.0
    while time.monotonic() < end and len(fake.received()) < start + n:
        assert proc.poll() is None, proc.stderr.read()
        fake.put(fake.scan_pub, cdr(laser_scan(ranges, t=t)))
        t += 0.05
        time.sleep(0.05)
    return [tw for _, tw, _ in fake.received()[start:]]


@pytest.mark.parametrize("side", ["left", "right", "open"])
def test_a_scripted_obstacle_gives_the_models_avoidance_turn(tmp_path, fake, side):
    rules = hand_model(tmp_path / "m.json")
    ranges = {"left": scan_with(5, 55, RADIUS + 0.35), "right": scan_with(-55, -5, RADIUS + 0.35),
              "open": scan_with(1000, 1000, 1.0)}[side]
    s = sonar_from_scan(ranges, -np.pi, 2 * np.pi / 360)
    v, w = twist_of(evaluate(rules, s))
    with labmate_robot(fake, tmp_path / "m.json") as p:
        got = [tw for tw in drive_scans(fake, p, ranges, 4) if tw.linear.x != 0.0]
        assert got, "no Twist"
        for tw in got:
            assert tw.linear.x == pytest.approx(v, abs=1e-6)
            assert tw.angular.z == pytest.approx(w, abs=1e-6)
        code, out, err = interrupt(p)
        assert code == 0, err
        assert fake.received()[-1][1].linear.x == 0.0, "Ctrl-C must leave a zero Twist"
    if side == "left":
        assert w < -0.5, "an obstacle ahead-left must turn the robot right"
    elif side == "right":
        assert w > 0.5
    else:
        assert abs(w) < 1e-6 and v == pytest.approx(0.4)


def range_keys():
    return [key(f"sonar_{i}", "sensor_msgs/msg/Range") for i in range(1, 9)]


def range_msg(r, t):
    return T["sensor_msgs/msg/Range"](header=header(t, "sonar"), radiation_type=0,
                                      field_of_view=0.35, min_range=MIN_R, max_range=MAX_R,
                                      range=float(r), variance=0.0)


def test_range_messages_per_sonar_drive_the_model_and_garbage_is_counted(tmp_path, fake):
    rules = hand_model(tmp_path / "m.json")
    pubs = [fake.session.declare_publisher(k) for k in range_keys()]
    near_left = [np.inf, 0.3, 0.3, np.inf, np.inf, np.inf, np.inf, np.inf]
    expect = twist_of(evaluate(rules, [min(max(x, MIN_R), MAX_R) for x in near_left]))
    with labmate_robot(fake, tmp_path / "m.json", "--ranges") as p:
        end, t = time.monotonic() + 20.0, 0.0
        while time.monotonic() < end and sum(tw.linear.x != 0 for _, tw, _ in fake.received()) < 3:
            assert p.poll() is None, p.stderr.read()
            for i, pub in enumerate(pubs):
                fake.seq += 1
                pub.put(cdr(range_msg(near_left[i], t)), attachment=attachment(fake.seq))
            t += 0.1
            time.sleep(0.1)
        for _, tw, _ in fake.received():
            if tw.linear.x != 0.0:
                assert (tw.linear.x, tw.angular.z) == pytest.approx(expect, abs=1e-6)
        assert expect[1] < -0.5
        sent = time.monotonic()
        for g in [b"", b"\x00\x01\x00\x00", bytes(range(40))]:
            pubs[3].put(g)
        # An undecodable Range stops the robot (zero Twist), and it survives.
        assert wait_for(lambda: any(t > sent and tw.linear.x == 0.0 and tw.angular.z == 0.0
                                    for t, tw, _ in fake.received()), timeout=5.0)
        time.sleep(0.3)
        assert p.poll() is None, p.stderr.read()
        code, out, err = interrupt(p)
    s = summary(out)
    assert s["undecodable"] == 3 and s["decisions"] >= 3, s
    assert "undecodable Range" in err and "panicked" not in err


def test_a_stale_scan_stops_the_labmate_robot(tmp_path, fake):
    hand_model(tmp_path / "m.json")
    with labmate_robot(fake, tmp_path / "m.json") as p:
        assert drive_scans(fake, p, scan_with(5, 55, 0.7), 2)
        last = time.monotonic()
        assert wait_for(lambda: any(t > last + 0.25 and tw.linear.x == 0.0 and tw.angular.z == 0.0
                                    for t, tw, _ in fake.received()), timeout=5.0)
        code, out, err = interrupt(p)
    assert "no sonar reading for 300 ms" in err
    assert summary(out)["stale_stops"] == 1


@pytest.mark.parametrize("args, says", [
    (["course-calvin", "--rules", "x.rules"], "the course vehicles take no --rules"),
    (["course-bob", "--set", "navigation.emergency_path=present"], "line detectors"),
    (["navigation-compare", "--controller", "lcs"], "learns during the run"),
    (["mux6"], "the multiplexer or Woods, which read no range sensor"),
    (["cartpole-dcs"], "only the Labmate's DCS model"),
    (["labmate-smoke"], "--model"),
    (["labmate-smoke", "--rules", "x.rules"], "not --rules"),
    (["labmate-smoke", "--model", "/nonexistent.json"], "nonexistent"),
    (["animat", "--model", "m.json"], "the animat runs a rule file"),
])
def test_robots_without_a_mapping_are_refused_with_the_reason(args, says):
    p = armyant("robot", *args, "--connect", "tcp/127.0.0.1:9", check=False, timeout=30)
    assert p.returncode == 2, p.stderr
    assert says in p.stderr, p.stderr


def test_a_file_that_is_not_a_labmate_model_is_refused(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"width": 0.3, "rules": [
        {"centre": [1.0, 2.0], "value": 0, "action": [0.1, 0.0], "sigma": [1, 1], "certainty": [1, 1]}]}))
    p = armyant("robot", "labmate-smoke", "--model", bad, "--connect", "tcp/127.0.0.1:9",
                check=False, timeout=30)
    assert p.returncode == 2 and "8 sonar inputs" in p.stderr, p.stderr


# --- the SSX cave navigators -------------------------------------------------

CAVE_RADIUS = 0.3


def cave_robot(fake, *extra):
    return spawned("robot", "ssx-fuzzy", "--connect", fake.endpoint, "--stale-ms", 300, *extra)


def drive_cave(fake, proc, ranges, n, timeout=20.0):
    start = len(fake.received())
    end = time.monotonic() + timeout
    t = 0.0
    while time.monotonic() < end and len(fake.received()) < start + n:
        assert proc.poll() is None, proc.stderr.read()
        fake.send(ranges, t)
        t += 0.05
        time.sleep(0.05)
    return [tw for _, tw, _ in fake.received()[start:] if tw.linear.x != 0.0 or tw.angular.z != 0.0]


@pytest.mark.parametrize("controller", ["fuzzy", "subsumption"])
@pytest.mark.parametrize("side", ["left", "right", "ahead", "open"])
def test_a_cave_navigator_turns_away_from_a_near_echo(fake, controller, side):
    """An echo 0.3 m from the rim on the left (the 90° beam) veers the robot
    right, on the right left; dead ahead both rule bases turn left (SSX: "ahead
    and near → hard left"; subsumption: away from a bearing under 0.2 rad is
    left); nothing near, with the goal ahead: straight on."""
    ranges = {"left": scan_with(82, 98, CAVE_RADIUS + 0.3),
              "right": scan_with(-98, -82, CAVE_RADIUS + 0.3),
              "ahead": scan_with(-8, 8, CAVE_RADIUS + 0.3),
              "open": scan_with(1000, 1000, 1.0)}[side]
    with cave_robot(fake, "--controller", controller) as p:
        got = drive_cave(fake, p, ranges, 4)
        code, out, err = interrupt(p)
        assert code == 0, err
    assert got, "no Twist"
    w = [tw.angular.z for tw in got]
    assert all(0.0 <= tw.linear.x <= 0.5 + 1e-9 and abs(tw.angular.z) <= 1.5 + 1e-9 for tw in got)
    if side == "left":
        assert all(x < -0.1 for x in w), w
    elif side in ("right", "ahead"):
        assert all(x > 0.1 for x in w), w
    else:
        # Nothing near, the goal dead ahead: straight on, faster than when avoiding.
        assert all(abs(x) < 0.1 for x in w) and got[-1].linear.x > 0.2, got
    assert fake.received()[-1][1].linear.x == 0.0, "Ctrl-C must leave a zero Twist"
    assert summary(out)["undecodable"] == {"scan": 0, "odometry": 0}


def test_a_cave_navigator_stops_on_a_stale_scan(fake):
    with cave_robot(fake) as p:
        assert drive_cave(fake, p, scan_with(15, 35, 0.6), 2)
        last = time.monotonic()
        assert wait_for(lambda: any(t > last + 0.25 and tw.linear.x == 0.0 and tw.angular.z == 0.0
                                    for t, tw, _ in fake.received()), timeout=5.0)
        code, out, err = interrupt(p)
    assert "no LaserScan for 300 ms" in err and summary(out)["stale_stops"] == 1


def cave_loop(tmp, controller, steps):
    port = free_port()
    sim_trace = tmp / f"sim-{controller}.csv"
    with spawned("sim-robot", "navigation-compare", "--listen", f"tcp/127.0.0.1:{port}", "--lockstep",
                 "--steps", steps, "--idle-exit", 30, "--trace", sim_trace) as sim:
        with spawned("robot", "navigation-compare", "--controller", controller, "--connect",
                     f"tcp/127.0.0.1:{port}", "--lockstep", "--steps", steps, "--idle-exit", 30) as rob:
            r_out, r_err = rob.communicate(timeout=300)
            assert rob.returncode == 0, r_err
        s_out, s_err = sim.communicate(timeout=30)
        assert sim.returncode == 0, s_err
    return trace(sim_trace), summary(r_out), summary(s_out)


def cave_reference(tmp, controller):
    out = tmp / f"in-process-{controller}.csv"
    s = summary(armyant("robot", "navigation-compare", "--controller", controller, "--in-process",
                        "--trace", out).stdout)
    assert s["reached"] and s["collisions"] == 0, s
    return trace(out)


def test_the_cave_subsumption_network_reproduces_its_in_process_run_to_the_goal(tmp_path):
    ref = cave_reference(tmp_path, "subsumption")
    steps = len(ref) - 1
    looped, rob, sim = cave_loop(tmp_path, "subsumption", steps)
    assert len(looped) == len(ref)
    worst = max(abs(a[0] - b[0]) + abs(a[1] - b[1]) for a, b in zip(ref, looped))
    assert worst < 1e-6, f"largest |Δx|+|Δy| = {worst} m"
    assert rob["decisions"] == steps and rob["undecodable"] == {"scan": 0, "odometry": 0}
    gx, gy = 18.5, 18.5
    assert np.hypot(looped[-1][0] - gx, looped[-1][1] - gy) < 0.5, looped[-1]
    print(f"\ncave subsumption: {steps} steps to the goal agree, largest position difference {worst:.2e} m; "
          f"robot latency median {rob['latency_us']['median']} µs, p99 {rob['latency_us']['p99']} µs")


def test_the_ssx_navigator_reaches_the_caves_goal_over_the_wire(tmp_path):
    """Not step for step: the nearest echo's beam is a discontinuous choice, and
    at the cave's symmetric start (a corner, heading along its diagonal) the
    two beams either side of ahead tie; the wire's f32 ranges and the scan's
    0.1° beams break the tie the other way from the simulator's f64 casts, so
    the paths part after a few steps. Both reach the goal without contact."""
    ref = cave_reference(tmp_path, "fuzzy")
    looped, rob, sim = cave_loop(tmp_path, "fuzzy", 1200)
    d = [np.hypot(x - 18.5, y - 18.5) for x, y, _, _ in looped]
    reached = next((k for k, v in enumerate(d) if v < 0.5), None)
    assert reached is not None, f"the goal was not reached (nearest {min(d):.2f} m)"
    assert sum(r[3] for r in looped[:reached + 1]) == 0, "contacts on the way"
    agree = next(k for k, (a, b) in enumerate(zip(ref, looped)) if abs(a[0] - b[0]) + abs(a[1] - b[1]) > 1e-6)
    print(f"\ncave SSX fuzzy: goal reached over the wire at step {reached} (in-process: {len(ref) - 1}), "
          f"no contact; the paths agree for the first {agree} steps")


@pytest.mark.parametrize("scenario, sonars, max_range", [("labmate-smoke", 8, MAX_R), ("ssx-fuzzy", 9, 3.0 - 0.3)])
def test_sim_robot_publishes_one_range_per_sonar(scenario, sonars, max_range):
    """Where the robot has a sonar ring (the Labmate's eight, the cave's nine
    acoustic beams), `sim-robot` publishes one `sensor_msgs/Range` per sonar,
    read here with rosbags."""
    port = free_port()
    c = zenoh.Config()
    c.insert_json5("mode", '"peer"')
    c.insert_json5("connect/endpoints", json.dumps([f"tcp/127.0.0.1:{port}"]))
    c.insert_json5("scouting/multicast/enabled", "false")
    got = {}
    with spawned("sim-robot", scenario, "--listen", f"tcp/127.0.0.1:{port}", "--lockstep",
                 "--idle-exit", 10) as sim:
        time.sleep(0.3)
        s = zenoh.open(c)
        try:
            subs = [s.declare_subscriber(
                key(f"sonar_{i}", "sensor_msgs/msg/Range"),
                lambda sample, i=i: got.__setitem__(
                    i, TS.deserialize_cdr(sample.payload.to_bytes(), "sensor_msgs/msg/Range")))
                for i in range(1, sonars + 2)]
            assert wait_for(lambda: len(got) >= sonars, timeout=10.0), (sorted(got), sim.poll())
            time.sleep(0.3)
            del subs
        finally:
            s.close()
    assert sorted(got) == list(range(1, sonars + 1)), "one Range per sonar, no more"
    for i, r in got.items():
        assert r.header.frame_id == f"sonar_{i}" and r.radiation_type == 0
        assert r.max_range == pytest.approx(max_range, abs=1e-6)
        assert r.range > 0 and (np.isinf(r.range) or r.range <= max_range + 1e-6)
