"""hazsim/Escape-v<N>: the version changes whenever an episode can. Twenty episodes (no-sensor and
oracle, τ = 3, runs 0–9, legal actions drawn from a generator seeded by the run) are compared with
tests/regression/escape.json: the end, the steps and a SHA-256 of every observation and reward. A
difference means results changed: bump ESCAPE_VERSION in python/hazsim/environment.py, then
rewrite the reference with

    HAZSIM_UPDATE_REFERENCE=1 ctest --test-dir build -R escape_version

(which refuses to rewrite it under an unchanged version), and say why in the commit."""

import hashlib
import json
import os
import unittest

import numpy as np

import hazsim

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
REFERENCE = os.path.join(ROOT, "tests", "regression", "escape.json")
UPDATE = os.environ.get("HAZSIM_UPDATE_REFERENCE") == "1"


def episodes():
    scenario = hazsim.load_scenario(os.path.join(ROOT, "scenarios", "iros22.toml"), runs=10,
                                    planners=[{"name": "risk-aware", "modalities": ["no-sensor", "oracle"]}])
    played = []
    for modality in ("no-sensor", "oracle"):
        env = hazsim.Env(scenario, modality=modality, tau=3)
        for run in range(10):
            choices = np.random.default_rng(run)
            digest = hashlib.sha256()
            observation, info = env.reset(seed=run)
            done = False
            while True:
                for key in sorted(observation):
                    digest.update(np.asarray(observation[key]).tobytes())
                if done:
                    break
                mask = info["action_mask"]
                action = int(choices.choice(np.flatnonzero(mask))) if mask.any() else None
                observation, reward, terminated, truncated, info = env.step(action)
                digest.update(np.float64(reward).tobytes())
                done = terminated or truncated
            played.append({"modality": modality, "run": run, "end": info["end"], "steps": info["record"]["steps"],
                           "sha256": digest.hexdigest()})
    return played


class EscapeVersion(unittest.TestCase):
    def test_the_episodes_of_this_version_are_the_references(self):
        played = episodes()
        self.assertGreater(len({episode["end"] for episode in played}), 1)
        reference = None
        if os.path.exists(REFERENCE):
            with open(REFERENCE, encoding="utf-8") as handle:
                reference = json.load(handle)
        if UPDATE and (reference is None or reference["version"] != hazsim.ESCAPE_VERSION):
            with open(REFERENCE, "w", encoding="utf-8") as handle:
                json.dump({"id": hazsim.ESCAPE_ID, "version": hazsim.ESCAPE_VERSION, "episodes": played}, handle,
                          indent=1)
                handle.write("\n")
            return
        self.assertIsNotNone(reference, f"{REFERENCE} is missing (HAZSIM_UPDATE_REFERENCE=1 writes it)")
        self.assertEqual(reference["version"], hazsim.ESCAPE_VERSION,
                         f"ESCAPE_VERSION is {hazsim.ESCAPE_VERSION} but {REFERENCE} holds version "
                         f"{reference['version']}'s episodes: rewrite them with HAZSIM_UPDATE_REFERENCE=1")
        changed = [f"{p['modality']} run {p['run']}: {r['end']}/{r['steps']} → {p['end']}/{p['steps']}"
                   for p, r in zip(played, reference["episodes"]) if p != r]
        self.assertEqual(changed, [], f"episodes of {hazsim.ESCAPE_ID} changed: bump ESCAPE_VERSION in "
                         "python/hazsim/environment.py, then HAZSIM_UPDATE_REFERENCE=1 (see this file's docstring)")


if __name__ == "__main__":
    unittest.main()
