"""A random policy on the SPIE animat, then the same episodes in the native
vector env, and a frame saved as PPM (no image library needed).

    python examples/python/random_agent.py
"""

import gymnasium
import numpy as np

import armyant  # noqa: F401  (registers armyant/Animat-v0)

env = gymnasium.make("armyant/Animat-v0", render_mode="rgb_array")
rng = np.random.default_rng(0)
for episode in range(3):
    obs, info = env.reset(seed=episode)
    total, done = 0.0, False
    while not done:
        obs, r, terminated, truncated, info = env.step(int(rng.integers(4)))
        total += r
        done = terminated or truncated
    print(f"episode {episode}: {info['steps']} steps, reached goal {info['reached_goal']}, "
          f"crashes {info['crashes']}, payoff {total:.1f}")

frame = env.render()
with open("animat.ppm", "wb") as f:
    f.write(b"P6 %d %d 255\n" % (frame.shape[1], frame.shape[0]) + frame.tobytes())
print("wrote animat.ppm", frame.shape)

envs = gymnasium.make_vec("armyant/Animat-v0", num_envs=256, vectorization_mode="vector_entry_point")
obs, _ = envs.reset(seed=0)
goals = 0
for _ in range(2000):
    obs, r, terminated, truncated, _ = envs.step(rng.integers(0, 4, size=256))
    goals += int(terminated.sum())
print(f"256 worlds x 2000 steps: {goals} goals reached by the random policy")
