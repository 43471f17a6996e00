"""riser_gym.envs.costs, the task's public sensor and cost arithmetic: its constants are the
task's, and on numpy it gives the env's observation and reward."""

from __future__ import annotations

import numpy as np
import pytest

from riser_gym.envs import costs
from riser_gym.envs.task import OBSERVATION_BOUND, RiserTask, TaskConfig
from tests.limits import EVALUATION_RTOL, assert_observations_agree


@pytest.mark.cross_backend
@pytest.mark.parametrize("kwargs", [{}, {"n_elements": 30, "displacement_noise": 0.01, "rate_weight": 7.0}])
def test_the_public_arithmetic_is_the_tasks(kwargs):
    """The public numpy arithmetic and the task's numba kernels are two programs evaluating the
    same formulas on the same state: the float32 observation to its rounding, the reward to one
    evaluation's (tests/limits.py)."""
    config = TaskConfig(**kwargs, max_episode_steps=5)
    task = RiserTask(2, config)
    arithmetic = costs.TaskArithmetic.of(config)
    np.testing.assert_array_equal(arithmetic.inverse_scales, task._inverse_scales)
    np.testing.assert_array_equal(arithmetic.noise_std, task._noise_std)
    np.testing.assert_array_equal(arithmetic.node_weights, task._node_weights)
    np.testing.assert_array_equal(arithmetic.cost_weights, task._cost_weights)
    rngs = [np.random.default_rng(e) for e in range(2)]
    obs, _ = task.reset(np.arange(2), rngs)
    x = task.sim.displacement
    previous = np.concatenate([x[:, :, -1], costs.top_slope(x, task.sim.h)], axis=1)
    action, previous_action = np.full((2, 3), 0.2), None  # no rate cost at an episode's first step
    for _ in range(3):
        obs, reward, *_ = task.step(action, rngs)
        x = task.sim.displacement
        sample = np.concatenate([x[:, :, -1], costs.top_slope(x, task.sim.h)], axis=1)
        if not config.displacement_noise:
            scaled = np.concatenate([sample, costs.sample_rates(sample, previous, config.control_dt)], axis=1)
            expected = np.clip(scaled * arithmetic.inverse_scales, -OBSERVATION_BOUND, OBSERVATION_BOUND)
            assert_observations_agree(expected, obs)
        w_x, w_u, w_du = arithmetic.cost_weights
        cost = w_x * costs.mean_square(x, arithmetic.node_weights) + costs.effort_cost(action, w_u)
        if previous_action is not None:
            cost = cost + costs.rate_cost(action, previous_action, w_du)
        np.testing.assert_allclose(-reward, cost, rtol=EVALUATION_RTOL)
        previous, previous_action = sample, action
        action = -0.5 * action
