"""The gradient-trained policy: the torch task's observation and cost are the env's, training
through the model lowers the cost, and evaluate.py scores the result like every policy."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest
import torch

from agents import apg
from agents.cli import evaluate
from riser_gym import registered_kwargs, torch_backend
from riser_gym.envs import RiserVesselVectorEnv
from tests.limits import EVALUATION_RTOL, FLOAT32_ULP, assert_observations_agree, assert_programs_agree, drift

#: Sensor noise off: the torch task's and the env's samples compare without the generators' noise.
NO_NOISE = {"displacement_noise": 0.0, "slope_noise": 0.0}
#: The simulator each suite task steps, as tests/limits.py's DRIFT names it (the actuator's
#: thrusters act outside the simulator, on the random plant).
DRIFT_SCENARIO = {
    "RiserActuatorHard-v1": "random",
    "RiserVIVHard-v1": "viv",
    "RiserVIVHard-v2": "viv",  # its cost on the vibration about the episode's mean shape
    "RiserHeaveHard-v1": "heave",
}
#: The wake state's rows, as DRIFT names them.
WAKE_ROWS = ("wake_variable", "wake_rate", "wake_acceleration")


def noise_free_vec(env_id: str, num_envs: int, noise: dict | None = NO_NOISE) -> RiserVesselVectorEnv:
    """``env_id``'s task with ``noise`` instead of its registered noise (a variant, so built without
    the id, which refuses a change of the kwargs it fixes); ``None`` keeps the task's noise."""
    return RiserVesselVectorEnv(num_envs=num_envs, **{**registered_kwargs(env_id), **(noise or {})})


@pytest.mark.cross_backend
@pytest.mark.parametrize("env_id", ["RiserVessel3D-v1", "RiserVessel3DRandom-v1"])
def test_the_torch_task_observes_and_costs_as_the_env(env_id):
    """On the env's own state, torch's observation and cost are the env's numpy ones: one
    evaluation each, no steps carried (tests/limits.py: the float32 observation's rounding, one
    evaluation's rounding of the cost)."""
    vec = noise_free_vec(env_id, 3)
    obs, _ = vec.reset(seed=4)
    task = apg.TorchTask(vec)
    previous = task.sample(torch_backend.state_of(vec.unwrapped.task.sim)["x"], None)
    previous_action = None
    rng = np.random.default_rng(0)
    for _ in range(5):
        action = rng.uniform(-0.3, 0.3, (3, 3))
        obs, reward, *_ = vec.step(action.astype(np.float32))
        x = torch_backend.state_of(vec.unwrapped.task.sim)["x"]
        sample = task.sample(x, None)
        a = torch.as_tensor(action.astype(np.float32), dtype=torch.float64)
        assert_observations_agree(task.observe(sample, previous).numpy(), obs)
        np.testing.assert_allclose(task.cost(x, a, previous_action).numpy(), -reward, rtol=EVALUATION_RTOL)
        previous, previous_action = sample, a


