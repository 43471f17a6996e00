"""The actuator model (riser_gym/envs/actuator.py): each stage's exact response, its bounds, its
state per env, and the env's contracts with it on (checkers, seeding, pickling, batching)."""

from __future__ import annotations

import json
import math

import gymnasium as gym
import numpy as np
import pytest

from riser_gym.envs.actuator import LEVELS, Actuator, ActuatorModel
from riser_gym.envs.task import TaskConfig
from riser_gym.measurements import ForceLimits
from tests.envs import scenario_checks

LIMITS = ForceLimits().vector()
DT = 0.1


def _forces(actuator: dict, steps: np.ndarray, env_id="RiserVessel3D-v1", **kwargs):
    """The applied forces and infos of a run of the env under ``steps`` (actions)."""
    env = gym.make(env_id, actuator=actuator, **kwargs)
    env.reset(seed=0)
    infos = [env.step(a)[4] for a in steps]
    return np.array([info["force"] for info in infos]), infos


def test_the_lags_step_response_is_one_minus_exp_at_the_period_ends():
    tau, action = 0.7, np.array([1.0, -0.5, 0.25], dtype=np.float32)
    forces, _ = _forces({"lag": tau}, np.tile(action, (40, 1)))
    t = DT * np.arange(1, 41)  # period k's force is the lag's value at its end, (k + 1) dt
    expected = (1.0 - np.exp(-t / tau))[:, None] * (action.astype(float) * LIMITS)
    np.testing.assert_allclose(forces, expected, rtol=1e-12, atol=1e-12 * LIMITS.max())


def test_a_delay_of_d_periods_shifts_the_applied_force_and_the_motion_by_exactly_d_periods():
    d = 7
    steps = scenario_checks.actions(3, 30)
    forces, infos = _forces({"delay": d * DT}, steps)
    commanded = np.clip(steps.astype(float), -1, 1) * LIMITS
    np.testing.assert_array_equal(forces[:d], 0.0)  # idle thrusters until the first command arrives
    np.testing.assert_array_equal(forces[d:], commanded[:-d])
    # the plant under the delayed command is the ideal plant under the shifted one, bit for bit
    shifted = np.concatenate([np.zeros((d, 3), dtype=np.float32), steps[:-d]])
    ideal = gym.make("RiserVessel3D-v1")
    ideal.reset(seed=0)
    for info, action in zip(infos, shifted, strict=True):
        np.testing.assert_array_equal(ideal.step(action)[4]["top_displacement"], info["top_displacement"])


@pytest.mark.parametrize("lag", [0.0, 0.5])
def test_saturation_and_rate_limit_bound_the_applied_force(lag):
    saturation, rate = 0.3, 0.4
    steps = np.sign(scenario_checks.actions(4, 200)).astype(np.float32)  # full swings: both limits bite
    forces, _ = _forces({"saturation": saturation, "rate_limit": rate, "lag": lag}, steps)
    bound, step = saturation * LIMITS, rate * DT * LIMITS
    changes = np.abs(np.diff(np.vstack([np.zeros(3), forces]), axis=0))
    assert np.all(np.abs(forces) <= bound * (1 + 1e-12))
    assert np.all(changes <= step * (1 + 1e-12))
    if lag == 0.0:  # without the lag both bounds are reached exactly
        np.testing.assert_allclose(np.abs(forces).max(axis=0), bound, rtol=1e-12)
        np.testing.assert_allclose(changes.max(axis=0), step, rtol=1e-12)


def test_the_stages_compose_in_the_documented_order():
    """delay -> saturation -> rate limit -> lag, recomputed step by step in plain Python."""
    model = ActuatorModel(saturation=0.5, rate_limit=0.8, lag=0.3, delay=0.2)
    actuator = Actuator(model, 1, LIMITS, DT)
    commands = scenario_checks.actions(5, 50).astype(float) * LIMITS
    gain = 1.0 - math.exp(-DT / 0.3)
    set_point, force = np.zeros(3), np.zeros(3)
    for k, command in enumerate(commands):
        delayed = commands[k - 2] if k >= 2 else np.zeros(3)
        target = np.clip(delayed, -0.5 * LIMITS, 0.5 * LIMITS)
        set_point = set_point + np.clip(target - set_point, -0.08 * LIMITS, 0.08 * LIMITS)
        force = force + gain * (set_point - force)
        np.testing.assert_allclose(actuator.apply(command[None])[0], force, rtol=1e-12, atol=1e-6)


