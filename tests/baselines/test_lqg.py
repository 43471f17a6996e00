"""The linearised riser, the LQG controller and the laws on estimated rates."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import riser_gym  # noqa: F401  (registers the ids)
from baselines.adaptive import AdaptiveRobustController
from baselines.classical import PDController, ZeroController
from baselines.estimated_rates import AdaptiveKFController, PDKFController, SgnKFController
from baselines.lqg import LQGController, LQGDesign, lq_optimal_cost
from baselines.tune_lqg import episode_scores
from riser_gym import RiserSimulator
from riser_gym.disturbances import CurrentLoad
from riser_gym.linear import field_of, linearize, state_of
from riser_gym.measurements import observation_to_measurements


@pytest.fixture(scope="module")
def models():
    return linearize()


@pytest.fixture(scope="module")
def controller():
    return LQGController()


def _relative_l2(predicted, true) -> float:
    return float(np.sqrt(np.sum((predicted - true) ** 2) / np.sum(true**2)))


# ---------------------------------------------------------------------- linear model
def test_linear_model_reproduces_the_nonlinear_simulator_at_small_amplitude(models):
    # 1 cm initial offset on every axis, a small random force on the vessel, 100 s
    rng = np.random.default_rng(0)
    forces = rng.uniform(-1e3, 1e3, (1000, 3))
    sim = RiserSimulator(vessel_disturbance="none", distributed_load="none")
    sim.reset(displacement=np.tile(0.01 * sim.s / sim.l, (3, 1)))
    states = [state_of(sim.displacement, sim.velocity, a)[0] for a in range(3)]
    predicted, true = [], []
    for force in forces:
        sim.advance(force, 0.1)
        states = [m.A @ z + m.b * f for m, z, f in zip(models, states, force, strict=True)]
        predicted.append(np.concatenate(states))
        true.append(np.concatenate([state_of(sim.displacement, sim.velocity, a)[0] for a in range(3)]))
    assert _relative_l2(np.array(predicted), np.array(true)) < 1e-3


def test_linear_model_of_the_static_drag(models):
    # the current's drag alone (steady, no lift): f = 1 nominal drag along p
    load = CurrentLoad(modulation=0.0, lift_coefficient=0.0)
    sim = RiserSimulator(vessel_disturbance="none", distributed_load=load)
    sim.reset(displacement=np.zeros((3, 101)))
    z = np.zeros(200)
    predicted, true = [], []
    for _ in range(1000):
        sim.advance(np.zeros(3), 0.1)
        z = models[0].A @ z + models[0].g
        predicted.append(z)
        true.append(state_of(sim.displacement, sim.velocity, 0)[0])
    assert _relative_l2(np.array(predicted), np.array(true)) < 1e-3
    assert np.abs(sim.displacement[0, 1]).max() < 1e-9  # heading 0: nothing on q
    np.testing.assert_array_equal(field_of(z)[0], 0.0)


def test_axes_at_rest_decouple_and_p_equals_q(models):
    p, q, r = models
    np.testing.assert_array_equal(p.A, q.A)
    np.testing.assert_array_equal(p.b, q.b)
    assert not np.any(r.g)
    assert r.A.shape == p.A.shape == (200, 200)
    assert not np.allclose(r.A, p.A)


# ---------------------------------------------------------------------- LQR and Kalman filter
def test_closed_loop_and_estimator_are_stable(controller):
    for axis in controller.axes:
        assert axis.closed_loop_radius < 1.0
        assert axis.estimator_radius < 1.0
        # the separation principle: plant and error dynamics together
        n = axis.n_x + 1
        plant = axis.F[:n, :n] - np.outer(axis.G[:n], axis.K[:n])
        assert np.abs(np.linalg.eigvals(plant)).max() < 1.0


def test_riccati_cost_equals_the_cost_simulated_on_the_linear_model(controller):
    for axis in controller.axes:
        xi = np.zeros(len(axis.F))
        xi[: axis.n_x // 2] = np.linspace(0.0, 10.0, 101)[1:]  # the paper's 10 s / l, at rest
        predicted = xi @ axis.P @ xi
        total = 0.0
        for _ in range(200_000):
            a = -axis.K @ xi
            stage = xi @ axis.Q @ xi + 2.0 * a * (xi @ axis.N) + axis.R * a * a
            total += stage
            xi = axis.F @ xi + axis.G * a
            if stage < 1e-14 * total:
                break
        assert total == pytest.approx(predicted, rel=1e-6)


def test_design_cost_is_the_envs_reward(controller):
    # small amplitude, no loads: each step's -reward equals the design's stage cost on the true state
    env = gym.make("RiserVessel3D-v1", vessel_disturbance="none", distributed_load="none")
    sim = env.unwrapped.task.sim
    env.reset(seed=0, options={"displacement": np.tile(0.05 * sim.s / sim.l, (3, 1))})
    rng = np.random.default_rng(1)
    previous = np.zeros(3)
    for k in range(30):
        action = rng.uniform(-0.01, 0.01, 3).astype(np.float32)
        applied = action.astype(float)
        stage = 0.0
        for i, axis in enumerate(controller.axes):
            xi = np.zeros(len(axis.F))
            xi[: axis.n_x] = state_of(sim.displacement, sim.velocity, i)[0]
            xi[axis.n_x] = previous[i]
            Q, N, R = axis.Q, axis.N, axis.R
            if k == 0:  # no rate cost on an episode's first step
                rate = np.zeros(len(xi))
                rate[axis.n_x] = 1.0
                Q, N, R = Q - 100.0 * np.outer(rate, rate), N + 100.0 * rate, R - 100.0
            stage += xi @ Q @ xi + 2.0 * applied[i] * (xi @ N) + R * applied[i] ** 2
        _, reward, *_ = env.step(action)
        assert -reward == pytest.approx(stage, rel=2e-3)
        previous = applied


def test_finite_horizon_optimum_is_below_the_infinite_horizon_riccati_cost(controller):
    shape = np.tile(np.linspace(0.0, 0.5, 101), (3, 1))
    infinite = 0.0
    for i, axis in enumerate(controller.axes):
        xi = np.zeros(len(axis.F))
        xi[: axis.n_x // 2] = shape[i, 1:]
        infinite += xi @ axis.P @ xi
    short, episode = lq_optimal_cost(controller.axes, shape, 10), lq_optimal_cost(controller.axes, shape, 1000)
    assert short < episode <= infinite * (1 + 1e-9)
    assert lq_optimal_cost(controller.axes, 2.0 * shape, 1000) == pytest.approx(4.0 * episode, rel=1e-9)


def test_kalman_steady_covariance_matches_a_long_run(controller):
    axis = controller.axes[2]  # heave: the smallest filter
    rng = np.random.default_rng(3)
    gain = axis.gains[-1]
    # sample the process noise from its (low-rank plus tiny) covariance
    values, vectors = np.linalg.eigh(axis.process_cov)
    root = vectors * np.sqrt(np.clip(values, 0.0, None))
    noise_root = np.sqrt(np.diag(axis.noise_cov))
    z = rng.multivariate_normal(np.zeros(len(axis.Az)), axis.steady_cov)
    estimate = np.zeros_like(z)
    errors = []
    for k in range(30_000):
        y = axis.Cz @ z + noise_root * rng.standard_normal(2)
        estimate = estimate + gain @ (y - axis.Cz @ estimate)
        if k >= 2000:
            errors.append(z - estimate)
        z = axis.Az @ z + root @ rng.standard_normal(len(z))
        estimate = axis.Az @ estimate
    errors = np.array(errors)
    top, velocity, vessel_force = axis.n_x // 2 - 1, axis.n_x - 1, axis.n_x
    for index in (top, velocity, vessel_force):
        empirical = errors[:, index].var()
        assert empirical == pytest.approx(axis.steady_cov[index, index], rel=0.25), index


# ---------------------------------------------------------------------- the controller in the env
def test_lqg_removes_the_static_offset_and_estimates_the_constant_loads():
    from riser_gym.envs.sb3 import make_sb3_vec_env

    venv = make_sb3_vec_env("RiserVessel3D-v1", num_envs=1)
    observation = venv.reset()
    policy = LQGController.from_env(venv)
    start = np.ones(1, dtype=bool)
    total = 0.0
    for _ in range(1000):
        action, _ = policy.predict(observation, episode_start=start)
        start[:] = False
        observation, reward, _, infos = venv.step(action)
        total -= float(reward[0])
    assert total < 60.0
    estimate = policy.disturbance_estimate[0]
    assert estimate[0, 0] == pytest.approx(1e5, rel=0.05) and estimate[2, 0] == pytest.approx(3e4, rel=0.05)
    assert estimate[0, 1] == pytest.approx(1.0, abs=0.1) and abs(estimate[1, 1]) < 0.15
    assert np.abs(infos[0]["top_displacement"]).max() < 0.1  # the 0.3-0.5 m static offset is gone


def test_lqg_beats_the_tuned_pd_on_the_nominal_task_and_on_random_training_seeds(controller):
    nominal = {c: episode_scores(c.from_env, "RiserVessel3D-v1", [0])[0] for c in (LQGController, PDController)}
    assert nominal[LQGController] < nominal[PDController]
    # the nominal task's ceiling: the LQ optimum of its episode from the paper's initial shape
    ceiling = lq_optimal_cost(controller.axes, np.tile(np.linspace(0.0, 10.0, 101), (3, 1)))
    assert ceiling < nominal[PDController] and abs(nominal[LQGController] - ceiling) < 0.02 * ceiling
    seeds = range(4)  # training seeds
    lqg = episode_scores(LQGController.from_env, "RiserVessel3DRandom-v1", seeds)
    pd = episode_scores(PDController.from_env, "RiserVessel3DRandom-v1", seeds)
    assert lqg.mean() < pd.mean()


def test_estimated_rates_improve_the_laws_on_the_noisy_task():
    seeds = range(4)  # training seeds
    scores = {
        c: episode_scores(c.from_env, "RiserVessel3DRandom-v1", seeds)
        for c in (ZeroController, AdaptiveRobustController, AdaptiveKFController, PDController, PDKFController)
    }
    assert np.all(scores[AdaptiveKFController] < scores[ZeroController])
    assert scores[AdaptiveKFController].mean() < scores[AdaptiveRobustController].mean()
    assert scores[PDKFController].mean() < scores[PDController].mean()


def test_estimated_rates_on_noise_free_samples_track_the_true_rates():
    env = gym.make("RiserVessel3D-v1")
    observation, _ = env.reset(seed=0)
    policy = SgnKFController.from_env(env)
    sim = env.unwrapped.task.sim
    for k in range(200):
        m = observation_to_measurements(observation[None], env.unwrapped.config.scales)
        velocity, slope_rate = policy.estimated_rates(m)
        if k >= 50:
            np.testing.assert_allclose(velocity[0], sim.top_velocity[0], atol=2e-3)
        action = np.zeros(3)
        policy.estimator.filter_predict(action[None])
        observation, *_ = env.step(action.astype(np.float32))
    assert policy.disturbance_bound_estimate.shape == (1, 3)  # the law's states read through


# ---------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"effort_scale": (1.0, -1.0, 1.0)}, "effort_scale"),
        ({"effort_scale": (1.0, 1.0)}, "effort_scale"),
        ({"force_noise": float("nan")}, "force_noise"),
        ({"load_noise": -1.0}, "load_noise"),
        ({"disturbance_decay": 1.0}, "disturbance_decay"),
    ],
)
def test_bad_design_is_refused_with_the_parameter_named(kwargs, match):
    with pytest.raises(ValueError, match=match):
        LQGDesign(**kwargs)


def test_bad_controller_input_is_refused():
    with pytest.raises(ValueError, match="task config"):
        LQGController.from_env(gym.make("Pendulum-v1"))
    with pytest.raises(ValueError, match="displacement weight"):
        LQGController(weights=(0.0, 0.1, 100.0))
    with pytest.raises(ValueError, match="weights"):
        LQGController(weights=(0.01, -0.1, 100.0))
    with pytest.raises(ValueError, match="design"):
        LQGController(design={"effort_scale": 1})
    with pytest.raises(ValueError, match="control_dt"):
        LQGController().force({k: np.zeros(3) for k in ("displacement", "slope", "velocity", "slope_rate")}, 0.05)
    with pytest.raises(ValueError, match="estimator"):
        AdaptiveKFController(estimator=PDController())
