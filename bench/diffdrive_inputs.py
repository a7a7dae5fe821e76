"""The numpy baseline (shared/baselines/numpy_diffdrive.py) driven by inputs
armyant can recompute, so both sides do exactly the same work.

Every wheel speed and sonar-noise draw is splitmix64 of its index (see
armyant_sim::scenes::shared_uniform): robot i at env-step s (the warm-up is
step 1) takes slots 0 and 1 for its wheels and slots 2+2b, 3+2b for beam b's
Box-Muller pair. Everything else -- the scene, the heading-first Euler step,
collision rejection, the ray casts, the clip -- is the baseline's own code,
imported from its file. The end-of-run checksum line matches
`anchors_scene N STEPS --shared-inputs`.

Usage: python bench/diffdrive_inputs.py BASELINE_DIR N STEPS
"""
import importlib.util
import os
import sys
import time

import numpy as np

SLOTS = 32
GAMMA = np.uint64(0x9E3779B97F4A7C15)
M1 = np.uint64(0xBF58476D1CE4E5B9)
M2 = np.uint64(0x94D049BB133111EB)


def splitmix64(x):
    with np.errstate(over="ignore"):
        z = x + GAMMA
        z = (z ^ (z >> np.uint64(30))) * M1
        z = (z ^ (z >> np.uint64(27))) * M2
    return z ^ (z >> np.uint64(31))


def shared_uniform(seed, step, n, robots, slot):
    with np.errstate(over="ignore"):
        key = (np.uint64(seed) << np.uint64(40)) + (
            (np.uint64(step) * np.uint64(n) + robots) * np.uint64(SLOTS)
        ) + np.uint64(slot)
    return (splitmix64(key) >> np.uint64(11)).astype(np.float64) * (1.0 / (1 << 53))


def load_baseline(folder):
    spec = importlib.util.spec_from_file_location(
        "numpy_diffdrive", os.path.join(folder, "numpy_diffdrive.py")
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def main():
    folder, n, steps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    base = load_baseline(folder)
    # The cross-language anchor armyant's unit test pins too.
    assert int(splitmix64(np.uint64(0))) == 0xE220A8397B1DCDAF

    class SharedInputs(base.Sim):
        def __init__(self, n):
            super().__init__(n, np.float64)
            self.steps = 0
            self.rejected = 0
            self.robots = np.arange(n, dtype=np.uint64)
            self.beam_slots = 2 + 2 * np.arange(base.NBEAMS, dtype=np.uint64)
            self.last = np.zeros((n, base.NBEAMS))

        def step(self):
            # The baseline's step with its two random draws replaced.
            self.steps += 1
            u = lambda slot: shared_uniform(0, self.steps, self.N, self.robots[:, None], slot)
            wl = -base.VMAX + 2 * base.VMAX * u(0)[:, 0]
            wr = -base.VMAX + 2 * base.VMAX * u(1)[:, 0]
            v = 0.5 * (wl + wr)
            w = (wr - wl) / base.AXLE
            th = self.th + w * base.DT
            new = self.pos + (v * base.DT)[:, None] * np.stack([np.cos(th), np.sin(th)], 1)
            blocked = self.collides(new)
            self.rejected += int(blocked.sum())
            self.pos = np.where(blocked[:, None], self.pos, new)
            self.th = th
            s = self.sonar()
            u1, u2 = u(self.beam_slots), u(self.beam_slots + np.uint64(1))
            z = np.sqrt(-2.0 * np.log(1.0 - u1)) * np.cos(2 * np.pi * u2)
            s = np.clip(s * (1.0 + base.NOISE * z), 0.0, base.RANGE)
            self.last = s
            return s

    sim = SharedInputs(n)
    s0 = sim.sonar()
    print(f"checksum t=0: sum={s0.sum():.4f} mean={s0.mean():.6f} hits<range={(s0 < base.RANGE - 1e-6).sum()}")
    sim.step()  # warm-up, as the baseline does
    t0 = time.perf_counter()
    c0 = time.process_time()
    for _ in range(steps):
        sim.step()
    dt = time.perf_counter() - t0
    dc = time.process_time() - c0
    print(
        f"numpy shared-inputs N={n} steps={steps}: per CPU-second {n * steps / dc:,.0f} agent-steps/s"
        f"  (cpu/wall={dc / dt:.2f})"
    )
    print(
        f"checksum end: steps={sim.steps} rejected={sim.rejected} x={sim.pos[:, 0].sum():.9f}"
        f" y={sim.pos[:, 1].sum():.9f} cos={np.cos(sim.th).sum():.9f} sin={np.sin(sim.th).sum():.9f}"
        f" readings={sim.last.sum():.9f}"
    )


if __name__ == "__main__":
    main()
