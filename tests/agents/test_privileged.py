"""Privileged critics (agents/privileged.py): the actor never reads the true state, the critic
does; terminal observations carry the ended episode's state; a run trains, resumes exactly and
evaluates on the sensors alone."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch
from stable_baselines3 import PPO, SAC

from agents.cli import train
from agents.factory import ALGORITHM_CLASSES, load_policy, make_vec_env
from agents.privileged import (
    PrivilegedActorCriticPolicy,
    PrivilegedSACPolicy,
    PrivilegedStateVecEnv,
    SensorsOnlyVecEnv,
    privileged_state,
)
from agents.run import RunConfig

#: The actuator task: its delay line is state no sensor sees; sensor faults: their biases.
TASKS = ("RiserActuatorHard-v1", "RiserSensorFaultsHard-v1")
#: Where the elapsed share of the time limit sits in :func:`privileged_state`: after the
#: displacement and velocity of the nodes (2 x 3 x 10) and the top slope and its rate (6).
TIME_ENTRY = 2 * 3 * 10 + 6


def _model(algo: str, env_id: str):
    venv = PrivilegedStateVecEnv(make_vec_env(env_id, 2, {"max_episode_steps": 20}))
    kwargs = {"policy_kwargs": {"sensor_dim": venv.sensor_dim}, "seed": 0, "device": "cpu"}
    if algo == "ppo":
        return PPO(PrivilegedActorCriticPolicy, venv, n_steps=16, batch_size=16, n_epochs=1, **kwargs), venv
    return SAC(PrivilegedSACPolicy, venv, learning_starts=8, batch_size=8, buffer_size=200, **kwargs), venv


def _actor_and_critic(model):
    """The actor's mean action and one critic value, as functions of an observation batch."""
    if isinstance(model, PPO):
        policy = model.policy
        return (lambda obs: policy.get_distribution(obs).distribution.mean), (lambda obs: policy.predict_values(obs))
    actor, critic = model.actor, model.critic

    def q_value(obs):
        return critic(obs, torch.zeros(len(obs), 3))[0]

    return (lambda obs: actor(obs, deterministic=True)), q_value


@pytest.mark.parametrize("env_id", TASKS)
@pytest.mark.parametrize("algo", ["ppo", "sac"])
def test_the_actor_never_reads_the_privileged_state_and_the_critic_does(algo, env_id):
    model, venv = _model(algo, env_id)
    model.learn(48)  # past the start: trained weights, not only their initialisation
    obs = venv.reset()
    assert obs.shape[1] > venv.sensor_dim and np.abs(obs[:, venv.sensor_dim :]).max() > 0
    actor, critic = _actor_and_critic(model)
    x = torch.as_tensor(obs).requires_grad_(True)
    actor(x).sum().backward()
    assert torch.all(x.grad[:, venv.sensor_dim :] == 0) and torch.any(x.grad[:, : venv.sensor_dim] != 0)
    x.grad = None
    critic(x).sum().backward()
    assert torch.any(x.grad[:, venv.sensor_dim :] != 0)
    blind = obs.copy()
    blind[:, venv.sensor_dim :] = np.nan  # what the evaluation env shows the actor
    np.testing.assert_array_equal(
        model.predict(obs, deterministic=True)[0], model.predict(blind, deterministic=True)[0]
    )


def test_terminal_observations_carry_the_ended_episodes_state():
    """At the time limit the terminal observation's state is the episode's end (the elapsed
    share 1), read before the reset; the next observation is the new episode's (share 0)."""
    venv = PrivilegedStateVecEnv(make_vec_env("RiserActuatorHard-v1", 2, {"max_episode_steps": 3}))
    obs = venv.reset()
    d = venv.sensor_dim
    assert obs[:, d + TIME_ENTRY].tolist() == [0.0, 0.0]
    actions = np.full((2, 3), 0.5, dtype=np.float32)
    for step in range(1, 4):
        obs, _, dones, infos = venv.step(actions)
        if step < 3:
            assert not dones.any()
            np.testing.assert_allclose(obs[:, d + TIME_ENTRY], step / 3, rtol=1e-6)
            delay_line = obs[:, d + TIME_ENTRY + 1 :]
    assert dones.all() and obs[:, d + TIME_ENTRY].tolist() == [0.0, 0.0]
    for e in range(2):
        terminal = infos[e]["terminal_observation"]
        assert terminal.shape == obs[e].shape and terminal[d + TIME_ENTRY] == 1.0
        assert np.abs(terminal[d + TIME_ENTRY + 1 :]).max() >= np.abs(delay_line[e]).max() > 0  # commands in flight
        assert np.all(obs[e, d + TIME_ENTRY + 1 :] == 0)  # a reset actuator holds none


