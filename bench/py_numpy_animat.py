"""armyant's native animat vector env against a pure-numpy implementation of
the same animat (issue 16), N worlds stepped together with random actions
from numpy, one thread: env-steps per CPU-second at N = 1, 64, 1024.

The numpy animat is written here from the Rust source, vectorised over the
worlds: the SPIE map (a rotated wall, two discs and an ellipse inside square
arena walls; the ellipse held as armyant holds it, a convex 32-gon), the
exact-arc differential step, the four sector detectors (two
goal sectors, two obstacle sectors of 7 rays each, exact ray casts against
the walls, the rectangle and the discs), the seed's payoff and the step
cap. Both sides run the `block` crash model (a declared alternative of
`environment.crash`; the default `slide` needs parry's time-of-impact
search) and a goal radius of 1e-9, so that no world ends during a measurement
and no start pose has to be drawn mid-run from armyant's ChaCha stream: the
numpy worlds start from armyant's start poses.

Equal work, checked: after the timed run the script compares every
world's pose, the sum of the rewards and the count of each sensor bit over
the run; it fails when they differ beyond rounding (trigonometry of the
two libraries may differ in the last bit).

    bench/py_numpy_ratio.sh [ENV_STEPS]
"""

import json
import sys
import time

import numpy as np

from armyant.vector import AnimatVectorEnv

OVERRIDES = {"environment.crash": "block", "environment.goal_radius": 1e-9,
             "environment.max_steps": 10**8}
STEP, RADIUS, HALF_TRACK = 15.0, 1.0, 15.0
GOAL = (350.0, 350.0)
BOUNDS = (-500.0, -500.0, 500.0, 500.0)
RECT = (0.0, 0.0, 160.0, 25.0, -np.pi / 4)  # x, y, half width, half height, angle
DISCS = ((-170.0, 170.0, 60.0), (170.0, -170.0, 60.0))
# The ellipse, as armyant's simulator holds it: a convex 32-gon
# (armyant-sim ELLIPSE_VERTICES) of the ellipse's points.
ELLIPSE = (220.0, 230.0, 50.0, 25.0, np.pi / 6)
_phi = 2 * np.pi * np.arange(32) / 32
_ex, _ey, _erx, _ery, _ea = ELLIPSE
_lx, _ly = _erx * np.cos(_phi), _ery * np.sin(_phi)
POLY = np.stack([_ex + np.cos(_ea) * _lx - np.sin(_ea) * _ly, _ey + np.sin(_ea) * _lx + np.cos(_ea) * _ly], axis=1)
EDGE_A = POLY
EDGE_B = np.roll(POLY, -1, axis=0)
_e = EDGE_B - EDGE_A
NORMALS = np.stack([_e[:, 1], -_e[:, 0]], axis=1) / np.hypot(_e[:, 0], _e[:, 1])[:, None]  # outward (CCW polygon)
OBST_RANGE, GOAL_RANGE = 40.0, 2000.0
OBST_C, OBST_HW = np.radians(25.0), np.radians(35.0)  # sector_pair(60, 10)
GOAL_C, GOAL_HW = np.radians(40.0), np.radians(50.0)  # sector_pair(90, 10)
RAYS = 7
OFFSETS = -OBST_HW + 2 * OBST_HW * np.arange(RAYS) / (RAYS - 1)
W_GOAL, W_ANGLE, W_CRASH = 1.0, 1.0, 2.0
TAU = 2 * np.pi


def wrap(a):
    a = a - TAU * np.floor((a + np.pi) / TAU)
    return np.where(a >= np.pi, a - TAU, a)


def rect_local(x, y):
    rx, ry, _, _, ang = RECT
    c, s = np.cos(-ang), np.sin(-ang)
    dx, dy = x - rx, y - ry
    return c * dx - s * dy, s * dx + c * dy


def rect_distance(x, y):
    lx, ly = rect_local(x, y)
    _, _, hw, hh, _ = RECT
    qx, qy = np.abs(lx) - hw, np.abs(ly) - hh
    outside = np.hypot(np.maximum(qx, 0.0), np.maximum(qy, 0.0))
    return np.where((qx <= 0) & (qy <= 0), 0.0, outside)


def poly_distance(x, y):
    """Distance from points (N,) to the convex polygon (0 inside)."""
    px, py = x[:, None] - EDGE_A[None, :, 0], y[:, None] - EDGE_A[None, :, 1]
    ex, ey = _e[None, :, 0], _e[None, :, 1]
    t = np.clip((px * ex + py * ey) / (ex * ex + ey * ey), 0.0, 1.0)
    d = np.hypot(px - t * ex, py - t * ey).min(axis=1)
    side = px * NORMALS[None, :, 0] + py * NORMALS[None, :, 1]
    return np.where((side <= 0).all(axis=1), 0.0, d)


