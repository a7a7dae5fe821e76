"""The obstacle-course vehicles on ROS 2 (issue 18): CALVIN's and BOB's
subsumption networks read camera `sensor_msgs/Image`s (binarised) and five
`sensor_msgs/Range`s, and steer the cart with an Ackermann `Twist`.

- Closed loop: `armyant robot course-calvin|course-bob` against `armyant
  sim-robot … --lockstep` on loopback reproduces the in-process run
  (`armyant robot … --in-process`, the family's own `run_course`, itself
  checked against `armyant run`'s track.csv) step for step, to within the
  float32 rounding of the sonar ranges on the wire.
- An independent fake course robot (`eclipse-zenoh` + `rosbags`) sends
  garbage images: they are counted and survived; images that stop coming
  stop the robot."""

import csv
import json
import threading
import time

import numpy as np
import zenoh

from ros_support import TS, T, armyant, cdr, free_port, header, interrupt, spawned, summary, wait_for

CALVIN = ["--set", "navigation.course_length_m=60"]
# BOB on its tuned avoidance (course-bob's 1996 run raced range 2 m, gain
# 0.75, no curve rule; untuned, BOB leaves the lane on every layout).
BOB = ["--avoid", "2,0.75,inf"]


def rows(path):
    return list(csv.DictReader(open(path)))


def in_process(tmp, scenario, *extra):
    ref = tmp / f"{scenario}-ref.csv"
    p = armyant("robot", scenario, "--in-process", "--trace", ref, *extra)
    return rows(ref), summary(p.stdout)


def closed_loop(tmp, scenario, common, robot_only):
    port = free_port()
    sim_trace, robot_trace = tmp / "sim.csv", tmp / "robot.csv"
    with spawned("sim-robot", scenario, "--listen", f"tcp/127.0.0.1:{port}", "--lockstep",
                 "--idle-exit", 30, "--trace", sim_trace, *common) as sim:
        with spawned("robot", scenario, "--connect", f"tcp/127.0.0.1:{port}", "--lockstep",
                     "--idle-exit", 3, "--trace", robot_trace, *common, *robot_only) as rob:
            r_out, r_err = rob.communicate(timeout=300)
            assert rob.returncode == 0, r_err
        s_out, s_err = sim.communicate(timeout=60)
        assert sim.returncode == 0, s_err
    return rows(sim_trace), rows(robot_trace), summary(r_out), summary(s_out)


def check(tmp, scenario, common=(), robot_only=()):
    ref, ref_summary = in_process(tmp, scenario, *common, *robot_only)
    sim, trace, rob, s = closed_loop(tmp, scenario, common, robot_only)
    n = len(ref)
    # The simulator's trace has the start and the pose after each command;
    # the in-process one the pose before each: the first n rows are the same.
    assert len(sim) == n + 1, (len(sim), n)
    worst = max(abs(float(a[k]) - float(b[k])) for a, b in zip(ref, sim) for k in ("x", "y", "theta"))
    # The sonar ranges travel as float32 (sensor_msgs/Range): the avoidance
    # steering, continuous in the range, differs by its rounding.
    assert worst < 1e-4, f"largest difference {worst}"
    assert rob["decisions"] == n and s["steps"] == n and s["over"] is True
    assert rob["undecodable"] == {"image": 0, "range": 0} and s["undecodable_commands"] == 0
    assert s["completed"] == ref_summary["completed"] and s["collisions"] == ref_summary["collisions"]
    travelled = float(sim[-1]["x"]) - float(sim[0]["x"])
    assert travelled > 10.0, travelled
    print(f"\n{scenario}: {n} steps agree; largest |Δ| (x, y m; θ rad) {worst:.2e}; "
          f"robot latency (last image in → Twist out) median {rob['latency_us']['median']} µs, "
          f"p99 {rob['latency_us']['p99']} µs")
    return ref_summary, trace


def test_the_in_process_reference_is_the_runs_own_track(tmp_path):
    out = tmp_path / "run"
    armyant("run", "course-calvin", "--out", out, "--set", "navigation.avoid_tuning=none",
            "--set", "scenario.seeds=1", "--set", "navigation.attempts=1", *CALVIN)
    track = [r for r in rows(out / "track.csv") if r["condition"] == "calvin"]
    ref, _ = in_process(tmp_path, "course-calvin", *CALVIN)
    assert len(track) == len(ref) > 100
    # track.csv rounds to millimetres.
    assert max(abs(float(a[k]) - float(b[k])) for a, b in zip(track, ref) for k in ("x", "y")) <= 5e-4


def test_calvin_over_ros_reproduces_the_in_process_run_and_its_video_switch(tmp_path):
    ref_summary, trace = check(tmp_path, "course-calvin", common=CALVIN)
    assert ref_summary["completed"] is True
    cams = [r["camera"] for r in trace]
    switches = sum(a != b for a, b in zip(cams, cams[1:]))
    assert switches == ref_summary["switches"] > 0, (switches, ref_summary)


