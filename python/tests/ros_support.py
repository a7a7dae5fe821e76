"""Helpers shared by the ROS 2 bridge tests (issue 18): the armyant binary,
free loopback ports, processes that are always cleaned up, and an
independent encoder (the `rosbags` package) for the messages."""

import contextlib
import json
import os
import signal
import socket
import subprocess
import time

import numpy as np
from rosbags.typesys import Stores, get_typestore

ARMYANT = os.environ.get("ARMYANT_BIN", "target/debug/armyant")
TS = get_typestore(Stores.ROS2_JAZZY)
T = TS.types


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def armyant(*args, timeout=120, check=True):
    """Runs armyant to completion; returns the CompletedProcess."""
    p = subprocess.run(
        [ARMYANT, *map(str, args)], capture_output=True, text=True, timeout=timeout
    )
    if check and p.returncode != 0:
        raise AssertionError(
            f"armyant {' '.join(map(str, args))} exited {p.returncode}:\n{p.stderr}"
        )
    return p


@contextlib.contextmanager
def spawned(*args):
    """Starts armyant in the background; kills it (by its own pid) on exit."""
    p = subprocess.Popen(
        [ARMYANT, *map(str, args)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        yield p
    finally:
        if p.poll() is None:
            p.kill()
        p.wait(timeout=10)


def interrupt(p, timeout=15):
    """Ctrl-C: SIGINT, then wait; returns (code, stdout, stderr)."""
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=timeout)
    return p.returncode, out, err


def summary(stdout):
    """The JSON summary line armyant robot / sim-robot print at exit."""
    lines = [l for l in stdout.splitlines() if l.startswith("{")]
    assert lines, f"no summary in {stdout!r}"
    return json.loads(lines[-1])


def stamp(t):
    sec = int(t)
    return T["builtin_interfaces/msg/Time"](sec=sec, nanosec=int(round((t - sec) * 1e9)))


def header(t, frame):
    return T["std_msgs/msg/Header"](stamp=stamp(t), frame_id=frame)


def laser_scan(ranges, t=0.0, angle_min=-np.pi, increment=None, range_max=3.5):
    ranges = np.asarray(ranges, dtype=np.float32)
    if increment is None:
        increment = 2 * np.pi / len(ranges)
    return T["sensor_msgs/msg/LaserScan"](
        header=header(t, "base_scan"),
        angle_min=float(angle_min),
        angle_max=float(angle_min + increment * (len(ranges) - 1)),
        angle_increment=float(increment),
        time_increment=0.0,
        scan_time=0.1,
        range_min=0.12,
        range_max=float(range_max),
        ranges=ranges,
        intensities=np.zeros(0, dtype=np.float32),
    )


def odometry(x=0.0, y=0.0, yaw=0.0, t=0.0):
    g = T
    q = g["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=np.sin(yaw / 2), w=np.cos(yaw / 2))
    pose = g["geometry_msgs/msg/Pose"](
        position=g["geometry_msgs/msg/Point"](x=x, y=y, z=0.0), orientation=q
    )
    v = g["geometry_msgs/msg/Vector3"]
    tw = g["geometry_msgs/msg/Twist"](linear=v(x=0.0, y=0.0, z=0.0), angular=v(x=0.0, y=0.0, z=0.0))
    return g["nav_msgs/msg/Odometry"](
        header=header(t, "odom"),
        child_frame_id="base_link",
        pose=g["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=np.zeros(36)),
        twist=g["geometry_msgs/msg/TwistWithCovariance"](twist=tw, covariance=np.zeros(36)),
    )


def cdr(msg):
    return bytes(TS.serialize_cdr(msg, msg.__msgtype__))


def wait_for(pred, timeout, every=0.02):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return True
        time.sleep(every)
    return pred()
