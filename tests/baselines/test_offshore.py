"""The v2 designs: ``lqg_vibration`` (LQG's LQR on the vibration about the mean shape) and
``lqg_offshore``, the composed design of the offshore family."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import riser_gym  # noqa: F401  (registers the ids)
from baselines.aware import LQGActuatorController, LQGFaultsController
from baselines.lqg import LQGController, lqr_on_env_cost
from baselines.offshore import LQGOffshoreController, LQGOffshoreTrainController
from baselines.registry import baseline_class
from baselines.vibration import LQGVibrationController, lqr_on_output_cost, vibration_output
from riser_gym.envs.actuator import ActuatorModel
from riser_gym.envs.sensor_faults import SensorFaults
from tests.baselines.test_aware import _rollout_actions
from tests.limits import FLOAT32_ULP

SMALL = 20  # elements: each design in seconds


def _actions(policy, env, steps):
    return _rollout_actions(policy, env, steps, seed=3)


def test_the_output_lqr_with_the_identity_output_is_the_env_cost_lqr():
    """``lqr_on_output_cost`` with ``C`` picking the displacements is ``lqr_on_env_cost``."""
    plain = LQGController(n_elements=SMALL).axes[0]
    n = plain.n_x // 2
    W = np.linspace(0.5, 1.5, n) * 1e-3
    C = np.zeros((n, len(plain.F)))
    C[:, :n] = np.eye(n)
    W_full = np.zeros(plain.n_x)
    W_full[:n] = W
    expected = lqr_on_env_cost(plain.F, plain.G, plain.n_x, W_full, plain.n_x, 0.1, 100.0)
    got = lqr_on_output_cost(plain.F, plain.G, C, W, plain.n_x, 0.1, 100.0)
    for a, b in zip(got, expected, strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-12 * np.max(np.abs(b)))


def test_the_vibration_output_removes_the_chord_and_the_static_bow():
    """The output of a chord (a rigid rotation about the pin) is zero, and so is that of the static
    response to the drag state: the linear model's steady state under a constant drag."""
    axis = LQGController(n_elements=SMALL).axes[0]
    n_x, n_d = axis.n_x, axis.n_d
    C = vibration_output(axis.F, n_x, n_d)
    n = n_x // 2
    xi = np.zeros(len(axis.F))
    xi[:n] = 4.0 * np.arange(1, n + 1) / n  # a chord of 4 m at the top
    np.testing.assert_allclose(C @ xi, 0.0, atol=1e-12)
    drag = n_x + 1 + n_d - 1
    steady = np.zeros(len(axis.F))
    steady[drag] = 1.0
    steady[:n_x] = np.linalg.solve(np.eye(n_x) - axis.F[:n_x, :n_x], axis.F[:n_x, drag])
    np.testing.assert_allclose(C @ steady, 0.0, atol=1e-12 * np.abs(steady[:n]).max())
    assert np.abs(C[:, :n] @ steady[:n]).max() > 1e-3 * np.abs(steady[:n]).max()  # the bow itself is not zero


def test_lqg_vibration_is_lqg_viv_on_a_task_charging_from_rest_and_its_own_design_on_v2():
    env = gym.make("RiserVIVHard-v1", n_elements=SMALL)
    plain = baseline_class("lqg_viv").from_env(env)
    vibration = LQGVibrationController.from_env(env)
    assert not vibration.about_mean_shape
    np.testing.assert_array_equal(_actions(vibration, env, 30), _actions(plain, env, 30))
    v2 = gym.make("RiserVIVHard-v2", n_elements=SMALL)
    design = LQGVibrationController.from_env(v2)
    assert design.about_mean_shape and all(a.closed_loop_radius < 1.0 for a in design.axes)
    assert not np.allclose(design.axes[0].K, baseline_class("lqg_viv").from_env(v2).axes[0].K)


def test_the_composed_design_with_one_scenario_is_that_scenarios_design():
    """On the random task with the actuator alone, or the faults alone, ``lqg_offshore`` acts as
    ``lqg_actuator``, or ``lqg_faults`` (the same gains and filters). Its filter is the faults'
    per-env recursion (numba) where ``lqg_actuator``'s is LQG's gains (numpy): the float32 actions
    part by rounding alone, one float32 ulp of the limit 1 at most (as test_aware's
    ``test_faults_none_is_lqg``)."""
    env = gym.make("RiserVessel3DRandom-v1", n_elements=SMALL)
    actuator = ActuatorModel(saturation=0.6, rate_limit=0.5, lag=0.7, delay=0.3)
    composed = LQGOffshoreController.from_env(env, actuator=actuator)
    alone = LQGActuatorController.from_env(env, actuator=actuator)
    np.testing.assert_allclose(_actions(composed, env, 40), _actions(alone, env, 40), rtol=0, atol=FLOAT32_ULP)
    faults = SensorFaults(displacement_bias_drift=0.01, slope_bias_drift=1e-5, outlier_probability=0.01)
    composed = LQGOffshoreController.from_env(env, sensor_faults=faults)
    alone = LQGFaultsController.from_env(env, sensor_faults=faults)
    np.testing.assert_allclose(_actions(composed, env, 40), _actions(alone, env, 40), rtol=0, atol=FLOAT32_ULP)


@pytest.mark.parametrize("level", ["easy", "hard"])
def test_the_composed_design_runs_on_the_offshore_family(level):
    env = gym.make(f"RiserOffshore{level.capitalize()}-v2", n_elements=SMALL, split="test", max_episode_steps=200)
    policy = baseline_class("lqg_offshore").from_env(env)
    assert policy.actuator is not None and policy.sensor_faults is not None and policy.viv is not None
    assert not policy.about_mean_shape  # the composite charges the displacement from rest
    obs, _ = env.reset(seed=20_000)
    total = 0.0
    for k in range(200):
        action, _ = policy.predict(obs, episode_start=np.array([k == 0]))
        assert env.action_space.contains(action)
        obs, reward, terminated, truncated, _ = env.step(action)
        total -= reward
        assert not terminated
    assert np.isfinite(total) and truncated


def test_the_training_split_composed_design_knows_the_training_actuator_only():
    """``lqg_offshore_train`` on offshore hard's test split is ``lqg_offshore`` designed on the
    training split's actuator (lag 2 s, delay 1 s against the test's 1 s and 2 s); its current and
    fault model are ``lqg_offshore``'s."""
    from baselines.aware import training_model

    test = gym.make("RiserOffshoreHard-v2", n_elements=SMALL, split="test")
    train = gym.make("RiserOffshoreHard-v2", n_elements=SMALL)
    composed, trained = LQGOffshoreController.from_env(test), LQGOffshoreTrainController.from_env(test)
    assert baseline_class("lqg_offshore_train") is LQGOffshoreTrainController
    assert trained.actuator == LQGOffshoreController.from_env(train).actuator
    assert trained.actuator != composed.actuator
    assert training_model(test, "actuator") != test.unwrapped.config.actuator
    assert (trained.viv, trained.sensor_faults) == (composed.viv, composed.sensor_faults)