def test_bob_over_ros_reproduces_the_in_process_run(tmp_path):
    ref_summary, trace = check(tmp_path, "course-bob", robot_only=BOB)
    assert ref_summary["completed"] is True
    assert {r["camera"] for r in trace} == {"0"}


# --- an independent fake course robot --------------------------------------


def key(topic, ros_type):
    pkg, _, name = ros_type.split("/")
    return f"0/{topic}/{pkg}::msg::dds_::{name}_/{TS.hash_rihs01(ros_type)}"


def image(t, lit_cols=(), w=32, h=16, encoding="mono8"):
    """BOB's forward view: dark grass, paint in `lit_cols`."""
    px = np.zeros((h, w), dtype=np.uint8)
    for c in lit_cols:
        px[:, c] = 255
    return T["sensor_msgs/msg/Image"](
        header=header(t, "camera_forward"), height=h, width=w, encoding=encoding,
        is_bigendian=0, step=w, data=px.reshape(-1),
    )


def bumper(t, name, pressed):
    """A bumper bank as a fixed-distance Range: −inf a contact, +inf none."""
    return T["sensor_msgs/msg/Range"](
        header=header(t, f"bumper_{name}"), radiation_type=1, field_of_view=0.0,
        min_range=0.0, max_range=0.0, range=float("-inf") if pressed else float("inf"), variance=0.0,
    )


def sonar(t, i, r=6.0):
    return T["sensor_msgs/msg/Range"](
        header=header(t, f"sonar_{i}"), radiation_type=0, field_of_view=0.3,
        min_range=0.2, max_range=6.0, range=float("inf") if r >= 6.0 else r, variance=0.0,
    )


class FakeCourse:
    def __init__(self):
        from zenoh.ext import Int64, z_serialize

        self._att = lambda seq: z_serialize((Int64(seq), Int64(time.time_ns()), bytes(16))).to_bytes()
        self.port = free_port()
        c = zenoh.Config()
        c.insert_json5("mode", '"peer"')
        c.insert_json5("listen/endpoints", json.dumps([f"tcp/127.0.0.1:{self.port}"]))
        c.insert_json5("connect/endpoints", "[]")
        c.insert_json5("scouting/multicast/enabled", "false")
        self.session = zenoh.open(c)
        self.image_pub = self.session.declare_publisher(
            key("camera/forward/image_raw", "sensor_msgs/msg/Image"))
        self.sonar_pubs = [self.session.declare_publisher(key(f"sonar_{i}", "sensor_msgs/msg/Range"))
                           for i in range(1, 6)]
        self.bumper_pubs = [self.session.declare_publisher(key(f"bumper_{b}", "sensor_msgs/msg/Range"))
                            for b in ("left", "centre", "right")]
        self.seq = 0
        self.lock = threading.Lock()
        self.twists = []
        self.sub = self.session.declare_subscriber(
            key("cmd_vel", "geometry_msgs/msg/Twist").rsplit("/", 1)[0] + "/*", self._on)

    def _on(self, sample):
        m = TS.deserialize_cdr(sample.payload.to_bytes(), "geometry_msgs/msg/Twist")
        with self.lock:
            self.twists.append((time.monotonic(), m))

    def received(self):
        with self.lock:
            return list(self.twists)

    def put(self, pub, payload):
        self.seq += 1
        pub.put(payload, attachment=self._att(self.seq))

    def send(self, t, img=None, sonars=True, bumped=False):
        if sonars:
            for i, p in enumerate(self.sonar_pubs, 1):
                self.put(p, cdr(sonar(t, i)))
            for b, p in zip(("left", "centre", "right"), self.bumper_pubs):
                self.put(p, cdr(bumper(t, b, bumped and b == "centre")))
        self.put(self.image_pub, img if img is not None else cdr(image(t, lit_cols=(4, 27))))

    def close(self):
        self.session.close()


def moving(tw):
    return [m for _, m in tw if m.linear.x != 0.0]


