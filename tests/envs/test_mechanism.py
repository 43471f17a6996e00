"""The suite's criterion (issue 34), short-horizon: on the v2 hard levels, switching the scenario's
mechanism off lowers the best design's cost by at least 20 %. The full measurement (the 100 s
test episodes, on the suite's mesh) is ``python -m results.studies.mechanism.criterion``
(results/studies/mechanism.md); here the same switches on a coarse mesh and short episodes, for
the levels that meet it: actuator hard (the ideal force for ``lqg_actuator``) and VIV hard (the
wake's lift off for zero control, VIV v2's best design). Heave v2 hard does not meet it (its
mechanism is 1.4 % of ``lqg_heave``'s cost: a tensioner that keeps the riser in tension lets the
top end damp the tongue's mode faster than the swell pumps it; results/studies/mechanism.md), and
sensor faults meets it on the 100 s episodes (27 %) but not yet at 60 s (19 %)."""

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
    # the lock-in needs a few shedding periods to build up: 60 s
    [("actuator", "lqg_actuator", 300), ("viv", "zero", 600)],
)
def test_the_mechanism_drives_the_hard_levels_cost(scenario, design, steps):
    on = scenarios.scenario_kwargs(scenario, "hard", "test", 2)
    cost_on = _cost(design, on, steps)
    cost_off = _cost(design, mechanism_off(scenario, on), steps)
    assert 1.0 - cost_off / cost_on >= CRITERION
