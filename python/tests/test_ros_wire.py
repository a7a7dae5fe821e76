"""Golden vectors for armyant's ROS 2 wire format (issue 18): CDR bytes and
RIHS01 type hashes produced here by the `rosbags` package, compared with
armyant's encoding both ways (armyant encodes from JSON and must give
rosbags' bytes; armyant decodes rosbags' bytes and must give its fields)."""

import json
import math
import struct

import numpy as np
import pytest
from rosbags.typesys import Stores, get_typestore

from ros_support import TS, T, armyant, cdr, header, laser_scan, odometry


def f32(x):
    """x as the float32 it is on the wire."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def twist_msg():
    v = T["geometry_msgs/msg/Vector3"]
    return T["geometry_msgs/msg/Twist"](
        linear=v(x=0.2, y=-1e-3, z=3.25), angular=v(x=-0.0, y=1e300, z=0.5)
    )


def scan_msg():
    rng = np.random.default_rng(18)
    return laser_scan(rng.uniform(0.1, 3.4, size=37), t=1234.5678, angle_min=-1.25, increment=0.0625)


def range_msg(store=TS):
    kw = dict(
        header=T["std_msgs/msg/Header"](
            stamp=T["builtin_interfaces/msg/Time"](sec=7, nanosec=999_999_999), frame_id="sonar_3"
        ),
        radiation_type=0,
        field_of_view=0.3490658503988659,
        min_range=0.15,
        max_range=6.0,
        range=1.75,
    )
    if store is TS:
        kw["variance"] = 0.0025
    return store.types["sensor_msgs/msg/Range"](**kw)


def odom_msg():
    o = odometry(x=1.5, y=-0.25, yaw=2.5, t=42.125)
    o.pose.covariance[:] = np.arange(36) * 0.5
    o.twist.covariance[:] = -np.arange(36) * 0.25
    o.twist.twist.linear.x = 0.22
    o.twist.twist.angular.z = -1.0
    return o


def image_msg(encoding="mono8", w=5, h=3):
    """An image whose rows are padded (step > width · bytes per pixel)."""
    bpp = {"mono8": 1, "mono16": 2, "rgb8": 3, "bgr8": 3}[encoding]
    step = w * bpp + 3
    rng = np.random.default_rng(18)
    return T["sensor_msgs/msg/Image"](
        header=T["std_msgs/msg/Header"](
            stamp=T["builtin_interfaces/msg/Time"](sec=12, nanosec=345), frame_id="camera_left"
        ),
        height=h, width=w, encoding=encoding, is_bigendian=0, step=step,
        data=rng.integers(0, 256, size=step * h, dtype=np.uint8),
    )


def to_json(msg):
    """A rosbags message as the JSON armyant reads (ROS field names)."""
    if hasattr(msg, "__dataclass_fields__"):
        return {k: to_json(getattr(msg, k)) for k in msg.__dataclass_fields__ if k != "__msgtype__" and not k.isupper()}
    if isinstance(msg, np.ndarray):
        return [to_json(x) for x in msg.tolist()]
    if isinstance(msg, (np.floating, float)):
        return float(msg)
    if isinstance(msg, (np.integer, int)):
        return int(msg)
    return msg


def same(expected, got, path="", single=False):
    """Compares rosbags' fields with armyant's decoded JSON; float32 fields
    are compared as float32, NaN/inf (JSON null) as not finite."""
    if isinstance(expected, dict):
        assert set(expected) == set(got), path
        for k in expected:
            same(expected[k], got[k], f"{path}.{k}", single)
    elif isinstance(expected, list):
        assert len(expected) == len(got), path
        for i, (e, g) in enumerate(zip(expected, got)):
            same(e, g, f"{path}[{i}]", single)
    elif isinstance(expected, float):
        if not math.isfinite(expected):
            assert got is None, path
        elif single:
            assert f32(got) == f32(expected), f"{path}: {got} != {expected}"
        else:
            assert got == expected, f"{path}: {got!r} != {expected!r}"
    else:
        assert got == expected, f"{path}: {got!r} != {expected!r}"


CASES = [
    ("twist", twist_msg, False),
    ("laser-scan", scan_msg, True),
    ("range", range_msg, True),
    ("odometry", odom_msg, False),
    ("image", image_msg, False),
    ("image", lambda: image_msg("rgb8", w=4, h=2), False),
]


IDS = [f"{c[0]}-{i}" for i, c in enumerate(CASES)]


@pytest.mark.parametrize("kind,make,single", CASES, ids=IDS)
def test_armyant_encodes_rosbags_bytes(kind, make, single):
    msg = make()
    want = cdr(msg)
    got = armyant("ros", "encode", kind, json.dumps(to_json(msg))).stdout.strip()
    assert got == want.hex()


@pytest.mark.parametrize("kind,make,single", CASES, ids=IDS)
def test_armyant_decodes_rosbags_bytes(kind, make, single):
    msg = make()
    got = json.loads(armyant("ros", "decode", kind, cdr(msg).hex()).stdout)
    same(to_json(msg), got, kind, single)


def test_the_twist_of_the_reference_page():
    # ../shared/reference/ros2-zenoh.md: Twist(linear.x = 0.2, angular.z = 0.5) is 52 bytes.
    v = T["geometry_msgs/msg/Vector3"]
    m = T["geometry_msgs/msg/Twist"](linear=v(x=0.2, y=0.0, z=0.0), angular=v(x=0.0, y=0.0, z=0.5))
    b = cdr(m)
    assert len(b) == 52
    got = armyant("ros", "encode", "twist", json.dumps(to_json(m))).stdout.strip()
    assert bytes.fromhex(got) == b


def test_a_truncated_or_oversized_image_is_refused():
    good = cdr(image_msg())
    for n in (3, 20, len(good) // 2, len(good) - 1):
        p = armyant("ros", "decode", "image", good[:n].hex(), check=False)
        assert p.returncode == 2 and "sensor_msgs/msg/Image" in p.stderr, (n, p.stderr)
    big = T["sensor_msgs/msg/Image"](
        header=T["std_msgs/msg/Header"](stamp=T["builtin_interfaces/msg/Time"](sec=0, nanosec=0), frame_id=""),
        height=5000, width=5000, encoding="mono8", is_bigendian=0, step=5000, data=np.zeros(4, dtype=np.uint8),
    )
    p = armyant("ros", "decode", "image", cdr(big).hex(), check=False)
    assert p.returncode == 2 and "over the limit" in p.stderr, p.stderr


def test_not_finite_ranges_decode_as_no_return():
    scan = laser_scan([1.0, float("inf"), float("nan"), 0.5])
    got = json.loads(armyant("ros", "decode", "laser-scan", cdr(scan).hex()).stdout)
    assert got["ranges"][0] == 1.0 and got["ranges"][3] == 0.5
    assert got["ranges"][1] is None and got["ranges"][2] is None


def test_a_humble_range_decodes():
    humble = get_typestore(Stores.ROS2_HUMBLE)
    m = range_msg(humble)
    b = bytes(humble.serialize_cdr(m, "sensor_msgs/msg/Range"))
    got = json.loads(armyant("ros", "decode", "range", b.hex()).stdout)
    assert f32(got["range"]) == f32(1.75) and got["variance"] == 0.0


def test_type_hashes_and_keys_match_rosbags():
    lines = armyant("ros", "keys", "--namespace", "robot1", "--domain", "3").stdout.splitlines()
    seen = {}
    for line in lines:
        ros_type, rihs, key = line.split()
        seen[ros_type] = (rihs, key)
    topics = {
        "geometry_msgs/msg/Twist": "cmd_vel",
        "sensor_msgs/msg/LaserScan": "scan",
        "sensor_msgs/msg/Range": "range",
        "nav_msgs/msg/Odometry": "odom",
        "sensor_msgs/msg/Image": "camera/left/image_raw",
    }
    assert set(seen) == set(topics)
    for ros_type, topic in topics.items():
        want = TS.hash_rihs01(ros_type)
        pkg, _, name = ros_type.split("/")
        assert seen[ros_type][0] == want
        assert seen[ros_type][1] == f"3/robot1/{topic}/{pkg}::msg::dds_::{name}_/{want}"
    bridge = armyant("ros", "keys", "--namespace", "robot1", "--bridge", "dds").stdout.split()
    assert "robot1/cmd_vel" in bridge and "robot1/scan" in bridge


@pytest.mark.parametrize(
    "garbage",
    [b"", b"\x00\x01", b"\x07\x07\x00\x00" + b"\x00" * 60, b"\x00\x01\x00\x00" + b"\xff" * 12],
    ids=["empty", "short", "bad-header", "huge-length"],
)
def test_malformed_payloads_are_refused_not_crashed(garbage):
    p = armyant("ros", "decode", "laser-scan", garbage.hex() or "00", check=False)
    assert p.returncode == 2, p.stderr
    assert "sensor_msgs/msg/LaserScan" in p.stderr
    assert "panicked" not in p.stderr


@pytest.mark.parametrize(
    "args,says",
    [
        (["heartbeat"], "has no robot to drive"),
        (["animat", "--controller", "lcs"], "learns from random rules"),
        (["animat", "--controller", "nope"], "no controller `nope`"),
        (["animat", "--model", "population.json"], "--model"),
        (["animat", "--rules", "/nonexistent/rep-000.rules"], "rep-000.rules"),
        (["animat", "--scale", "0"], "--scale and --hz must be positive"),
        (["animat", "--start", "1,2"], "X,Y,THETA"),
        (["animat", "--namespace", "bad ns"], "not a valid ROS name"),
    ],
    ids=["other-family", "learning", "unknown", "model", "missing-rules", "scale", "start", "namespace"],
)
def test_bad_robot_input_exits_2_before_touching_the_network(args, says):
    p = armyant("robot", *args[:1], "--connect", "tcp/127.0.0.1:9", *args[1:], check=False, timeout=60)
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert says in p.stderr, p.stderr