def test_the_evaluation_env_shows_nan_in_place_of_the_state_and_the_size_matches():
    training = PrivilegedStateVecEnv(make_vec_env("RiserVIVHard-v1", 2))
    evaluation = make_vec_env("RiserVIVHard-v1", 2, privileged_critic=True)
    assert isinstance(evaluation, SensorsOnlyVecEnv)
    assert evaluation.observation_space == training.observation_space
    obs = evaluation.reset()
    assert np.isnan(obs[:, training.sensor_dim :]).all() and np.isfinite(obs[:, : training.sensor_dim]).all()
    assert privileged_state(training.venv.task).shape == (2, obs.shape[1] - training.sensor_dim)
    with pytest.raises(ValueError, match="privileged_state needs privileged_critic"):
        make_vec_env("RiserVIVHard-v1", 2, privileged_state=True)


def test_only_ppo_and_sac_take_a_privileged_critic():
    with pytest.raises(ValueError, match=r"--privileged-critic needs --algo one of \['ppo', 'sac'\], got td3"):
        RunConfig(algo="td3", residual=False, privileged_critic=True).check()


def _run(out, timesteps: int):
    train.main(
        [
            "--algo",
            "ppo",
            "--no-residual",
            "--env",
            "RiserActuatorHard-v1",
            "--privileged-critic",
            "--normalize",
            "--timesteps",
            str(timesteps),
            "--n-envs",
            "2",
            "--eval-freq",
            "128",
            "--eval-episodes",
            "1",
            "--checkpoint-freq",
            "128",
            "--out",
            str(out),
            "--no-progress",
            "--no-recipe",
            "--hp",
            "n_steps=64",
            "batch_size=64",
            "n_epochs=1",
            "--env-kwargs",
            json.dumps({"max_episode_steps": 100}),
        ]
    )


def test_a_privileged_run_resumes_exactly_and_evaluates_on_the_sensors_alone(tmp_path):
    whole, cut = tmp_path / "whole", tmp_path / "cut"
    _run(whole, 256)
    _run(cut, 128)
    config = json.loads((cut / "config.json").read_text())
    config["timesteps"] = 256
    (cut / "config.json").write_text(json.dumps(config))
    (cut / "final_model.zip").unlink()
    train.main(["--resume", str(cut), "--no-progress"])
    a, b = (ALGORITHM_CLASSES["ppo"].load(run / "final_model.zip", device="cpu") for run in (whole, cut))
    assert isinstance(a.policy, PrivilegedActorCriticPolicy)
    for (name, p), q in zip(a.policy.state_dict().items(), b.policy.state_dict().values(), strict=True):
        assert torch.equal(p, q), name
    # the test split's longer delay makes a longer state: the padding is the trained one's size
    for split in ("train", "test"):
        policy, venv = load_policy(str(whole), "RiserActuatorHard-v1", 2, {"split": split})
        assert isinstance(venv.venv, SensorsOnlyVecEnv) and venv.observation_space == a.observation_space
        obs = venv.reset()
        for _ in range(5):  # a policy that read the state would act NaN, which the task refuses
            actions, _ = policy.predict(obs, deterministic=True)
            assert np.isfinite(actions).all()
            obs = venv.step(actions)[0]
    test_task = make_vec_env("RiserActuatorHard-v1", 1, {"split": "test"}).task
    assert privileged_state(test_task).shape[1] > a.observation_space.shape[0] - a.policy.sensor_dim
