"""Residual RL never starts worse than its base (issue 33, item 4): the untrained residual (the
base law) is a candidate of model selection, so a run whose updates only harm is selected as its
base; critic warm-up trains the critic alone; a residual recipe run starts with low noise."""

from __future__ import annotations

import json

import numpy as np
import pytest

import train
from agents.callbacks import actor_parameters
from agents.evaluation import run_episodes
from agents.factory import POLICY_NAMES, algorithm_class, load_policy, make_vec_env
from agents.run import RESIDUAL_CRITIC_WARMUP_ROLLOUTS, RESIDUAL_LOG_STD_INIT, RunConfig
from riser_gym.protocol import VALIDATION_SEED

ENV = "RiserVessel3D-v1"
EPISODES = 2
#: A residual run built to harm: SB3's unit noise through the law and a large learning rate.
HARMFUL = ("--n-envs", "4", "--hp", "learning_rate=0.03", "n_steps=64", "batch_size=64", "n_epochs=4")


def _validation_scores(policy, venv) -> np.ndarray:
    metrics, _ = run_episodes(policy, venv, VALIDATION_SEED)
    return metrics["score"]


def test_a_harmful_residual_run_is_selected_as_its_base(tmp_path):
    out = tmp_path / "run"
    train.main(
        [
            *("--algo", "ppo", "--residual", "--env", ENV, "--no-recipe", *HARMFUL),
            # rollouts of 256 env steps: the evaluations at 384 and 768 follow one and three updates
            *("--timesteps", "768", "--eval-freq", "384", "--eval-episodes", str(EPISODES)),
            *("--out", str(out), "--no-progress"),
        ]
    )
    venv = make_vec_env(ENV, EPISODES)
    base = _validation_scores(POLICY_NAMES["adaptive"].from_env(venv), venv)
    history = json.loads((out / "evaluations.json").read_text())
    assert [h["timesteps"] for h in history] == [0, 384, 768]
    assert history[0]["score"] == pytest.approx(base.mean(), rel=1e-12)  # step 0 is the base law
    assert all(h["score"] > base.mean() for h in history[1:])  # every update harmed: selection is what is tested
    policy, venv = load_policy(str(out), ENV, EPISODES)
    np.testing.assert_array_equal(_validation_scores(policy, venv), base)  # the selected model is the base


def test_critic_warmup_trains_the_critic_alone(tmp_path):
    out = tmp_path / "run"
    train.main(
        [
            *("--algo", "ppo", "--residual", "--env", ENV, "--no-recipe", *HARMFUL),
            *("--timesteps", "512", "--critic-warmup", "512", "--eval-freq", "512", "--eval-episodes", "1"),
            *("--out", str(out), "--no-progress"),
        ]
    )
    config = RunConfig.load(out)
    from agents.engine import build

    _, start = build(config)  # the same seed: the same initial parameters
    final = algorithm_class("ppo").load(out / "final_model.zip", device="cpu")
    for before, after in zip(actor_parameters(start), actor_parameters(final), strict=True):
        np.testing.assert_array_equal(before.detach().numpy(), after.detach().numpy())
    value_before = start.policy.value_net.weight.detach().numpy()
    assert not np.array_equal(value_before, final.policy.value_net.weight.detach().numpy())


def test_a_residual_recipe_run_starts_safe_and_older_runs_keep_their_settings():
    config = RunConfig.from_settings({"algo": "ppo", "env": "RiserActuatorHard-v1", "residual": True})
    assert config.hyperparameters["log_std_init"] == RESIDUAL_LOG_STD_INIT
    rollout = config.n_envs * config.hyperparameters["n_steps"]
    assert (config.critic_warmup, config.evaluate_start, config.zero_init) == (
        RESIDUAL_CRITIC_WARMUP_ROLLOUTS * rollout,
        True,
        True,
    )
    given = RunConfig.from_settings(
        {"algo": "ppo", "env": ENV, "residual": True, "critic_warmup": 0, "evaluate_start": False},
        hp=["log_std_init=-3"],
    )
    assert (given.hyperparameters["log_std_init"], given.critic_warmup, given.evaluate_start) == (-3.0, 0, False)
    scratch = RunConfig.from_settings({"algo": "ppo", "env": ENV, "residual": False})
    assert (scratch.critic_warmup, scratch.evaluate_start) == (0, False)
    base_task = RunConfig.from_settings({"algo": "ppo", "env": ENV, "residual": True})  # its recipe as searched
    assert base_task.hyperparameters["log_std_init"] == -3.0
    assert (base_task.critic_warmup, base_task.evaluate_start) == (0, True)
    old = RunConfig().to_dict()
    del old["critic_warmup"], old["evaluate_start"]
    assert (RunConfig.from_dict(old).critic_warmup, RunConfig.from_dict(old).evaluate_start) == (0, False)
    with pytest.raises(ValueError, match="--critic-warmup needs an on-policy algorithm"):
        RunConfig.from_settings({"algo": "sac", "env": ENV, "residual": True, "critic_warmup": 10}).check()
