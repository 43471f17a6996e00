"""Tests of the model-based baselines (``baselines/``) and the paper study."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

from baselines.adaptive import (
    PAPER_DISTURBANCE_BOUNDS,
    AdaptiveGains,
    AdaptiveRobustController,
    SgnAdaptiveController,
    project,
)
from baselines.adaptive_pd import ADAPTIVE_PD_GAINS, AdaptivePDController
from baselines.classical import PD_GAINS, PDController, ZeroController
from baselines.rollout import run_closed_loop
from riser_gym.measurements import ForceLimits, ObservationScales, measurements_to_observation
from riser_gym.params import RiserParams
from riser_gym.simulator import RiserSimulator

ALL_POLICIES = (AdaptiveRobustController, SgnAdaptiveController, PDController, ZeroController, AdaptivePDController)


def _measurements(rng: np.random.Generator, n: int | None = None) -> dict:
    shape = (3,) if n is None else (n, 3)
    return {
        "displacement": rng.normal(0.0, 5.0, shape),
        "slope": rng.normal(0.0, 0.005, shape),
        "velocity": rng.normal(0.0, 0.5, shape),
        "slope_rate": rng.normal(0.0, 0.001, shape),
    }


# ---------------------------------------------------------------------- projection (21)
@pytest.mark.parametrize(
    ("rate", "estimate", "expected"),
    [
        (5.0, 1.0, 5.0),  # inside: unchanged
        (-5.0, 1.0, -5.0),
        (5.0, 2.0, 0.0),  # at the upper bound, pushing out
        (5.0, 3.0, 0.0),  # beyond the upper bound, pushing out
        (-5.0, 2.0, -5.0),  # at the upper bound, pushing in
        (-5.0, 0.0, 0.0),  # at the lower bound, pushing out
        (-5.0, -1.0, 0.0),
        (5.0, 0.0, 5.0),  # at the lower bound, pushing in
        (0.0, 2.0, 0.0),
    ],
)
def test_projection_cases(rate, estimate, expected):
    assert project(rate, estimate, 0.0, 2.0) == expected


def test_projection_is_elementwise():
    out = project(np.array([1.0, 1.0, -1.0]), np.array([0.5, 2.0, 0.0]), 0.0, 2.0)
    np.testing.assert_array_equal(out, [1.0, 0.0, 0.0])


def test_estimate_stays_inside_projection_bounds():
    # a big adaptation gain makes one Euler step overshoot M_max; the clip keeps the bound
    gains = AdaptiveGains(mass_initial=1.9e7, mass_max=1.92e7, gamma_mass=1e12)
    controller = AdaptiveRobustController(gains)
    m = {"displacement": [0.0] * 3, "slope": [0.01] * 3, "velocity": [1.0] * 3, "slope_rate": [0.01] * 3}
    for _ in range(3):
        controller.force(m, 0.1)
        assert controller.mass_estimate[0] <= gains.mass_max
    assert controller.mass_estimate[0] == gains.mass_max


# ---------------------------------------------------------------------- one step by hand
def test_one_adaptive_step_against_hand_computed_values():
    k, l = 1e-4, 1000.0  # noqa: E741  (the paper's riser length l)
    gains = AdaptiveGains(mass_initial=5.0e6, disturbance_initial=2.0e4)
    controller = AdaptiveRobustController(gains)
    vel = [0.3, -0.2, 0.05]
    slope = [0.004, 0.002, -0.001]
    rate = [0.001, -0.0005, 0.0002]
    m = {"displacement": [1.0, 2.0, 3.0], "slope": slope, "velocity": vel, "slope_rate": rate}
    dt = 0.1
    force = controller.force(m, dt)

    kappa = [2e6, 2e6, 5e5]
    expected_force, expected_bounds, mass_rate = [], [], 0.0
    for i in range(3):
        z = vel[i] + k * l * slope[i]
        expected_force.append(-5.0e6 * k * l * rate[i] - math.tanh(z) * 2.0e4 - 2 * kappa[i] * vel[i])
        expected_bounds.append(2.0e4 + dt * (z * math.tanh(z) - 1e-4 * 2.0e4))
        mass_rate += k * l * rate[i] * z
    expected_mass = 5.0e6 + dt * (mass_rate - 1e-4 * 5.0e6)

    np.testing.assert_allclose(force, expected_force, rtol=1e-12)
    np.testing.assert_allclose(controller.mass_estimate, [expected_mass], rtol=1e-12)
    np.testing.assert_allclose(controller.disturbance_bound_estimate, [expected_bounds], rtol=1e-12)


def test_one_sgn_step_uses_sign_and_true_bounds():
    controller = SgnAdaptiveController(AdaptiveGains(mass_initial=1e6))
    vel, slope, rate = [0.3, -0.2, 0.0], [0.004, 0.002, 0.0], [0.001, -0.0005, 0.0]
    m = {"displacement": [0.0] * 3, "slope": slope, "velocity": vel, "slope_rate": rate}
    force = controller.force(m, 0.1)
    d = PAPER_DISTURBANCE_BOUNDS
    expected = [
        -1e6 * 0.1 * 0.001 - d[0] - 4e6 * 0.3,
        -1e6 * 0.1 * -0.0005 + d[1] - 4e6 * -0.2,
        0.0,  # sgn(0) = 0
    ]
    np.testing.assert_allclose(force, expected, rtol=1e-12)
    np.testing.assert_array_equal(controller.disturbance_bound_estimate, [d])


def test_pd_law():
    controller = PDController(kp=(1.0, 2.0, 3.0), kd=(10.0, 20.0, 30.0))
    m = {
        "displacement": [1.0, 1.0, -1.0],
        "slope": [0.0] * 3,
        "velocity": [0.5, 0.0, 1.0],
        "slope_rate": [0.0] * 3,
    }
    np.testing.assert_allclose(controller.force(m, 0.1), [-6.0, -2.0, -27.0])
    np.testing.assert_array_equal(ZeroController().force(m, 0.1), [0.0, 0.0, 0.0])


def _measurement_sequence(seed: int, n: int, steps: int) -> list[dict]:
    rng = np.random.default_rng(seed)
    return [_measurements(rng, n) for _ in range(steps)]


def test_adaptive_pd_with_zero_pd_gains_is_the_adaptive_law():
    gains = AdaptiveGains(gamma_mass=1e9, gamma_disturbance=1e3)  # visible adaptation
    combined = AdaptivePDController(kp=0.0, kd=0.0, gains=gains)
    adaptive = AdaptiveRobustController(gains)
    for m in _measurement_sequence(4, 3, 6):
        np.testing.assert_array_equal(combined.force(m, 0.1), adaptive.force(m, 0.1))
        np.testing.assert_array_equal(combined.mass_estimate, adaptive.mass_estimate)
        np.testing.assert_array_equal(combined.disturbance_bound_estimate, adaptive.disturbance_bound_estimate)
    assert np.all(combined.mass_estimate != gains.mass_initial)


def test_adaptive_pd_is_the_adaptive_force_plus_the_pd_force():
    # the two parents run side by side on the same measurements: the sum, bit for bit
    gains = AdaptiveGains(gamma_mass=1e9, gamma_disturbance=1e3)
    kp, kd = (1e6, 2e6, 3e5), (4e6, 5e6, 6e5)
    combined = AdaptivePDController(kp=kp, kd=kd, gains=gains)
    adaptive, pd = AdaptiveRobustController(gains), PDController(kp=kp, kd=kd)
    for m in _measurement_sequence(5, 2, 6):
        np.testing.assert_array_equal(combined.force(m, 0.1), adaptive.force(m, 0.1) + pd.force(m, 0.1))
    np.testing.assert_array_equal(combined.mass_estimate, adaptive.mass_estimate)


def test_adaptive_pd_episode_start_resets_its_adaptive_state():
    gains = AdaptiveGains(gamma_mass=1e9, gamma_disturbance=1e3)
    controller = AdaptivePDController(gains=gains)
    scales = ObservationScales()
    for m in _measurement_sequence(6, 2, 4):
        controller.predict(measurements_to_observation(m, scales))
    kept = controller.mass_estimate[1]
    obs = measurements_to_observation(_measurements(np.random.default_rng(7), 2), scales)
    fresh = AdaptivePDController(gains=gains).predict(obs[0])[0]
    actions, _ = controller.predict(obs, episode_start=np.array([True, False]))
    np.testing.assert_array_equal(actions[0], fresh)
    assert controller.mass_estimate[1] != kept  # env 1 kept adapting
    controller.reset(env_mask=np.array([True, False]))
    assert controller.mass_estimate[0] == gains.mass_initial
    np.testing.assert_array_equal(controller.disturbance_bound_estimate[0], gains.disturbance_initial)


@pytest.mark.parametrize(("env_id", "preset"), [("RiserVessel3D-v1", "nominal"), ("RiserVessel3DRandom-v1", "random")])
def test_from_env_takes_the_task_preset(env_id, preset):
    from riser_gym.envs.sb3 import make_sb3_vec_env

    venv = make_sb3_vec_env(env_id, num_envs=1)
    for policy_class, presets in ((PDController, PD_GAINS), (AdaptivePDController, ADAPTIVE_PD_GAINS)):
        policy = policy_class.from_env(venv)
        np.testing.assert_array_equal(policy.kp, presets[preset][0])
        np.testing.assert_array_equal(policy.kd, presets[preset][1])
        np.testing.assert_array_equal(policy_class.from_env(venv, kp=1.0).kp, [1.0, 1.0, 1.0])
    venv.close()


# ---------------------------------------------------------------------- physics
def test_adaptive_law_removes_energy_from_an_undisturbed_linear_riser():
    # no damping, no loads, small amplitude: uncontrolled, the energy stays; controlled, it drains
    params = RiserParams(c=0.0, d_a=0.0)
    sim = RiserSimulator(params, n_elements=40, num_envs=2, vessel_disturbance="none", distributed_load="none")
    sim.reset(displacement=0.1 * sim.paper_initial_displacement())
    start = sim.energy()
    controller = AdaptiveRobustController()
    controlled = RiserSimulator(params, n_elements=40, vessel_disturbance="none", distributed_load="none")
    controlled.reset(displacement=0.1 * controlled.paper_initial_displacement())
    run_closed_loop(controlled, controller, 30.0)
    free = RiserSimulator(params, n_elements=40, vessel_disturbance="none", distributed_load="none")
    free.reset(displacement=0.1 * free.paper_initial_displacement())
    run_closed_loop(free, ZeroController(), 30.0)
    assert free.energy()[0] == pytest.approx(start[0], rel=1e-3)
    assert controlled.energy()[0] < 0.2 * free.energy()[0]


# ---------------------------------------------------------------------- protocol
@pytest.mark.parametrize("policy_class", ALL_POLICIES)
def test_batch_and_single_give_the_same_actions(policy_class):
    rng = np.random.default_rng(1)
    scales = ObservationScales()
    batch = policy_class()
    singles = [policy_class() for _ in range(3)]
    for step in range(5):
        obs = measurements_to_observation(_measurements(rng, 3), scales)
        start = np.array([step == 0] * 3)
        actions, _ = batch.predict(obs, episode_start=start)
        assert actions.shape == (3, 3) and actions.dtype == np.float32
        for e, single in enumerate(singles):
            action, _ = single.predict(obs[e], episode_start=start[e : e + 1])
            assert action.shape == (3,)
            np.testing.assert_array_equal(action, actions[e])


def test_episode_start_resets_the_estimates():
    gains = AdaptiveGains(gamma_mass=1e9, gamma_disturbance=1e3)  # visible adaptation
    controller = AdaptiveRobustController(gains)
    rng = np.random.default_rng(2)
    scales = ObservationScales()
    for _ in range(5):
        controller.predict(measurements_to_observation(_measurements(rng, 2), scales))
    before_mass = controller.mass_estimate
    before_bounds = controller.disturbance_bound_estimate
    assert np.all(before_mass != gains.mass_initial)
    assert np.all(before_bounds != gains.disturbance_initial)
    obs = measurements_to_observation(_measurements(rng, 2), scales)
    fresh = AdaptiveRobustController(gains).predict(obs[0])[0]
    actions, _ = controller.predict(obs, episode_start=np.array([True, False]))
    np.testing.assert_array_equal(actions[0], fresh)  # env 0 acted from the initial estimates
    assert np.all(controller.mass_estimate[1] != before_mass[1])  # env 1 kept adapting
    controller.reset(env_mask=np.array([True, False]))
    assert controller.mass_estimate[0] == gains.mass_initial
    np.testing.assert_array_equal(controller.disturbance_bound_estimate[0], gains.disturbance_initial)
    assert controller.mass_estimate[1] != gains.mass_initial


def test_batch_size_change_resets():
    controller = AdaptiveRobustController(AdaptiveGains(gamma_mass=1e9))
    rng = np.random.default_rng(3)
    controller.predict(measurements_to_observation(_measurements(rng, 2), ObservationScales()))
    assert controller.num_envs == 2
    controller.predict(measurements_to_observation(_measurements(rng, 4), ObservationScales()))
    assert controller.num_envs == 4 and controller.mass_estimate.shape == (4,)


def test_actions_are_scaled_and_clipped_forces():
    limits = ForceLimits(u=1e6, v=2e6, w=5e5)
    controller = PDController(kp=(1e5, 1e5, 1e5), kd=0.0, limits=limits)
    m = {
        "displacement": [1.0, 100.0, -1.0],
        "slope": [0.0] * 3,
        "velocity": [0.0] * 3,
        "slope_rate": [0.0] * 3,
    }
    action, state = controller.predict(measurements_to_observation(m, controller.scales))
    assert state is None
    np.testing.assert_allclose(action, [-0.1, -1.0, 0.2], rtol=1e-5)


# ---------------------------------------------------------------------- bad input
@pytest.mark.parametrize("policy_class", ALL_POLICIES)
def test_bad_observations_raise(policy_class):
    policy = policy_class()
    with pytest.raises(ValueError, match="observation"):
        policy.predict(np.zeros(11))
    with pytest.raises(ValueError, match="observation"):
        policy.predict(np.zeros((2, 3, 12)))
    obs = np.zeros(12)
    obs[4] = np.nan
    with pytest.raises(ValueError, match="observation"):
        policy.predict(obs)


@pytest.mark.parametrize("name", ["k", "kappa_p", "kappa_q", "kappa_r", "mu_1", "mu_2", "mu_3", "mu_4", "riser_length"])
def test_negative_adaptive_gains_raise(name):
    with pytest.raises(ValueError, match=name):
        AdaptiveGains(**{name: -1.0})


def test_other_bad_parameters_raise():
    with pytest.raises(ValueError, match="kp"):
        PDController(kp=(-1.0, 1.0, 1.0))
    with pytest.raises(ValueError, match="kd"):
        PDController(kd=float("nan"))
    with pytest.raises(ValueError, match="control_dt"):
        ZeroController(control_dt=-0.1)
    with pytest.raises(ValueError, match="mass_initial"):
        AdaptiveGains(mass_initial=3.0 * 9.6e6)
    with pytest.raises(ValueError, match="disturbance_bounds"):
        SgnAdaptiveController(disturbance_bounds=(1.0, -1.0, 1.0))
    with pytest.raises(ValueError, match="dt"):
        AdaptiveRobustController().force(_measurements(np.random.default_rng(0)), 0.0)


# ---------------------------------------------------------------------- env and SB3
def _make_env(**kwargs):
    import riser_gym  # noqa: F401  (registers the ids)

    return gym.make("RiserVessel3D-v1", **kwargs)


@pytest.mark.parametrize("policy_class", ALL_POLICIES)
def test_evaluate_policy_accepts_every_baseline(policy_class):
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.evaluation import evaluate_policy
    from stable_baselines3.common.monitor import Monitor

    _make_env().close()
    vec_env = make_vec_env(lambda: _make_env(max_episode_steps=30), n_envs=2)
    policy = policy_class.from_env(vec_env)
    mean, std = evaluate_policy(policy, vec_env, n_eval_episodes=2)
    assert math.isfinite(mean) and math.isfinite(std)
    single = Monitor(_make_env(max_episode_steps=30))
    policy = policy_class.from_env(single)
    assert policy.control_dt == single.unwrapped.config.control_dt
    mean, _ = evaluate_policy(policy, single, n_eval_episodes=1)
    assert math.isfinite(mean)
    vec_env.close()
    single.close()


def _episode_scores(policy_class, env_id: str, seeds: range) -> np.ndarray:
    """The env's score (total cost) of one full episode per seed, batched (fewer than 8 envs:
    the serial kernel, no parallel compile)."""
    from riser_gym.envs.sb3 import make_sb3_vec_env

    venv = make_sb3_vec_env(env_id, num_envs=len(seeds))
    venv.seed(seeds[0])
    obs = venv.reset()
    policy = policy_class.from_env(venv)
    totals = np.zeros(len(seeds))
    episode_start = np.ones(len(seeds), dtype=bool)
    for _ in range(venv.config.max_episode_steps):
        action, _ = policy.predict(obs, episode_start=episode_start)
        obs, reward, episode_start, infos = venv.step(action)
        totals -= reward
        assert not any(info["termination_code"] for info in infos)
    venv.close()
    return totals


def test_baselines_rank_on_the_nominal_task():
    # the env's episode score on the paper's case, lower is better: tuned PD < adaptive law
    # < no control, and PD on the adaptive law beats the adaptive law. It does not beat PD
    # alone (docs/baselines.md): the adaptive law's own velocity gain 2 kappa = 4e6 N s/m on
    # p, q is above the tuned PD's 2.7e6, and a PD term can only add to it.
    scores = {
        policy_class: float(_episode_scores(policy_class, "RiserVessel3D-v1", range(1))[0])
        for policy_class in (AdaptivePDController, PDController, AdaptiveRobustController, ZeroController)
    }
    assert scores[PDController] < scores[AdaptiveRobustController] < scores[ZeroController]
    assert scores[AdaptivePDController] < scores[AdaptiveRobustController]


def test_tuned_pd_beats_zero_control_on_random_training_seeds():
    seeds = range(4)  # training seeds (the search's 0..15), never the held-out 1000+
    pd = _episode_scores(PDController, "RiserVessel3DRandom-v1", seeds)
    zero = _episode_scores(ZeroController, "RiserVessel3DRandom-v1", seeds)
    assert pd.mean() < zero.mean()


# ---------------------------------------------------------------------- paper study
def test_paper_study_metrics_on_a_short_run(tmp_path):
    from baselines import paper

    study = paper.run_study(horizon=4.0)
    assert set(study) == {"none", "proposed", "sgn", "pd", "lqg"}
    row = study["proposed"][1]
    assert row["max_early"] == pytest.approx([10.0, 10.0, 10.0], abs=0.5)
    assert all(v > 0 for v in row["peak_force"])
    assert study["none"][1]["peak_force"] == [0.0, 0.0, 0.0]
    assert study["sgn"][1]["final_disturbance_bound_estimate"] == list(PAPER_DISTURBANCE_BOUNDS)
    paper.main(["--out", str(tmp_path), "--horizon", "4", "--no-figures"])
    assert (tmp_path / "metrics.json").exists() and (tmp_path / "metrics.md").exists()