@pytest.mark.cross_backend
@pytest.mark.parametrize("env_id", list(DRIFT_SCENARIO))
def test_the_torch_task_steps_the_suite_scenarios_as_the_env(env_id):
    """Through the thrusters (delay, saturation, rate limit, lag), the wake oscillators and the
    heaved tension, the torch task's rollout is the env's: state, applied force, observation, cost.

    The torch task and the env's numba kernel are two floating-point programs, so the states are
    held to tests/limits.py's measured drift at each period's step count (each wake row to its own
    scale: the coupling acceleration is near zero at some nodes, where a relative test per value
    measures nothing but that). The applied force is one evaluation per period of the same
    thruster arithmetic on the same commands, its lag a contraction that does not accumulate
    rounding. The observation is the env's float32. The cost is a sum of squares of the states
    (and of the same commands): its relative parting is one evaluation's plus twice the states'."""
    vec = noise_free_vec(env_id, 3)
    vec.reset(seed=4)
    task = apg.TorchTask(vec)
    sim = vec.unwrapped.task.sim
    state = torch_backend.state_of(sim)
    previous, previous_action = task.sample(state["x"], None), None
    scenario, steps_per_period = DRIFT_SCENARIO[env_id], sim.steps_for(vec.unwrapped.task.config.control_dt)
    force_atol = EVALUATION_RTOL * float(task.force_limits.max())  # for the forces near zero
    rng = np.random.default_rng(0)
    for period in range(1, 31):  # past the hard actuator's 1 s delay: the delayed commands arrive
        action = rng.uniform(-0.5, 0.5, (3, 3)).astype(np.float32)
        a = torch.as_tensor(action, dtype=torch.float64)
        force = task.applied_force(a)
        state = task.advance(state, force)
        obs, reward, _, _, info = vec.step(action)
        np.testing.assert_allclose(force.numpy(), info["force"], rtol=EVALUATION_RTOL, atol=force_atol)
        n_steps = period * steps_per_period
        assert_programs_agree(state["x"].numpy(), sim._x, n_steps, "displacement", scenario)
        sample = task.sample(state["x"], None)
        assert_observations_agree(task.observe(sample, previous).numpy(), obs)
        cost_rtol = EVALUATION_RTOL + 2 * drift("displacement", n_steps, scenario)
        np.testing.assert_allclose(task.cost(state["x"], a, previous_action).numpy(), -reward, rtol=cost_rtol)
        previous, previous_action = sample, a
    if task.actuator is not None:  # the delay and limits acted: the applied force is not the command
        assert not np.allclose(force.numpy(), (a * task.force_limits).numpy())
    if task.wake:
        for row, field in enumerate(WAKE_ROWS):
            assert_programs_agree(state["wake"][:, row].numpy(), sim._wake[:, row], n_steps, field, scenario)


@pytest.mark.cross_backend
@pytest.mark.parametrize("noise", [0.0, None])
def test_the_torch_task_draws_the_sensor_faults_as_the_env(noise):
    """With the env's generators, the torch task's samples are the env's: dropouts held, the
    biases and outliers added, the validity mask observed (noise-free, then with the task's noise).

    Torch's observation of the env's state is the env's float32 one, but for the previous sample:
    read back from the float32 observation (half an ulp of the samples' largest), it enters the
    rates divided by the period, scaled by the rates' inverse scale over the samples': that gain
    times the read-back error is added to the observation's tolerance."""
    vec = noise_free_vec("RiserSensorFaultsHard-v1", 3, None if noise is None else dict.fromkeys(NO_NOISE, noise))
    obs, _ = vec.reset(seed=2)
    task = apg.TorchTask(vec)
    sim = vec.unwrapped.task.sim
    assert task.observation_size == 18
    # the reset sample, as the env took it (no fault at a reset): read back from its observation
    previous = torch.as_tensor(obs[:, :6], dtype=torch.float64) / task.inverse_scales[:6]
    scales = task.inverse_scales.numpy()
    gain = float((scales[6:12] / (scales[:6] * vec.unwrapped.task.config.control_dt)).max())
    held = 0
    rng = np.random.default_rng(0)
    for _ in range(60):
        readback = 0.5 * FLOAT32_ULP * float(np.abs(obs[:, :6]).max())  # the previous sample's, from this obs
        action = rng.uniform(-0.3, 0.3, (3, 3)).astype(np.float32)
        obs, *_ = vec.step(action)
        sample = task.sample(torch_backend.state_of(sim)["x"], None, previous)
        assert_observations_agree(task.observe(sample, previous).numpy(), obs, readback=gain * readback)
        held += int((obs[:, 12:] == 0).sum())
        previous = torch.as_tensor(obs[:, :6], dtype=torch.float64) / task.inverse_scales[:6]  # float32 rounding
    assert held > 0  # dropouts happened and were held


