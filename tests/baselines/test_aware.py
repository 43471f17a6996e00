"""The scenario-aware LQG designs: the actuator model, the fault-aware filter, and their scores."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import riser_gym  # noqa: F401  (registers the ids)
from baselines.aware import (
    LinearActuator,
    LQGActuatorController,
    LQGActuatorTrainController,
    LQGFaultsController,
    LQGHeaveController,
    LQGVIVController,
    TensionSchedule,
    top_tension_reader,
    training_model,
    wake_drag_columns,
)
from baselines.lqg import LQGController
from baselines.registry import baseline_class
from baselines.tune_lqg import episode_scores
from riser_gym.envs.actuator import LEVELS as ACTUATOR_LEVELS
from riser_gym.envs.actuator import Actuator, ActuatorModel
from riser_gym.envs.sensor_faults import LEVELS as FAULT_LEVELS
from riser_gym.envs.sensor_faults import SensorFaults
from riser_gym.linear import linearize
from tests.limits import FLOAT32_ULP

LIMITS = np.array([1e7, 1e7, 2e6])
SEEDS = [0, 1, 2, 3]  # training seeds of the score checks
ACTUATORS = [ActuatorModel(**ACTUATOR_LEVELS[lv][sp]["actuator"]) for lv in ACTUATOR_LEVELS for sp in ("train", "test")]


@pytest.fixture(scope="module")
def random_env():
    return gym.make("RiserVessel3DRandom-v1")


def _rollout_actions(policy, env, steps, seed=0):
    obs, _ = env.reset(seed=seed)
    actions = []
    for k in range(steps):
        action, _ = policy.predict(obs, episode_start=np.array([k == 0]))
        actions.append(action)
        obs, *_ = env.step(action)
    return np.array(actions)


# ---------------------------------------------------------------------- actuator model
@pytest.mark.parametrize("model", [*ACTUATORS, ActuatorModel(lag=0.5), ActuatorModel(delay=0.3), ActuatorModel()])
def test_linear_actuator_model_predicts_the_envs_applied_force(model):
    # random commands with jumps: saturation and rate limit are hit; the controller's model
    # (limit the command, then the linear delay line and lag) against the env's Actuator
    rng = np.random.default_rng(1)
    commands = np.cumsum(rng.normal(0.0, 0.3, (400, 4, 3)), axis=0).clip(-1.0, 1.0)
    env_actuator = Actuator(model, 4, LIMITS, 0.1)
    linear = LinearActuator.of(model, 0.1)
    S, s, h, h0 = linear.matrices()
    w = np.zeros((4, 3, linear.size))
    previous = np.zeros((4, 3))
    for command in commands:
        sent = linear.limit(command, previous)
        modelled = (w @ h + h0 * sent) * LIMITS
        w = w @ S.T + sent[..., None] * s
        previous = sent
        applied = env_actuator.apply(command * LIMITS)
        np.testing.assert_allclose(modelled, applied, rtol=0, atol=1e-9 * LIMITS.max())
        # the limited command is what the env's thrusters then pass unchanged
    assert np.abs(env_actuator.force).max() > 0


def test_actuator_design_is_stabilising_and_without_dynamics_is_lqg(random_env):
    for model in (ActuatorModel(**ACTUATOR_LEVELS["hard"]["test"]["actuator"]), ActuatorModel(lag=0.5, delay=0.3)):
        controller = LQGActuatorController.from_env(random_env, actuator=model)
        for axis in controller.actuator_axes:
            assert axis.closed_loop_radius < 1.0
            assert len(axis.K) == axis.n_x + 1 + axis.n_d + controller.actuator.size
    # the ideal actuator: the augmented gain is LQG's, and 0 on the (idle) actuator states
    ideal = LQGActuatorController.from_env(random_env, actuator=ActuatorModel())
    for plain, augmented in zip(ideal.axes, ideal.actuator_axes, strict=True):
        n = len(plain.K)
        np.testing.assert_allclose(augmented.K[:n], plain.K, rtol=0, atol=1e-9 * np.abs(plain.K).max())
        np.testing.assert_allclose(augmented.K[n:], 0.0, atol=1e-9 * np.abs(plain.K).max())


@pytest.mark.parametrize("cls, field", [(LQGActuatorController, "actuator"), (LQGVIVController, "viv")])
def test_without_the_scenario_the_design_is_exactly_lqg(random_env, cls, field):
    assert getattr(cls.from_env(random_env), field) is None
    aware = _rollout_actions(cls.from_env(random_env), random_env, 60)
    plain = _rollout_actions(LQGController.from_env(random_env), random_env, 60)
    np.testing.assert_array_equal(aware, plain)


def test_actuator_aware_commands_stay_inside_the_limits():
    env = gym.make("RiserActuatorHard-v1")
    controller = LQGActuatorController.from_env(env)
    actions = _rollout_actions(controller, env, 200)
    model = env.unwrapped.config.actuator
    assert np.abs(actions).max() <= model.saturation + 1e-9
    assert np.abs(np.diff(actions, axis=0)).max() <= model.rate_limit * 0.1 + 1e-9
    assert np.abs(actions[0]).max() <= model.rate_limit * 0.1 + 1e-9  # from idle thrusters


# ---------------------------------------------------------------------- sensor faults
def test_faults_none_is_lqg(random_env):
    # the per-env modal covariance recursion (numba kernels) reproduces LQG's time-varying gains
    # (numpy): the float32 actions part by rounding alone, one float32 ulp of the limit 1 at most
    # (measured: a quarter of it). Not rerun on the plain CPU paths (not marked cross_backend):
    # its LQG design takes a minute on SSE4 BLAS; the kernels are rerun by the modal test below
    aware = _rollout_actions(LQGFaultsController.from_env(random_env), random_env, 60)
    plain = _rollout_actions(LQGController.from_env(random_env), random_env, 60)
    np.testing.assert_allclose(aware, plain, rtol=0, atol=FLOAT32_ULP)


def test_faults_filter_skips_invalid_samples_and_gates_outliers(random_env):
    faults = SensorFaults(**FAULT_LEVELS["hard"]["train"]["sensor_faults"])
    controller = LQGFaultsController.from_env(random_env, sensor_faults=faults)
    zero = {k: np.zeros((2, 3)) for k in ("displacement", "slope", "velocity", "slope_rate")}
    controller.force(zero, 0.1)  # settle the first step
    before = {k: v.copy() for k, v in controller._state.items()}
    # env 0: every sensor invalid and a wild sample: nothing changes in the update
    m = {k: v.copy() for k, v in zero.items()}
    m["displacement"][:] = 50.0
    m["slope"][:] = 1.0
    m["valid"] = np.array([[False] * 6, [True] * 6])
    controller.filter_update(m)
    for axis in "pqr":
        np.testing.assert_array_equal(controller._state[f"z_{axis}"][0], before[f"z_{axis}"][0])
        np.testing.assert_array_equal(controller._state[f"cov_{axis}"][0], before[f"cov_{axis}"][0])
    # env 1: valid, but 50 m and 1 rad are far outside the gate: rejected, counted, estimate unchanged
    assert controller._state["rejected"][1].tolist() == [1] * 6
    assert controller._state["rejected"][0].sum() == 0
    np.testing.assert_array_equal(controller._state["z_p"][1], before["z_p"][1])
    # small, plausible samples pass and move the estimate (and the bias estimate)
    m["displacement"][:] = 1e-3
    m["slope"][:] = 1e-6
    controller.filter_update(m)
    assert controller._state["rejected"][1].tolist() == [1] * 6
    assert not np.array_equal(controller._state["z_p"][1], before["z_p"][1])


@pytest.mark.cross_backend
def test_faults_modal_covariance_is_the_direct_recursion(random_env):
    # the controller's kernels (modal covariance, sequential scalar updates, in place, env by env)
    # against the textbook Kalman recursion in the physical state, on random validity patterns
    from baselines._fault_kernels import fault_predict, fault_update

    faults = SensorFaults(**FAULT_LEVELS["hard"]["test"]["sensor_faults"])
    controller = LQGFaultsController.from_env(random_env, sensor_faults=faults)
    f = controller.filters[2]
    rng = np.random.default_rng(0)
    cov = (f.V @ f.prior @ f.V.conj().T).real
    x = f.prior_mean.copy()
    modal, z = f.prior[None].copy(), f.prior_mean[None].copy()
    Q = (f.V @ f.process @ f.V.conj().T).real
    rejected = np.zeros((1, 6), dtype=np.int64)
    for _ in range(30):
        valid = rng.random(2) < 0.7  # a random validity pattern
        samples = rng.normal(0.0, 1e-2, 2)
        displacement, slope, flags = np.zeros((1, 3)), np.zeros((1, 3)), np.zeros((1, 6), dtype=bool)
        displacement[0, 2], slope[0, 2], flags[0, [2, 5]] = samples[0], samples[1], valid  # axis r
        for j in np.flatnonzero(valid):
            c, r = f.Cz[j], f.noise_var[j]
            pc = cov @ c
            x = x + pc * (samples[j] - x @ c) / (c @ pc + r)
            cov = cov - np.outer(pc, pc) / (c @ pc + r)
        fault_update(
            modal, z, f.H, f.Cz, f.V_real, f.V_imag, f.noise_var, displacement, slope, flags, rejected, 2, 4.0, False
        )
        action = rng.uniform(-1.0, 1.0)
        cov = f.Az @ cov @ f.Az.T + Q
        x = f.Az @ x + action * f.Bz
        fault_predict(modal, f.decay, f.process)
        z = z @ f.Az.T + action * f.Bz
    back = (f.V @ modal[0] @ f.V.conj().T).real
    # the same recursion, up to rounding amplified by the eigenbasis (condition number ~1e3, 30
    # steps: 7e-7 of the largest covariance entry, 8e-6 of the largest estimate); a wrong
    # recursion differs at order one
    assert np.abs(back - cov).max() <= 1e-5 * np.abs(cov).max()
    assert np.abs(z[0] - x).max() <= 1e-4 * np.abs(x).max()
    assert not rejected.any()  # the gate off: nothing counted


# ---------------------------------------------------------------------- VIV (the current's drag)
def test_the_wake_drag_column_of_the_sheared_profile_is_the_base_currents():
    """Two code paths, one load: the wake's mean drag on its sheared profile (floor 0.2, C_D 1.2,
    D 0.5 m) at 1 m/s is the base current's drag at its nominal speed, whose column
    ``linearize`` builds through the distributed load."""
    base = linearize(None, 40, 0.1)
    columns = wake_drag_columns(40, 0.1, "sheared", 0.5)
    for axis in range(2):
        np.testing.assert_allclose(columns[axis], base[axis].g, rtol=1e-12, atol=1e-16)
    stepped = wake_drag_columns(40, 0.1, "stepped", 0.5)[0]
    assert not np.allclose(stepped, base[0].g, rtol=0.1)  # another shape


def test_viv_aware_filter_estimates_the_stepped_currents_drag():
    """On the nominal plant in a steady stepped current of 2.4 m/s along +p (the step at the
    design's fraction), the VIV-aware filter's static load converges to U^2 = 5.76 (its unit is the
    1 m/s drag); nominal LQG, whose load has the sheared shape, reads another number."""
    viv = {"profile": "stepped", "speed": [2.4, 2.4], "heading": [0.0, 0.0], "step_fraction": [0.65, 0.65]}
    env = gym.make("RiserVessel3D-v1", viv={**viv, "lift_coefficient": 0.0})
    estimates = {}
    for name, cls in (("aware", LQGVIVController), ("plain", LQGController)):
        controller = cls.from_env(env)
        _rollout_actions(controller, env, 600)
        estimates[name] = controller.disturbance_estimate[0, 0, 1]
    assert estimates["aware"] == pytest.approx(2.4**2, rel=0.1)
    assert abs(estimates["plain"] / 2.4**2 - 1.0) > 0.2


def test_the_training_split_designs_know_the_training_model_only():
    """``lqg_actuator_train`` on the test split is designed on the training split's actuator;
    ``lqg_faults`` is the same design on both splits (what it reads of the fault model, the
    drifts and whether outliers occur, the splits share); ``lqg_viv`` reads the training current."""
    test = gym.make("RiserActuatorHard-v1", split="test")
    train_model = ActuatorModel(**ACTUATOR_LEVELS["hard"]["train"]["actuator"])
    assert LQGActuatorTrainController.from_env(test).actuator == LinearActuator.of(train_model, 0.1)
    assert LQGActuatorController.from_env(test).actuator != LinearActuator.of(train_model, 0.1)
    for level in FAULT_LEVELS:
        train, held_out = (SensorFaults(**FAULT_LEVELS[level][split]["sensor_faults"]) for split in ("train", "test"))
        assert (train.displacement_bias_drift, train.slope_bias_drift) == (
            held_out.displacement_bias_drift,
            held_out.slope_bias_drift,
        )
        assert (train.outlier_probability > 0) == (held_out.outlier_probability > 0)
    viv = training_model(gym.make("RiserVIVHard-v1", split="test"), "viv")
    assert viv == gym.make("RiserVIVHard-v1").unwrapped.config.viv


# ---------------------------------------------------------------------- heave (tension schedule)
SMALL = 20  # elements: the schedule's ten designs in seconds


def test_tension_schedule_interpolates_linearly_and_holds_at_the_ends():
    grid = np.array([1.0, 2.0, 4.0])
    schedule = TensionSchedule(grid, *(np.zeros(1),) * 5)
    w = schedule.weights(np.array([1.0, 1.5, 2.0, 3.0, 4.0, 0.2, 9.0]))
    expected = [[1, 0, 0], [0.5, 0.5, 0], [0, 1, 0], [0, 0.5, 0.5], [0, 0, 1], [1, 0, 0], [0, 0, 1]]
    np.testing.assert_allclose(w, expected, rtol=0, atol=1e-15)


def test_heave_schedule_at_the_nominal_tension_is_lqg():
    env = gym.make("RiserVessel3DRandom-v1", n_elements=SMALL, randomization={"tension_scale": (1.0, 1.0)})
    reader = top_tension_reader(env)
    env.reset(seed=0)
    assert reader() == pytest.approx([3.0e8])  # T0: the heave is off, the pre-tension drawn at 1
    scheduled = _rollout_actions(LQGHeaveController.from_env(env), env, 60)
    plain = _rollout_actions(LQGController.from_env(env), env, 60)
    np.testing.assert_allclose(scheduled, plain, rtol=1e-9, atol=1e-12)


def test_top_tension_reader_follows_the_heave_through_wrappers():
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from riser_gym.envs.sb3 import make_sb3_vec_env

    venv = VecNormalize(make_sb3_vec_env("RiserHeaveHard-v1", num_envs=2, n_elements=SMALL))
    reader = top_tension_reader(venv)
    venv.reset()
    seen = [reader()]
    for _ in range(50):
        venv.step(np.zeros((2, 3)))
        seen.append(reader())
    seen = np.array(seen)
    np.testing.assert_array_equal(seen[-1], venv.venv.task.sim.tension())
    assert seen.shape == (51, 2) and np.ptp(seen, axis=0).min() > 0.01 * 3.0e8  # the heave moves it
    dummy = DummyVecEnv([lambda: gym.make("RiserHeaveHard-v1", n_elements=SMALL)] * 2)
    dummy.reset()
    assert top_tension_reader(dummy)().shape == (2,)
    with pytest.raises(ValueError, match="cannot read the simulator"):
        top_tension_reader(object())
    with pytest.raises(ValueError, match="LQGHeaveController.tension must be a function"):
        LQGHeaveController(tension=3.0e8, n_elements=SMALL)
    env = gym.make("RiserHeaveHard-v1", n_elements=SMALL)
    wrong = LQGHeaveController.from_env(env, tension=lambda: np.full(3, 3.0e8))
    obs, _ = env.reset(seed=0)
    with pytest.raises(ValueError, match=r"tension\(\) must return shape \(1,\), got \(3,\)"):
        wrong.predict(obs)


def test_heave_schedule_blends_the_two_designs_around_each_tension():
    """Between grid points the filter's prediction, its gain and the LQR's action are the
    weighted sums over the whole grid (the schedule computes only the two designs in use)."""
    controller = LQGHeaveController(n_elements=SMALL)
    rng = np.random.default_rng(0)
    tensions = 3.0e8 * np.array([0.5, 0.93, 1.0, 1.37, 1.8])
    controller.reset(num_envs=len(tensions))
    controller._state["step"][:] = [0, 3, 50, 2000, 1]
    controller._weights = controller.schedules[0].weights(tensions)
    w, schedule, a = controller._weights, controller.schedules[0], controller.axes[0]
    z = rng.standard_normal((len(tensions), schedule.Az.shape[1]))
    action = rng.uniform(-1, 1, len(tensions))
    expected = np.einsum("eg,gen->en", w, z @ schedule.Az.transpose(0, 2, 1)) + action[:, None] * (w @ schedule.Bz)
    np.testing.assert_allclose(controller._predicted(0, a, z, action), expected, rtol=1e-12, atol=1e-12)
    step = np.minimum(controller._state["step"], schedule.gains.shape[1] - 1)
    expected = np.einsum("eg,genk->enk", w, schedule.gains[:, step])
    np.testing.assert_allclose(controller._kalman_gain(0, a), expected, rtol=1e-12, atol=1e-15)
    xi = rng.standard_normal((len(tensions), schedule.K.shape[1]))
    first = np.array([True, False, False, False, True])
    expected = -np.where(first, np.sum(xi * (w @ schedule.K0), 1), np.sum(xi * (w @ schedule.K), 1))
    np.testing.assert_allclose(controller._feedback(0, a, xi, first), expected, rtol=1e-12)


def test_heave_schedule_beats_lqg_on_a_plant_at_twice_the_tension():
    # the schedule's design at 2 T0 is LQG of that plant; LQG of T0 is mismatched
    kwargs = {"n_elements": SMALL, "randomization": {"tension_scale": (2.0, 2.0)}}
    scheduled = episode_scores(LQGHeaveController.from_env, "RiserVessel3DRandom-v1", SEEDS, **kwargs)
    plain = episode_scores(LQGController.from_env, "RiserVessel3DRandom-v1", SEEDS, **kwargs)
    assert np.all(scheduled < plain), (scheduled, plain)


def test_registry_names():
    assert baseline_class("lqg_actuator") is LQGActuatorController
    assert baseline_class("lqg_faults") is LQGFaultsController
    assert baseline_class("lqg_viv") is LQGVIVController
    assert baseline_class("lqg_actuator_train") is LQGActuatorTrainController
    assert baseline_class("lqg_heave") is LQGHeaveController


# ---------------------------------------------------------------------- scores (training seeds)


def test_actuator_aware_beats_lqg_on_the_hard_level():
    aware = episode_scores(LQGActuatorController.from_env, "RiserActuatorHard-v1", SEEDS)
    plain = episode_scores(LQGController.from_env, "RiserActuatorHard-v1", SEEDS)
    assert np.all(np.isfinite(aware))
    assert aware.mean() < 0.5 * plain.mean()


def test_faults_aware_beats_lqg_on_the_hard_level():
    aware = episode_scores(LQGFaultsController.from_env, "RiserSensorFaultsHard-v1", SEEDS)
    plain = episode_scores(LQGController.from_env, "RiserSensorFaultsHard-v1", SEEDS)
    assert np.all(np.isfinite(aware))
    assert aware.mean() < plain.mean()
