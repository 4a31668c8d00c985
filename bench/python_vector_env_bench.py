#!/usr/bin/env python3
"""Steps per second of hazsim.VectorEnv(n) against n hazsim.Env stepped one by one, on iros22
(no-sensor, τ = 3), for n = 1, 8 and 64. Both take random legal actions, drawn from the action
mask the same way (the vector for all its missions in one numpy call, the Envs one at a time, as a
user would write each). CPU seconds (time.process_time), the median of several rounds, the two
paired in each round. A measurement, not a test.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_vector_env_bench.py [--steps N] [--rounds R]
"""

import argparse
import statistics
import time

import numpy as np

import hazsim


def random_legal(masks, keys):
    """Per row, the legal action with the largest random key (NO_VERTEX where none is legal)."""
    scored = np.where(masks == 1, keys, -1.0)
    actions = np.argmax(scored, axis=-1)
    return np.where(masks.any(axis=-1), actions, hazsim.NO_VERTEX)


def vector_steps(scenario, n, steps, seed):
    env = hazsim.VectorEnv(scenario, n, modality="no-sensor", tau=3)
    generator = np.random.default_rng(seed)
    _, info = env.reset(seed=seed)
    start = time.process_time()
    for _ in range(steps // n):
        *_, info = env.step(random_legal(info["action_mask"], generator.random(info["action_mask"].shape)))
    return (steps // n) * n / (time.process_time() - start)


def single_steps(scenario, n, steps, seed):
    envs = [hazsim.Env(scenario, modality="no-sensor", tau=3) for _ in range(n)]
    generator = np.random.default_rng(seed)
    infos = [env.reset(seed=seed + i)[1] for i, env in enumerate(envs)]
    start = time.process_time()
    for _ in range(steps // n):
        for i, env in enumerate(envs):
            mask = infos[i]["action_mask"]
            _, _, terminated, truncated, infos[i] = env.step(int(random_legal(mask, generator.random(mask.shape))))
            if terminated or truncated:
                infos[i] = env.reset()[1]
    return (steps // n) * n / (time.process_time() - start)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=64000, help="steps per measurement (default 64000)")
    parser.add_argument("--rounds", type=int, default=5, help="rounds, each pairing the two (default 5)")
    arguments = parser.parse_args()
    scenario = hazsim.load_scenario("scenarios/iros22.toml", runs=10,
                                    planners=[{"name": "risk-aware", "modalities": ["no-sensor"]}])
    print(f"steps per CPU second, median of {arguments.rounds} paired rounds of {arguments.steps} steps "
          f"(iros22, no-sensor, τ = 3, random legal actions)")
    print(f"{'n':>4} {'VectorEnv(n)':>14} {'n × Env':>12} {'ratio':>7}")
    for n in (1, 8, 64):
        vector, single, ratios = [], [], []
        for round_index in range(arguments.rounds):
            vector.append(vector_steps(scenario, n, arguments.steps, round_index))
            single.append(single_steps(scenario, n, arguments.steps, round_index))
            ratios.append(vector[-1] / single[-1])
        print(f"{n:>4} {statistics.median(vector):>14,.0f} {statistics.median(single):>12,.0f} "
              f"{statistics.median(ratios):>6.1f}×")


if __name__ == "__main__":
    main()