def test_training_through_the_model_lowers_the_cost_and_evaluate_scores_it(tmp_path):
    kwargs = {"max_episode_steps": 100}  # 5 windows of 20 periods per episode
    policy, curve = apg.train(
        "RiserVessel3D-v1",
        iterations=30,
        batch=4,
        window=20,
        hidden=(16,),
        lr=1e-2,
        env_kwargs=kwargs,
        log=lambda line: None,
    )
    costs = np.array([c["window_cost_per_step"] for c in curve]).reshape(6, 5)  # episode x window
    assert costs[-1].sum() < 0.98 * costs[0].sum()  # the same windows of a later episode cost less (-4.6 %)
    out = tmp_path / "apg"
    out.mkdir()
    torch.save(policy.state_dict(), out / "apg.pt")
    (out / "apg.json").write_text(json.dumps({"hidden": [16]}))
    loaded = apg.APGPolicy.load(out)
    action, _ = loaded.predict(np.zeros(12, dtype=np.float32))
    assert action.shape == (3,) and np.all(np.abs(action) <= 1)
    evaluate.main(
        [
            "--policies",
            "zero",
            str(out),
            "--episodes",
            "2",
            "--no-plots",
            "--out",
            str(tmp_path / "eval"),
            "--env-kwargs",
            json.dumps(kwargs),
        ]
    )
    summary = json.loads((tmp_path / "eval" / "summary.json").read_text())["policies"]
    assert summary["apg"]["score"]["mean"] < summary["zero"]["score"]["mean"]


def _short_residual_training(env_id: str, base: str, rate_penalty: float = 1.0):
    """30 windows of 20 periods on 100-step episodes: the policy and its costs per episode batch."""
    policy, curve = apg.train(
        env_id,
        iterations=30,
        batch=4,
        window=20,
        hidden=(16,),
        lr=1e-2,
        env_kwargs={"max_episode_steps": 100},
        log=lambda line: None,
        residual_alpha=0.5,
        base=base,
        rate_penalty=rate_penalty,
    )
    return policy, np.array([c["window_cost_per_step"] for c in curve]).reshape(6, 5)


def test_the_residual_form_starts_at_the_adaptive_law_and_learns_a_correction(tmp_path):
    from agents.evaluation import run_episodes
    from agents.factory import POLICY_NAMES, make_vec_env

    kwargs = {"max_episode_steps": 100}
    untrained = apg.make_mlp((16,))  # zero head: the correction is 0
    venv = make_vec_env("RiserVessel3DRandom-v1", 2, kwargs)
    law = POLICY_NAMES["adaptive"].from_env(venv)
    residual = apg.APGPolicy(untrained, POLICY_NAMES["adaptive"].from_env(venv), alpha=0.5)
    scores = [
        run_episodes(p, make_vec_env("RiserVessel3DRandom-v1", 2, kwargs), 7)[0]["score"] for p in (law, residual)
    ]
    np.testing.assert_array_equal(scores[0], scores[1])  # bit for bit the law, across the law's own states
    policy, costs = _short_residual_training("RiserVessel3D-v1", "adaptive")
    assert costs[-1].sum() < 0.98 * costs[0].sum()
    out = tmp_path / "apg"
    out.mkdir()
    torch.save(policy.state_dict(), out / "apg.pt")
    (out / "apg.json").write_text(json.dumps({"hidden": [16], "residual_alpha": 0.5}))
    with pytest.raises(ValueError, match="residual policy"):
        apg.APGPolicy.load(out)
    assert apg.APGPolicy.load(out, venv).alpha == 0.5