def test_the_cost_stays_on_the_command_and_the_state_is_reset_with_the_episode():
    steps = np.tile(np.array([0.8, -0.6, 0.4], dtype=np.float32), (12, 1))
    forces, infos = _forces({"lag": 1.0, "delay": 0.3}, steps)
    for k, info in enumerate(infos):  # effort on |a|^2, rate on the command's change (none here)
        assert info["effort_cost"] == pytest.approx(0.1 * float(np.sum(steps[k].astype(float) ** 2)), rel=1e-12)
        assert info["rate_cost"] == 0.0
    assert not np.array_equal(forces[-1], steps[-1] * LIMITS)  # the applied force lags the command
    env = gym.make("RiserVessel3D-v1", actuator={"lag": 1.0, "delay": 0.3})
    first = []
    for _ in range(2):  # the second episode starts with idle thrusters again
        env.reset(seed=0)
        first.append([env.step(a)[4]["force"] for a in steps[:5]])
    np.testing.assert_array_equal(first[0], first[1])
    np.testing.assert_array_equal(first[0][:3], 0.0)


@pytest.mark.parametrize(
    ("actuator", "name"),
    [
        ({"saturation": 0.0}, "actuator.saturation"),
        ({"saturation": 1.2}, "actuator.saturation"),
        ({"rate_limit": 0.0}, "actuator.rate_limit"),
        ({"rate_limit": float("inf")}, "actuator.rate_limit"),
        ({"lag": -0.1}, "actuator.lag"),
        ({"lag": 1e4}, "actuator.lag"),
        ({"delay": -0.1}, "actuator.delay"),
        ({"delay": 0.15}, "actuator.delay"),  # not a whole number of 0.1 s periods
        ({"delay": True}, "actuator.delay"),
        ({"tau": 1.0}, "actuator has no fields"),
        ("hard", "actuator must be ActuatorModel"),
    ],
)
def test_bad_actuator_fields_raise_naming_the_field(actuator, name):
    with pytest.raises(ValueError, match=name):
        TaskConfig(actuator=actuator)


def test_the_delay_is_checked_against_the_control_period():
    assert TaskConfig(control_dt=0.2, actuator={"delay": 0.6}).actuator.delay_periods(0.2) == 3
    with pytest.raises(ValueError, match=r"actuator.delay must be a whole number of control periods \(control_dt=0.2"):
        TaskConfig(control_dt=0.2, actuator={"delay": 0.3})


def test_levels_are_json_safe_task_kwargs_with_disjoint_splits():
    assert list(LEVELS) == ["easy", "medium", "hard"]
    dead_time = []
    for splits in LEVELS.values():
        assert set(splits) == {"train", "test"}
        json.dumps(splits)
        models = {split: TaskConfig(**kwargs).actuator for split, kwargs in splits.items()}
        assert models["train"] != models["test"]
        assert (models["train"].lag, models["train"].delay) != (models["test"].lag, models["test"].delay)
        dead_time.append(models["train"].lag + models["train"].delay)
    assert dead_time == sorted(dead_time)  # harder levels, longer dead time


SCENARIO = {"actuator": {"saturation": 0.5, "rate_limit": 0.5, "lag": 0.4, "delay": 0.3}}


def test_checkers_pass_with_the_actuator():
    scenario_checks.check_both_checkers(SCENARIO)


def test_same_seed_same_rollout_and_pickle_round_trip_with_the_actuator():
    scenario_checks.check_same_seed_same_rollout_and_pickle(SCENARIO)


def test_single_env_equals_vector_env_with_the_actuator():
    scenario_checks.check_single_env_equals_vector_env(SCENARIO)


def test_baselines_run_with_the_actuator():
    scenario_checks.check_baselines_run(SCENARIO)


def test_the_binding_counter_counts_where_saturation_and_the_rate_limit_clip():
    """results/studies/suite_diagnostics/actuator_binding.py's counter, on a command of known
    history: a step to 0.8 of the limits on the x axis under saturation 0.45 and a rate limit of
    1/s (0.1 per period) binds
    the saturation every period and the rate limit for the first 4 (0 -> 0.4 in steps of 0.1,
    then the last 0.05),
    and leaves the forces as the env's own stage gives them."""
    import riser_gym.envs.actuator as actuator
    from results.studies.suite_diagnostics.actuator_binding import BindingCounter

    counter = BindingCounter(actuator.limit_and_lag)
    actuator.limit_and_lag = counter
    try:
        steps = np.tile(np.array([0.8, 0.0, 0.0], dtype=np.float32), (8, 1))
        counted, _ = _forces({"saturation": 0.45, "rate_limit": 1.0}, steps)
    finally:
        actuator.limit_and_lag = counter.stage
    plain, _ = _forces({"saturation": 0.45, "rate_limit": 1.0}, steps)
    np.testing.assert_array_equal(counted, plain)
    assert (counter.periods, counter.saturated, counter.rate_limited, counter.either) == (24, 8, 4, 8)
    assert counter.square == pytest.approx(8 * (0.8 / 0.45) ** 2)