def test_garbage_images_are_counted_and_survived_and_stale_images_stop_the_robot():
    f = FakeCourse()
    good = cdr(image(0.0, lit_cols=(4, 27)))
    huge = bytearray(good)
    # height and width (u32 after the header's stamp and frame) set to 65535.
    off = 4 + 8 + 4 + len("camera_forward") + 1
    off += (-off + 4) % 4
    huge[off:off + 8] = (65535).to_bytes(4, "little") * 2
    garbage = [
        b"",
        b"\x00\x01\x00\x00",
        good[: len(good) // 2],
        bytes(huge),
        cdr(image(0.0, encoding="rgba8")),
        cdr(T["sensor_msgs/msg/Image"](header=header(0.0, "c"), height=4, width=4, encoding="mono8",
                                       is_bigendian=0, step=4, data=np.zeros(15, dtype=np.uint8))),
    ]
    try:
        with spawned("robot", "course-bob", "--connect", f"tcp/127.0.0.1:{f.port}",
                     "--stale-ms", 400, *BOB) as p:
            t = 0.0
            end = time.monotonic() + 20
            while not moving(f.received()) and time.monotonic() < end:
                assert p.poll() is None, p.stderr.read()
                f.send(t)
                t += 1 / 6
                time.sleep(1 / 6)
            assert moving(f.received()), "no Twist from good images"
            assert all(m.linear.x > 0 for m in moving(f.received()))
            # The centre bumper pressed: the emergency layer backs up.
            n = len(f.received())
            end = time.monotonic() + 10
            while not any(m.linear.x < 0 for _, m in f.received()[n:]) and time.monotonic() < end:
                f.send(t, bumped=True)
                t += 1 / 6
                time.sleep(1 / 6)
            assert any(m.linear.x < 0 for _, m in f.received()[n:]), "no back-up on a bumper contact"
            for g in garbage:
                f.send(t, img=g)
                t += 1 / 6
                time.sleep(0.05)
            assert p.poll() is None, p.stderr.read()
            n = len(f.received())
            end = time.monotonic() + 10
            while len(moving(f.received()[n:])) < 3 and time.monotonic() < end:
                f.send(t)
                t += 1 / 6
                time.sleep(1 / 6)
            assert len(moving(f.received()[n:])) >= 3, "no Twist after the garbage"
            # Sonars and bumpers go on, images stop: a zero Twist within the stale time.
            last_image = time.monotonic()
            while time.monotonic() < last_image + 1.0:
                for i, pub in enumerate(f.sonar_pubs, 1):
                    f.put(pub, cdr(sonar(t, i)))
                for b, pub in zip(("left", "centre", "right"), f.bumper_pubs):
                    f.put(pub, cdr(bumper(t, b, False)))
                t += 1 / 6
                time.sleep(1 / 6)
            assert wait_for(lambda: any(ts > last_image + 0.3 and m.linear.x == 0.0 and m.angular.z == 0.0
                                        for ts, m in f.received()), timeout=3.0)
            code, out, err = interrupt(p)
        assert code == 0, err
        s = summary(out)
        assert s["undecodable"]["image"] == len(garbage), s
        assert s["stale_stops"] >= 1, s
        assert "undecodable Image" in err and "panicked" not in err
        assert "no complete set of images and ranges for 400 ms" in err
    finally:
        f.close()


def test_the_emergency_path_layer_is_refused_before_the_network():
    p = armyant("robot", "course-calvin", "--connect", "tcp/127.0.0.1:9",
                "--set", "navigation.emergency_path=present", check=False, timeout=60)
    assert p.returncode == 2, p.stderr
    assert "line detectors" in p.stderr
    q = armyant("robot", "course-bob", "--connect", "tcp/127.0.0.1:9", "--vehicle", "calvin",
                check=False, timeout=60)
    assert q.returncode == 2 and "no vehicle `calvin`" in q.stderr, q.stderr


def test_calvin_drives_a_real_time_sim_robot(tmp_path):
    """No lock-step: the simulated cart runs at its 6 Hz in wall-clock time
    and CALVIN decides on each complete set of images and ranges."""
    port = free_port()
    with spawned("sim-robot", "course-calvin", "--listen", f"tcp/127.0.0.1:{port}",
                 "--idle-exit", 20, "--trace", tmp_path / "sim.csv", *CALVIN) as sim:
        with spawned("robot", "course-calvin", "--connect", f"tcp/127.0.0.1:{port}",
                     "--steps", 30, "--idle-exit", 20, *CALVIN) as rob:
            out, err = rob.communicate(timeout=90)
            assert rob.returncode == 0, err
        sim.terminate()
        s_out, _ = sim.communicate(timeout=30)
    s = summary(out)
    assert s["decisions"] == 30 and s["undecodable"] == {"image": 0, "range": 0}, s
    assert s["stale_stops"] == 0, s
    track = rows(tmp_path / "sim.csv")
    # Cruising at 0.894 m/s for about 5 s.
    assert float(track[-1]["x"]) - float(track[0]["x"]) > 2.0, (track[0], track[-1])
    assert summary(s_out)["undecodable_commands"] == 0
    print(f"\nreal time: latency (last image in → Twist out) median {s['latency_us']['median']} µs, "
          f"p99 {s['latency_us']['p99']} µs (n={s['latency_us']['n']})")


def test_bob_under_glare_with_a_bumper_contact_reproduces_the_in_process_run(tmp_path):
    # Seed 2, layout 3, with the scenario's glare: BOB hits a bale at step
    # 323, backs up on its bumper emergency, and later leaves the lane.
    ref_summary, trace = check(tmp_path, "course-bob", common=["--seed", 2, "--rep", 3, "--glare"],
                               robot_only=["--avoid", "2,0.5,0.05"])
    assert ref_summary["collisions"] >= 1, ref_summary
    assert any(r["bumpers"] != "000" for r in trace)
    assert any(r["layer"] == "emergency obstacle avoidance" for r in trace)