@pytest.mark.cross_backend
@pytest.mark.parametrize("env_id", ["RiserVessel3D-v1", "RiserVessel3DRandom-v1"])
def test_the_torch_pd_law_is_the_pd_controller(env_id):
    """apg.pd_action (differentiated through in the residual on PD) equals PDController.predict
    (float32 actions, so to one float32 ulp of the limit 1), saturation included, and has a
    gradient in the observation."""
    from baselines.classical import PDController

    vec = gym.make_vec(env_id, num_envs=8)
    law = PDController.from_env(vec)
    obs = np.random.default_rng(0).normal(0.0, 2.0, (8, 12)).astype(np.float32)
    expected, _ = law.predict(obs)
    observation = torch.as_tensor(obs, dtype=torch.float64).requires_grad_()
    action = apg.pd_action(law, observation)
    assert np.abs(expected).max() == 1.0 and (np.abs(expected) < 1).any()  # both regimes seen
    np.testing.assert_allclose(action.detach().numpy(), expected, rtol=0, atol=FLOAT32_ULP)  # |action| <= 1
    action.sum().backward()
    assert observation.grad[:, [0, 1, 2, 6, 7, 8]].abs().sum() > 0 and observation.grad[:, 3:6].eq(0).all()


def test_the_residual_on_pd_learns_through_the_law_and_loads_with_its_base(tmp_path):
    from agents.factory import make_vec_env

    kwargs = {"max_episode_steps": 100}
    policy, costs = _short_residual_training("RiserVessel3DRandom-v1", "pd")
    assert np.isfinite(costs).all() and costs[-1].sum() < costs[0].sum()
    out = tmp_path / "apg"
    out.mkdir()
    torch.save(policy.state_dict(), out / "apg.pt")
    (out / "apg.json").write_text(json.dumps({"hidden": [16], "residual_alpha": 0.5, "base": "pd"}))
    loaded = apg.APGPolicy.load(out, make_vec_env("RiserVessel3DRandom-v1", 2, kwargs))
    assert type(loaded.base).__name__ == "PDController"
    with pytest.raises(ValueError, match="base must be one of"):
        apg.train("RiserVessel3D-v1", iterations=1, residual_alpha=0.5, base="nope")


def test_the_rate_penalty_trades_cost_for_less_chattering():
    """--rate-penalty multiplies w_du in the training loss only: the curve still reports the
    task's cost, and a heavy penalty gives a policy whose actions change less."""
    from agents.evaluation import run_episodes
    from agents.factory import POLICY_NAMES, make_vec_env

    vec = gym.make_vec("RiserVessel3D-v1", num_envs=2)
    vec.reset(seed=0)
    task = apg.TorchTask(vec)
    x = torch_backend.state_of(vec.unwrapped.task.sim)["x"]
    a, b = torch.full((2, 3), 0.3, dtype=torch.float64), torch.zeros((2, 3), dtype=torch.float64)
    rate = task.cost(x, a, b) - task.cost(x, a, None)
    np.testing.assert_allclose(task.cost(x, a, b, rate_penalty=10.0) - task.cost(x, a, None), 10 * rate)
    kwargs = {"max_episode_steps": 100}
    chattering = {}
    for penalty in (1.0, 1000.0):
        policy, costs = _short_residual_training("RiserVessel3D-v1", "adaptive", penalty)
        venv = make_vec_env("RiserVessel3D-v1", 2, kwargs)
        trained = apg.APGPolicy(policy, POLICY_NAMES["adaptive"].from_env(venv), alpha=0.5)
        chattering[penalty] = run_episodes(trained, venv, 7)[0]["chattering"].mean()
        assert np.isfinite(costs).all()
    assert chattering[1000.0] < 0.8 * chattering[1.0]
    with pytest.raises(ValueError, match="rate_penalty must be finite and >= 0"):
        apg.train("RiserVessel3D-v1", iterations=1, rate_penalty=-1.0)
    with pytest.raises(ValueError, match="observation_window must be 1"):
        apg.TorchTask(gym.make_vec("RiserVessel3D-v1", num_envs=1, observation_window=10))


def test_the_residual_form_refuses_a_task_whose_observation_carries_the_validity_mask():
    with pytest.raises(ValueError, match="12 healthy signals: RiserSensorFaultsHard-v1 observes 18"):
        apg.train("RiserSensorFaultsHard-v1", iterations=1, batch=1, window=2, residual_alpha=0.5, log=print)