def poly_ray_hits(ox, oy, dx, dy, max_range):
    """Cyrus-Beck: whether rays (N, R) meet the convex polygon within max_range."""
    nx, ny = NORMALS[:, 0], NORMALS[:, 1]
    num = (EDGE_A[:, 0] - ox[..., None]) * nx + (EDGE_A[:, 1] - oy[..., None]) * ny  # n·(a - o)
    den = dx[..., None] * nx + dy[..., None] * ny  # n·d
    with np.errstate(divide="ignore", invalid="ignore"):
        t = num / den
    enter = np.where(den < 0, t, -np.inf).max(axis=-1)
    leave = np.where(den > 0, t, np.inf).min(axis=-1)
    parallel_out = ((den == 0) & (num < 0)).any(axis=-1)
    return ~parallel_out & (enter <= leave) & (leave >= 0) & (enter <= max_range)


def collides(x, y):
    inside = (x - RADIUS >= BOUNDS[0]) & (x + RADIUS <= BOUNDS[2]) & (y - RADIUS >= BOUNDS[1]) & (y + RADIUS <= BOUNDS[3])
    hit = ~inside | (rect_distance(x, y) < RADIUS) | (poly_distance(x, y) < RADIUS)
    for cx, cy, r in DISCS:
        hit |= np.maximum(np.hypot(x - cx, y - cy) - r, 0.0) < RADIUS
    return hit


def contains_point(x, y):
    out = (x < BOUNDS[0]) | (x > BOUNDS[2]) | (y < BOUNDS[1]) | (y > BOUNDS[3])
    out |= rect_distance(x, y) <= 0.0
    out |= poly_distance(x, y) <= 0.0
    for cx, cy, r in DISCS:
        out |= np.hypot(x - cx, y - cy) <= r
    return out


def ray_hits(ox, oy, dx, dy, max_range):
    """Whether the unit rays (arrays of shape (N, RAYS)) meet anything within max_range."""
    # Arena walls, from the inside: the exit distance.
    ax = np.where(dx > 0, BOUNDS[2] - ox, BOUNDS[0] - ox)
    ay = np.where(dy > 0, BOUNDS[3] - oy, BOUNDS[1] - oy)
    with np.errstate(divide="ignore", invalid="ignore"):
        tx = np.where(dx != 0, ax / dx, np.inf)
        ty = np.where(dy != 0, ay / dy, np.inf)
    hit = np.minimum(tx, ty) <= max_range
    # Discs: the nearer root of |o + t d - c| = r, for t in [0, max].
    for cx, cy, r in DISCS:
        fx, fy = ox - cx, oy - cy
        b = fx * dx + fy * dy
        c = fx * fx + fy * fy - r * r
        disc = b * b - c
        t = -b - np.sqrt(np.maximum(disc, 0.0))
        hit |= (disc >= 0) & (t <= max_range) & (-b + np.sqrt(np.maximum(disc, 0.0)) >= 0)
    # The rectangle: a slab test in its frame.
    _, _, hw, hh, ang = RECT
    lx, ly = rect_local(ox, oy)
    c, s = np.cos(-ang), np.sin(-ang)
    ldx, ldy = c * dx - s * dy, s * dx + c * dy
    with np.errstate(divide="ignore", invalid="ignore"):
        t1x, t2x = (-hw - lx) / ldx, (hw - lx) / ldx
        t1y, t2y = (-hh - ly) / ldy, (hh - ly) / ldy
    tmin = np.maximum(np.minimum(t1x, t2x), np.minimum(t1y, t2y))
    tmax = np.minimum(np.maximum(t1x, t2x), np.maximum(t1y, t2y))
    hit |= (tmax >= np.maximum(tmin, 0.0)) & (tmin <= max_range)
    hit |= poly_ray_hits(np.broadcast_to(ox, dx.shape), np.broadcast_to(oy, dy.shape), dx, dy, max_range)
    return hit.any(axis=1)


def sense(x, y, th):
    """The four detector bits s3 s2 s1 s0 (left/right obstacle, left/right goal), shape (N, 4)."""
    inside = contains_point(x, y)
    bits = []
    for side in (1.0, -1.0):
        a = (th + side * OBST_C)[:, None] + OFFSETS[None, :]
        seen = ray_hits(x[:, None], y[:, None], np.cos(a), np.sin(a), OBST_RANGE)
        bits.append(inside | seen)
    gx, gy = GOAL[0] - x, GOAL[1] - y
    d = np.hypot(gx, gy)
    for side in (1.0, -1.0):
        rel = wrap(np.arctan2(gy, gx) - th - side * GOAL_C)
        bits.append((d == 0) | ((d <= GOAL_RANGE) & (np.abs(rel) <= GOAL_HW)))
    return np.stack(bits, axis=1).astype(np.int8)


