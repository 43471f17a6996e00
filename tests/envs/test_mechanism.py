"""The suite's criterion (issue 34), short-horizon: on the v2 hard levels, switching the scenario's
mechanism off lowers the best design's cost by at least 20 %. The full measurement (the 100 s
test episodes, on the suite's mesh) is ``python -m results.studies.mechanism.criterion``
(results/studies/mechanism.md); here the same switches on a coarse mesh and 30 s episodes."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import riser_gym  # noqa: F401  (registers the ids)
from baselines.registry import baseline_class
from results.studies.mechanism.criterion import CRITERION, mechanism_off
from riser_gym import scenarios
from riser_gym.registration import SUITE_BASE_ID

SMALL = {"n_elements": 20}
SEEDS = (20_000, 20_001)


def _cost(policy_name: str, kwargs: dict, steps: int) -> float:
    total = 0.0
    for seed in SEEDS:
        env = gym.make(SUITE_BASE_ID, **kwargs, **SMALL, max_episode_steps=steps, horizon_steps=steps)
        policy = baseline_class(policy_name).from_env(env)
        obs, _ = env.reset(seed=seed)
        for k in range(steps):
            action, _ = policy.predict(obs, episode_start=np.array([k == 0]), deterministic=True)
            obs, reward, terminated, truncated, _ = env.step(action)
            total -= reward
            if terminated or truncated:
                break
    return total / len(SEEDS)


@pytest.mark.parametrize(
    ("scenario", "design", "steps"),
    # the heave's parametric growth needs a few swing periods (36 s each): 60 s
    [("heave", "lqg", 600), ("actuator", "lqg_actuator", 300)],
)
def test_the_mechanism_drives_the_hard_levels_cost(scenario, design, steps):
    on = scenarios.scenario_kwargs(scenario, "hard", "test", 2)
    cost_on = _cost(design, on, steps)
    cost_off = _cost(design, mechanism_off(scenario, on), steps)
    assert 1.0 - cost_off / cost_on >= CRITERION