def bearing_error(x, y, th):
    return np.abs(wrap(np.arctan2(GOAL[1] - y, GOAL[0] - x) - th))


def step(x, y, th, actions):
    left = (actions & 1) != 0
    right = (actions & 2) != 0
    vl, vr = np.where(left, STEP, 0.0), np.where(right, STEP, 0.0)
    v = 0.5 * (vr + vl)
    dtheta = (vr - vl) / (2.0 * HALF_TRACK)
    half = 0.5 * dtheta
    with np.errstate(divide="ignore", invalid="ignore"):
        chord = np.where(np.abs(half) < 1e-9, v, v * np.sin(half) / half)
    a = th + half
    nx, ny, nth = x + chord * np.cos(a), y + chord * np.sin(a), wrap(th + dtheta)
    before_d = np.hypot(GOAL[0] - x, GOAL[1] - y)
    before_a = bearing_error(x, y, th)
    crashed = collides(nx, ny)
    x2, y2 = np.where(crashed, x, nx), np.where(crashed, y, ny)
    f_goal = np.hypot(GOAL[0] - x2, GOAL[1] - y2) < before_d
    f_angle = bearing_error(x2, y2, nth) < before_a
    g = lambda f: np.where(f, 1.0, -0.5)  # noqa: E731
    reward = W_GOAL * g(f_goal) + W_ANGLE * g(f_angle) - W_CRASH * crashed
    return x2, y2, nth, reward, sense(x2, y2, nth)


def run_armyant(n, actions):
    env = AnimatVectorEnv(num_envs=n, copy=False, overrides=OVERRIDES)
    env.reset(seed=0)
    start = tuple(np.array(v) for v in env._core.poses())
    rewards, bits = 0.0, np.zeros(4, dtype=np.int64)
    t0 = time.process_time()
    ended = 0
    for a in actions:
        obs, r, te, tr, _ = env.step(a)
        rewards += float(r.sum())
        bits += obs.sum(axis=0)
        ended += int(te.sum() + tr.sum())
    dt = time.process_time() - t0
    if ended:
        sys.exit(f"{ended} armyant worlds ended mid-run: the numpy side does not reset")
    return dt, start, tuple(np.array(v) for v in env._core.poses()), rewards, bits


def run_numpy(start, actions):
    x, y, th = (v.copy() for v in start)
    rewards, bits = 0.0, np.zeros(4, dtype=np.int64)
    t0 = time.process_time()
    for a in actions:
        x, y, th, r, obs = step(x, y, th, a)
        rewards += float(r.sum())
        bits += obs.sum(axis=0)
    dt = time.process_time() - t0
    return dt, (x, y, th), rewards, bits


def main():
    budget = float(sys.argv[1]) if len(sys.argv) > 1 else 2e5
    for n in (1, 64, 1024):
        steps = max(int(budget / n), 200)
        actions = np.random.default_rng(n).integers(0, 4, size=(steps, n))
        dt_a, start, end_a, rew_a, bits_a = run_armyant(n, actions)
        dt_n, end_n, rew_n, bits_n = run_numpy(start, actions)
        pose_err = max(float(np.max(np.abs(a - b))) for a, b in zip(end_a[:2], end_n[:2]))
        heading_err = float(np.max(np.abs(wrap(end_a[2] - end_n[2]))))
        if pose_err > 1e-6 or heading_err > 1e-9 or abs(rew_a - rew_n) > 1e-6 * max(1.0, abs(rew_a)) \
                or not np.array_equal(bits_a, bits_n):
            sys.exit(f"unequal work at N={n}: pose error {pose_err}, heading error {heading_err}, "
                     f"rewards {rew_a} vs {rew_n}, sensor bits {bits_a} vs {bits_n}")
        print(json.dumps({"N": n, "env_steps": n * steps, "armyant_steps_per_cpu_s": round(n * steps / dt_a),
                          "numpy_steps_per_cpu_s": round(n * steps / dt_n), "ratio": round(dt_n / dt_a, 1),
                          "max_pose_error": pose_err, "reward_sum": rew_a, "sensor_bit_counts": bits_a.tolist()}),
              flush=True)


if __name__ == "__main__":
    main()
