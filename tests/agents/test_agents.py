"""Agents: the residual wrapper, train.py (save, reload, resume), evaluate.py, CLI errors."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest

from agents.checkpoints import find_checkpoints
from agents.cli import evaluate, train
from agents.factory import ALGORITHM_CLASSES, POLICY_NAMES, algorithm_class, make_vec_env
from agents.residual import ResidualVecEnv

ENV = "RiserVessel3D-v1"
SHORT = {"max_episode_steps": 30}  # short episodes: the rollouts below cross autoresets


def _rollout(venv, act, steps: int):
    obs = venv.reset()
    observations, rewards, dones_log = [obs], [], []
    episode_start = np.ones(venv.num_envs, dtype=bool)
    for _ in range(steps):
        actions = act(obs, episode_start)
        obs, rewards_k, dones, _ = venv.step(actions)
        observations.append(obs)
        rewards.append(rewards_k)
        dones_log.append(dones)
        episode_start = dones
    return np.array(observations), np.array(rewards), np.array(dones_log)


@pytest.mark.parametrize("alpha, base", [(0.0, "adaptive"), (0.3, "adaptive"), (0.3, "pd"), (0.3, "lqg")])
def test_residual_with_zero_correction_reproduces_the_base_law(alpha, base):
    from agents.factory import POLICY_NAMES

    n, steps = 3, 75
    plain = make_vec_env(ENV, n, SHORT)
    plain.seed(7)
    law = POLICY_NAMES[base].from_env(plain)
    obs_a, rew_a, done_a = _rollout(plain, lambda o, s: law.predict(o, episode_start=s)[0], steps)

    wrapped = make_vec_env(ENV, n, SHORT, residual=True, alpha=alpha, base=base)
    wrapped.seed(7)
    # alpha = 0 with a random policy, or any alpha with a zero policy: both are the base law
    rng = np.random.default_rng(0)
    policy = (lambda o, s: rng.uniform(-1, 1, (n, 3))) if alpha == 0.0 else (lambda o, s: np.zeros((n, 3)))
    obs_r, rew_r, done_r = _rollout(wrapped, policy, steps)

    assert done_a.sum() >= n * 2  # the rollout crossed autoresets
    np.testing.assert_array_equal(done_r, done_a)
    np.testing.assert_array_equal(obs_r[..., :12], obs_a)
    np.testing.assert_array_equal(rew_r, rew_a)
    assert np.abs(obs_r[..., 12:]).max() > 1e-3  # the base action is observed, and not trivially zero


@pytest.mark.parametrize("smoothing, base", [(0.0, "adaptive"), (0.5, "pd")])
def test_gymnasium_residual_wrapper_equals_the_sb3_one_bit_for_bit(smoothing, base):
    """The registered residual ids (single Gymnasium envs) step exactly as ResidualVecEnv does on
    SB3's DummyVecEnv of the plain task, across time-limit ends and resets."""
    from stable_baselines3.common.vec_env import DummyVecEnv

    import riser_gym

    n, steps = 2, 70
    ids = {"RiserVessel3D-v1": "RiserVessel3DResidual-v1", "RiserVessel3DRandom-v1": "RiserVessel3DRandomResidual-v1"}
    assert set(ids.values()) == set(riser_gym.RESIDUAL_ENV_IDS)
    for plain_id, residual_id in ids.items():
        kwargs = dict(SHORT, alpha=0.3, base=base, smoothing=smoothing)
        singles = [gym.make(residual_id, **kwargs) for _ in range(n)]
        dummy = DummyVecEnv([lambda plain_id=plain_id: gym.make(plain_id, **SHORT) for _ in range(n)])
        sb3 = ResidualVecEnv(dummy, alpha=0.3, smoothing=smoothing, base=POLICY_NAMES[base].from_env(dummy))
        sb3.seed(5)
        obs_v = sb3.reset()
        obs_s = np.stack([env.reset(seed=5 + i)[0] for i, env in enumerate(singles)])
        np.testing.assert_array_equal(obs_s, obs_v)
        rng = np.random.default_rng(1)
        ends = 0
        for _ in range(steps):
            actions = rng.uniform(-1, 1, (n, 3)).astype(np.float32)
            obs_v, rewards_v, dones_v, infos_v = sb3.step(actions)
            for i, env in enumerate(singles):
                obs, reward, terminated, truncated, info = env.step(actions[i])
                assert np.float32(reward) == rewards_v[i]
                np.testing.assert_array_equal(info["base_action"], infos_v[i]["base_action"])
                if terminated or truncated:
                    ends += 1
                    np.testing.assert_array_equal(obs, infos_v[i]["terminal_observation"])
                    obs, _ = env.reset()
                np.testing.assert_array_equal(obs, obs_v[i])
        assert ends >= 2 * n


@pytest.mark.filterwarnings("ignore:.*different from the unwrapped version")  # it is a wrapper, on purpose
def test_the_residual_env_passes_gymnasiums_checks_and_refuses_bad_kwargs():
    from gymnasium.utils.env_checker import check_env

    from baselines.residual import make_residual_env

    check_env(make_residual_env(alpha=0.2, base="lqg", smoothing=0.5), skip_render_check=True)
    for kwargs, message in (
        ({"alpha": 2.0}, "alpha must be"),
        ({"base": "nosuch"}, "base must be one of"),
        ({"smoothing": 1.0}, "smoothing must be"),
    ):
        with pytest.raises(ValueError, match=message):
            gym.make("RiserVessel3DResidual-v1", **kwargs)


def test_train_offers_every_baseline_as_a_residual_base():
    from agents.cli import train
    from agents.factory import POLICY_NAMES

    assert sorted(train.BASE_NAMES) == sorted(POLICY_NAMES)


@pytest.mark.parametrize("algo", ["ppo", "ppo_lstm", "sac", "td3"])
def test_untrained_residual_agent_starts_exactly_at_the_adaptive_law(algo):
    """The zero-initialised action head makes the untrained agent's deterministic residual 0."""
    from agents.config import default_hyperparameters
    from agents.factory import make_model

    venv = make_vec_env(ENV, 2, SHORT, residual=True, alpha=0.5)
    model = make_model(algo, venv, default_hyperparameters(algo, ENV), seed=0, tensorboard_log=None, zero_init=True)
    obs = venv.reset()
    for _ in range(5):
        actions, _ = model.predict(obs, deterministic=True)
        np.testing.assert_array_equal(actions, np.zeros((2, 3), dtype=np.float32))
        obs, _, _, _ = venv.step(actions)
    random_head = make_model(algo, venv, default_hyperparameters(algo, ENV), seed=0, tensorboard_log=None)
    assert np.abs(random_head.predict(obs, deterministic=True)[0]).max() > 1e-4  # the check can fail


def test_training_is_single_threaded_with_foreach_adam_even_after_a_parallel_sized_batch():
    """make_model holds torch and numba to one thread (agents.threads.single_threaded_learner): a
    batch of the simulator's parallel size must not set torch back to one thread per core."""
    import numba
    import torch

    from agents.config import default_hyperparameters
    from agents.factory import make_model
    from riser_gym.simulator import PARALLEL_THRESHOLD

    torch.get_num_threads()  # torch's thread pool already started, as in a process that used torch
    venv = make_vec_env(ENV, PARALLEL_THRESHOLD, SHORT)
    model = make_model("sac", venv, default_hyperparameters("sac", ENV), seed=0, tensorboard_log=None)
    venv.reset()
    venv.step(np.zeros((PARALLEL_THRESHOLD, 3), dtype=np.float32))
    model.learn(total_timesteps=2 * PARALLEL_THRESHOLD)
    assert torch.get_num_threads() == 1 and numba.get_num_threads() == 1
    for optimizer in (model.actor.optimizer, model.critic.optimizer):
        assert all(group["foreach"] for group in optimizer.param_groups)


def test_residual_correction_changes_the_force_by_alpha_limits():
    wrapped = ResidualVecEnv(make_vec_env(ENV, 2, SHORT), alpha=0.25)
    obs = wrapped.reset()
    base = obs[:, 12:].astype(np.float64)
    correction = np.array([[0.4, -0.2, 0.1], [-1.0, 1.0, 0.0]])
    _, _, _, infos = wrapped.step(correction)
    limits = np.asarray(wrapped.get_attr("config")[0].force_limits)
    for i in range(2):
        expected = np.clip(base[i] + 0.25 * correction[i], -1, 1) * limits
        np.testing.assert_allclose(infos[i]["force"], expected, rtol=1e-6)
    with pytest.raises(ValueError, match="alpha"):
        ResidualVecEnv(make_vec_env(ENV, 1), alpha=1.5)
    with pytest.raises(ValueError, match="base must be one of"):
        make_vec_env(ENV, 1, residual=True, base="mpc")
    with pytest.raises(ValueError, match="finite"):
        wrapped.step(np.full((2, 3), np.nan))


def test_residual_smoothing_low_passes_the_correction_and_resets():
    beta, alpha = 0.75, 0.5
    wrapped = ResidualVecEnv(make_vec_env(ENV, 2, {"max_episode_steps": 3}), alpha=alpha, smoothing=beta)
    plain = ResidualVecEnv(make_vec_env(ENV, 2, {"max_episode_steps": 3}), alpha=alpha)
    obs, reference_obs = wrapped.reset(), plain.reset()
    assert obs.shape == (2, 18) and reference_obs.shape == (2, 15)
    limits = np.asarray(wrapped.get_attr("config")[0].force_limits)
    correction = np.zeros(3)
    resets = 0
    for _ in range(5):  # crosses the autoreset after step 3
        base = obs[0, 12:15].astype(np.float64)
        np.testing.assert_array_equal(obs[0, 15:], correction.astype(np.float32))
        correction = beta * correction + (1 - beta) * np.ones(3)
        obs, _, dones, infos = wrapped.step(np.ones((2, 3)))
        np.testing.assert_allclose(infos[0]["force"], np.clip(base + alpha * correction, -1, 1) * limits, rtol=1e-6)
        if dones[0]:
            np.testing.assert_array_equal(infos[0]["terminal_observation"][15:], correction.astype(np.float32))
            correction = np.zeros(3)
            resets += 1
    assert resets == 1
    with pytest.raises(ValueError, match="smoothing"):
        ResidualVecEnv(make_vec_env(ENV, 1), smoothing=1.0)


def _train(tmp_path, algo: str, *extra: str):
    hp = {
        "ppo": ["n_steps=64", "batch_size=64", "n_epochs=2"],
        "ppo_lstm": ["n_steps=64", "batch_size=64", "n_epochs=2", "lstm_hidden_size=16"],
        "sac": ["learning_starts=64", "batch_size=64"],
        "td3": ["learning_starts=64", "batch_size=64"],
    }[algo]
    out = tmp_path / algo
    args = [
        "--algo",
        algo,
        "--timesteps",
        "256",
        "--n-envs",
        "2",
        "--out",
        str(out),
        "--eval-freq",
        "128",
        "--eval-episodes",
        "2",
        "--checkpoint-freq",
        "128",
        "--no-progress",
        "--env-kwargs",
        json.dumps(SHORT),
        "--hp",
        *hp,
        *extra,
    ]
    train.main(args)
    return out


@pytest.mark.parametrize("algo", ["ppo", "ppo_lstm", "sac", "td3"])
def test_training_saves_and_reloads(tmp_path, algo):
    out = _train(tmp_path, algo)
    config = json.loads((out / "config.json").read_text())
    assert config["algo"] == algo and config["versions"]["riser_gym"]
    assert (out / "final_model.zip").is_file() and (out / "best_model.zip").is_file()
    assert [c.steps for c in find_checkpoints(out / "checkpoints")] == [128]  # at the start of each rollout
    assert list((out / "tb").iterdir())  # TensorBoard events
    evaluations = json.loads((out / "evaluations.json").read_text())
    steps = [e["timesteps"] for e in evaluations]
    assert steps[0] == 0 and steps[1] >= 128  # the untrained residual (its base law), then the grid
    model = algorithm_class(algo).load(out / "final_model.zip", device="cpu")
    assert model.num_timesteps >= 256
    from agents.factory import load_policy

    policy, venv = load_policy(str(out / "final_model.zip"), ENV, 2, SHORT)  # the run's own stack (its recipe's)
    actions, _ = policy.predict(venv.reset(), deterministic=True)
    assert actions.shape == (2, 3) and np.all(np.abs(actions) <= 1)


@pytest.mark.parametrize(("algo", "extra", "size"), [("ppo", [], 3 * 15), ("sac", ["--previous-action"], 3 * 18)])
def test_history_with_normalisation_trains_and_evaluates(tmp_path, algo, extra, size):
    """A stack of observations under VecNormalize: off-policy agents store the normaliser's
    original observation, which must be the stacked one (the stack sits below the normaliser;
    it sat above it once, and SAC failed on its first transition). With the previous action
    observed too, evaluate.py rebuilds the same stack."""
    out = _train(tmp_path, algo, "--history", "3", "--normalize", "--normalize-reward", *extra)
    model = ALGORITHM_CLASSES[algo].load(out / "final_model.zip", device="cpu")
    assert model.observation_space.shape == (size,)  # residual: [obs, base action(, previous action)] x 3
    evaluate.main(["--env", ENV, "--policies", str(out), "--episodes", "2", "--out", str(tmp_path / "eval")])
    summary = json.loads((tmp_path / "eval" / "summary.json").read_text())
    assert np.isfinite(summary["policies"][out.name]["score"]["mean"])


def test_previous_action_is_observed_and_cleared_at_each_episode_start():
    """[obs, the agent's previous action]: zero after a reset and after an episode ends (also in
    the terminal observation, which holds the action that ended it); the task steps as without."""
    kwargs = {"max_episode_steps": 3}
    venv = make_vec_env(ENV, 2, kwargs, previous_action=True)
    plain = make_vec_env(ENV, 2, kwargs)
    venv.seed(4)
    plain.seed(4)
    obs, obs_plain = venv.reset(), plain.reset()
    assert obs.shape == (2, 15) and venv.observation_space.shape == (15,)
    np.testing.assert_array_equal(obs[:, :12], obs_plain)
    np.testing.assert_array_equal(obs[:, 12:], 0.0)
    rng = np.random.default_rng(0)
    for step in range(1, 7):
        action = rng.uniform(-1.5, 1.5, (2, 3)).astype(np.float32)  # beyond the bounds: the env clips
        obs, reward, dones, infos = venv.step(action)
        obs_plain, reward_plain, _, infos_plain = plain.step(action)
        np.testing.assert_array_equal(obs[:, :12], obs_plain)
        np.testing.assert_array_equal(reward, reward_plain)
        if step % 3:
            assert not dones.any()
            np.testing.assert_array_equal(obs[:, 12:], np.clip(action, -1, 1))
        else:
            assert dones.all()
            np.testing.assert_array_equal(obs[:, 12:], 0.0)
            for e in range(2):
                terminal = infos[e]["terminal_observation"]
                np.testing.assert_array_equal(terminal[:12], infos_plain[e]["terminal_observation"])
                np.testing.assert_array_equal(terminal[12:], np.clip(action[e], -1, 1))


def test_resume_continues_the_step_count(tmp_path):
    out = _train(tmp_path, "sac")
    # the same run, as if it had been asked for 512 steps and interrupted after 256
    config = json.loads((out / "config.json").read_text())
    config["timesteps"] = 512
    (out / "config.json").write_text(json.dumps(config))
    (out / "final_model.zip").unlink()
    train.main(["--resume", str(out), "--no-progress"])
    model = ALGORITHM_CLASSES["sac"].load(out / "final_model.zip", device="cpu")
    assert model.num_timesteps == 512
    assert [c.steps for c in find_checkpoints(out / "checkpoints")] == [384, 256]  # the newest two are kept


def test_reward_normalisation_trains_on_scaled_rewards_and_evaluates_on_raw_ones(tmp_path):
    from stable_baselines3.common.vec_env import VecNormalize

    training = make_vec_env(ENV, 2, SHORT, normalize_reward=True, gamma=0.999)
    assert isinstance(training, VecNormalize) and training.norm_reward and not training.norm_obs
    assert training.gamma == 0.999
    training.reset()
    for _ in range(20):
        _, scaled, _, _ = training.step(np.zeros((2, 3), dtype=np.float32))
    raw = training.get_original_reward()
    assert not np.allclose(scaled, raw)  # the agent learns from the scaled reward
    stats = tmp_path / "stats.pkl"
    training.save(stats)
    evaluation = make_vec_env(ENV, 2, SHORT, normalize=False, normalize_reward=False)
    plain = make_vec_env(ENV, 2, SHORT)
    loaded = VecNormalize.load(str(stats), make_vec_env(ENV, 2, SHORT))
    assert loaded.norm_reward  # the saved file has it on ...
    reloaded = make_vec_env(ENV, 2, SHORT, normalize=True, normalize_stats=stats)
    assert not reloaded.norm_reward  # ... an evaluation env never does
    for venv in (evaluation, plain, reloaded):
        venv.seed(3)
        venv.reset()
    for _ in range(5):
        action = np.full((2, 3), 0.1, dtype=np.float32)
        rewards = [venv.step(action)[1] for venv in (evaluation, plain, reloaded)]
        np.testing.assert_array_equal(rewards[0], rewards[1])
        np.testing.assert_array_equal(rewards[2], rewards[1])


def test_the_rate_penalty_charges_the_rate_cost_in_training_only(tmp_path):
    """--rate-penalty k: the training reward is the task's minus (k - 1) times its rate cost
    (VecMonitor, below the penalty, keeps the score); the run records k and its periodic
    evaluation scores the task itself (the same number evaluate.py gives the same model)."""
    from agents.factory import RatePenaltyVecEnv

    shaped = make_vec_env(ENV, 2, SHORT, action_repeat=2, rate_penalty=10.0, monitor=True)
    plain = make_vec_env(ENV, 2, SHORT, action_repeat=2)
    assert isinstance(shaped, RatePenaltyVecEnv)
    for venv in (shaped, plain):
        venv.seed(3)
        venv.reset()
    rng = np.random.default_rng(1)
    charged = 0.0
    for _ in range(8):
        action = rng.uniform(-0.3, 0.3, (2, 3)).astype(np.float32)
        _, reward, _, infos = shaped.step(action)
        _, reward_plain, _, _ = plain.step(action)
        rate = np.array([info["rate_cost"] for info in infos])
        np.testing.assert_allclose(reward, reward_plain - 9.0 * rate, rtol=1e-6)
        charged += rate.sum()
    assert charged > 0
    with pytest.raises(ValueError, match="rate_penalty must be a finite number >= 0"):
        RatePenaltyVecEnv(plain, -1.0)
    out = _train(tmp_path, "ppo", "--rate-penalty", "50")
    config = json.loads((out / "config.json").read_text())
    assert config["rate_penalty"] == 50.0
    last = json.loads((out / "evaluations.json").read_text())[-1]
    evaluate.main(
        [
            "--policies",
            str(out / "final_model.zip"),
            "--episodes",
            "2",
            "--seed",
            str(config["eval_seed"]),
            "--env-kwargs",
            json.dumps(SHORT),
            "--no-plots",
            "--out",
            str(tmp_path / "eval"),
        ]
    )
    summary = json.loads((tmp_path / "eval" / "summary.json").read_text())["policies"]
    assert summary["ppo/final_model"]["score"]["mean"] == pytest.approx(last["score"], rel=1e-9)


def test_a_ramped_agent_is_evaluated_ramped(tmp_path):
    """--action-ramp: recorded in config.json; the periodic evaluation and evaluate.py act the
    ramp on the 0.1 s task alike (the same score), and differently from holding the action."""
    out = _train(tmp_path, "ppo", "--no-residual", "--action-repeat", "4", "--action-ramp")
    config = json.loads((out / "config.json").read_text())
    assert config["action_ramp"] and config["action_repeat"] == 4
    last = json.loads((out / "evaluations.json").read_text())[-1]
    common = ["--episodes", "2", "--seed", str(config["eval_seed"]), "--env-kwargs", json.dumps(SHORT), "--no-plots"]
    evaluate.main(["--policies", str(out / "final_model.zip"), *common, "--out", str(tmp_path / "eval")])
    summary = json.loads((tmp_path / "eval" / "summary.json").read_text())["policies"]
    assert summary["ppo/final_model"]["score"]["mean"] == pytest.approx(last["score"], rel=1e-6)
    config["action_ramp"] = False  # the same model, held instead
    (out / "config.json").write_text(json.dumps(config))
    evaluate.main(["--policies", str(out / "final_model.zip"), *common, "--out", str(tmp_path / "held")])
    held = json.loads((tmp_path / "held" / "summary.json").read_text())["policies"]
    assert held["ppo/final_model"]["score"]["mean"] != pytest.approx(last["score"], rel=1e-6)


def test_a_scaled_agent_is_evaluated_scaled(tmp_path):
    """--action-scale: recorded in config.json; evaluate.py rebuilds the scale (the periodic
    evaluation's score), every force stays within the scale of the limits, and the same model
    unscaled scores differently."""
    from agents.factory import load_policy

    out = _train(tmp_path, "ppo", "--no-residual", "--action-scale", "0.25")
    config = json.loads((out / "config.json").read_text())
    assert config["action_scale"] == 0.25
    last = json.loads((out / "evaluations.json").read_text())[-1]
    common = ["--episodes", "2", "--seed", str(config["eval_seed"]), "--env-kwargs", json.dumps(SHORT), "--no-plots"]
    evaluate.main(["--policies", str(out / "final_model.zip"), *common, "--out", str(tmp_path / "eval")])
    summary = json.loads((tmp_path / "eval" / "summary.json").read_text())["policies"]
    assert summary["ppo/final_model"]["score"]["mean"] == pytest.approx(last["score"], rel=1e-6)
    policy, venv = load_policy(str(out / "final_model.zip"), "RiserVessel3D-v1", 2, SHORT)
    obs, forces = venv.reset(), []
    for _ in range(SHORT["max_episode_steps"]):
        obs, _, _, infos = venv.step(policy.predict(obs, deterministic=True)[0])
        forces += [info["force"] / np.array([1e7, 1e7, 2e6]) for info in infos]
    peak = np.abs(forces).max()
    assert 0.0 < peak <= 0.25 + 1e-9
    config["action_scale"] = 1.0  # the same model, unscaled
    (out / "config.json").write_text(json.dumps(config))
    evaluate.main(["--policies", str(out / "final_model.zip"), *common, "--out", str(tmp_path / "unscaled")])
    unscaled = json.loads((tmp_path / "unscaled" / "summary.json").read_text())["policies"]
    assert unscaled["ppo/final_model"]["score"]["mean"] != pytest.approx(last["score"], rel=1e-6)


def test_a_recurrent_agent_keeps_its_memory_across_the_evaluation(tmp_path):
    """--algo ppo_lstm (sb3-contrib's RecurrentPPO) with 1 s ramped decisions: evaluate.py scores
    it as the periodic evaluation did (its LSTM state carried from step to step), and scoring it
    with its memory wiped at every decision gives another score (so the memory matters)."""
    out = _train(tmp_path, "ppo_lstm", "--no-residual", "--action-repeat", "4", "--action-ramp")
    config = json.loads((out / "config.json").read_text())
    last = json.loads((out / "evaluations.json").read_text())[-1]
    common = ["--episodes", "2", "--seed", str(config["eval_seed"]), "--env-kwargs", json.dumps(SHORT), "--no-plots"]
    evaluate.main(["--policies", str(out / "final_model.zip"), *common, "--out", str(tmp_path / "eval")])
    summary = json.loads((tmp_path / "eval" / "summary.json").read_text())["policies"]
    assert summary["ppo_lstm/final_model"]["score"]["mean"] == pytest.approx(last["score"], rel=1e-6)
    from agents.evaluation import run_episodes
    from agents.factory import load_policy

    policy, venv = load_policy(str(out / "final_model.zip"), ENV, 2, SHORT)
    model = policy.model

    class Forgetful:  # the same model, its memory reset at every call
        def predict(self, obs, state=None, episode_start=None, deterministic=True):
            return model.predict(obs, None, np.ones(len(obs), dtype=bool), deterministic)

    policy.model = Forgetful()
    metrics, _ = run_episodes(policy, venv, config["eval_seed"])
    assert np.mean(metrics["score"]) != pytest.approx(last["score"], rel=1e-6)


def test_evaluate_scores_baselines_and_a_saved_model(tmp_path):
    run = _train(tmp_path, "ppo")
    out = tmp_path / "eval"
    evaluate.main(
        [
            "--policies",
            "zero",
            "pd",
            "sgn",
            str(run),
            "--episodes",
            "2",
            "--seed",
            "1000",
            "--out",
            str(out),
            "--env-kwargs",
            json.dumps(SHORT),
        ]
    )
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary["policies"]) == {"zero", "pd", "sgn", "adaptive", run.name}
    assert summary["policies"]["adaptive"]["relative_score"]["mean"] == 0.0
    for entry in summary["policies"].values():
        assert np.isfinite(entry["score"]["mean"]) and entry["score"]["mean"] > 0
        assert entry["length"]["mean"] == SHORT["max_episode_steps"]
    assert summary["policies"]["zero"]["control_energy"]["mean"] == 0.0
    assert summary["policies"]["sgn"]["chattering"]["mean"] > summary["policies"]["adaptive"]["chattering"]["mean"]
    rows = (out / "episodes.csv").read_text().strip().splitlines()
    assert len(rows) == 1 + 5 * 2
    assert (out / "scores.png").stat().st_size > 0 and (out / "traces.png").stat().st_size > 0


def test_evaluate_takes_policies_positionally_as_after_policies():
    assert evaluate.parse_args([]).policies == list(evaluate.DEFAULT_POLICIES)
    assert evaluate.parse_args(["runs/x/model.zip"]).policies == ["runs/x/model.zip"]
    assert evaluate.parse_args(["runs/x", "--policies", "zero", "runs/x"]).policies == ["runs/x", "zero"]
    assert evaluate.parse_args(["--episodes", "3", "lqg", "pd"]).policies == ["lqg", "pd"]


def test_evaluate_takes_a_model_zip_with_its_run_beside_it(tmp_path, capsys):
    run = _train(tmp_path, "ppo", "--normalize")
    out = tmp_path / "eval"
    common = ["--episodes", "2", "--seed", "1000", "--env-kwargs", json.dumps(SHORT), "--no-plots"]
    evaluate.main(
        ["--policies", str(run / "final_model.zip"), str(run / "best_model.zip"), str(run), *common, "--out", str(out)]
    )
    summary = json.loads((out / "summary.json").read_text())["policies"]
    assert set(summary) == {f"{run.name}/final_model", f"{run.name}/best_model", run.name, "adaptive"}
    assert summary[f"{run.name}/best_model"]["score"] == summary[run.name]["score"]  # a run directory: its best
    assert np.isfinite(summary[f"{run.name}/final_model"]["score"]["mean"])
    (run / "vecnormalize.pkl").unlink()
    loose = tmp_path / "loose"
    loose.mkdir()
    (loose / "model.zip").write_bytes((run / "final_model.zip").read_bytes())
    for policy, message in (
        (run / "final_model.zip", "its statistics vecnormalize.pkl must be beside it"),
        (loose / "model.zip", "needs the config.json of its run beside it"),
        (tmp_path / "nosuch.zip", "no model zip"),
    ):
        with pytest.raises(SystemExit):
            evaluate.main(["--policies", str(policy), *common, "--out", str(tmp_path / "eval2")])
        assert message in capsys.readouterr().err
    assert not (tmp_path / "eval2").exists()


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--algo", "dqn"], "invalid choice"),
        (["--env", "CartPole-v1"], "env must be a riser task id"),
        (["--timesteps", "0"], "--timesteps"),
        (["--hp", "learning_rat=1"], "--hp expects key=value"),
        (["--hp", "batch_size=big"], "expects a int"),
        (["--alpha", "2"], "--alpha"),
        (["--env-kwargs", "[1]"], "JSON object"),
        (["--env-kwargs", "notjson"], "--env-kwargs must be a JSON object, got 'notjson'"),
        (["--action-repeat", "5"], "--action-repeat needs --no-residual"),
        (["--resume", "/nonexistent"], "not a training run directory"),
    ],
)
def test_bad_train_flags_fail_fast(argv, message, capsys, tmp_path):
    with pytest.raises(SystemExit) as exit_info:
        train.main([*argv, "--out", str(tmp_path / "never")])
    assert exit_info.value.code == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "never").exists()  # no work started


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--policies", "nosuch"], "policy 'nosuch'"),
        (["--env", "Nope-v0"], "env must be a riser task id"),
        (["--episodes", "0"], "--episodes must be in [1, 10000]"),
        (["--env-kwargs", "notjson"], "--env-kwargs must be a JSON object, got 'notjson'"),
        (["nosuch"], "policy 'nosuch'"),
    ],
)
def test_bad_evaluate_flags_fail_fast(argv, message, capsys, tmp_path):
    with pytest.raises(SystemExit) as exit_info:
        evaluate.main([*argv, "--out", str(tmp_path / "never")])
    assert exit_info.value.code == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "never").exists()


class _Push:
    """Full thrust on every axis, plus a little of the observation: crashes within a few steps."""

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        observation = np.asarray(observation)
        return np.clip(1.0 + 0.01 * observation[:, :3], -1, 1).astype(np.float32), state


@pytest.mark.parametrize("crash", [False, True])
def test_action_repeat_trains_on_the_same_score_that_evaluation_reads(crash):
    """k periods per agent step in training = the 0.1 s task under a policy that holds its action."""
    from agents.factory import ActionRepeatPolicy
    from baselines.classical import PDController
    from riser_gym.envs.sb3 import make_sb3_vec_env

    k, n = 5, 3
    kwargs = {"max_episode_steps": 60, **({"displacement_limit": 10.6} if crash else {})}
    repeated = make_sb3_vec_env(ENV, num_envs=n, action_repeat=k, **kwargs)
    plain = make_sb3_vec_env(ENV, num_envs=n, **kwargs)
    if crash:
        law_r, law_p = _Push(), _Push()
    else:
        law_r, law_p = PDController.from_env(repeated, kp=1e6, kd=0.0), PDController.from_env(plain, kp=1e6, kd=0.0)
    held = ActionRepeatPolicy(law_p, k)
    obs_r, obs_p = repeated.reset(), plain.reset()
    start = np.ones(n, dtype=bool)
    total_r, total_p = np.zeros(n), np.zeros(n)
    done_r, done_p = np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
    for _ in range(400):
        if not (done_p.all() and done_r.all()):
            action_p, _ = held.predict(obs_p, episode_start=start)
            obs_p, reward, dones, _ = plain.step(action_p)
            total_p += np.where(done_p, 0.0, reward)
            done_p |= dones
            start = dones
    start = np.ones(n, dtype=bool)
    for _ in range(400 // k):
        action_r, _ = law_r.predict(obs_r, episode_start=start)
        obs_r, reward, dones, infos = repeated.step(action_r)
        total_r += np.where(done_r, 0.0, reward)
        done_r |= dones
        start = dones
        if done_r.all():
            break
    assert done_r.all() and done_p.all()
    assert any(info["termination_code"] for info in infos) == crash  # at step 13: within a repeat
    np.testing.assert_allclose(total_r, total_p, rtol=1e-5)  # float32 rewards, summed differently
    with pytest.raises(ValueError, match="action_repeat"):
        make_sb3_vec_env(ENV, num_envs=1, action_repeat=0)


def test_force_starts_over_without_the_old_runs_files(tmp_path, capsys):
    out = _train(tmp_path, "ppo")
    keep = out / "notes.txt"
    keep.write_text("not a run file")
    old = sorted(p.name for p in (out / "checkpoints").iterdir())
    (out / "checkpoints" / "step_000000099999").mkdir()
    before = sorted(str(p) for p in out.rglob("*"))
    # a shorter run with --force: nothing of the old run may survive into the new one
    argv = [
        "--algo",
        "ppo",
        "--timesteps",
        "128",
        "--n-envs",
        "2",
        "--out",
        str(out),
        "--eval-freq",
        "128",
        "--eval-episodes",
        "2",
        "--checkpoint-freq",
        "128",
        "--no-progress",
        "--force",
        "--env-kwargs",
        json.dumps(SHORT),
        "--hp",
        "n_steps=64",
        "batch_size=64",
        "n_epochs=2",
    ]
    with pytest.raises(SystemExit) as exit_info:  # a file that no run wrote: refused, nothing deleted
        train.main(argv)
    assert exit_info.value.code == 2 and f"holds {keep}, which no run of this project wrote" in capsys.readouterr().err
    assert sorted(str(p) for p in out.rglob("*")) == before
    keep = keep.rename(tmp_path / keep.name)
    train.main(argv)
    evaluations = json.loads((out / "evaluations.json").read_text())
    assert [e["timesteps"] for e in evaluations] == [0, 128]  # the residual's start, then the grid
    assert old == ["step_000000000128"]
    assert not (out / "checkpoints").exists()  # 128 steps: one rollout, no checkpoint
    assert json.loads((out / "config.json").read_text())["timesteps"] == 128
    assert keep.read_text() == "not a run file"


def test_episodes_are_scored_on_one_thread_and_the_threads_are_restored():
    """run_episodes holds numba, torch and BLAS to one thread while the episodes run
    (agents.threads.single_threaded) and gives each its setting back after, with the same costs;
    single_thread=False leaves the pools as they are."""
    import numba
    import torch
    from threadpoolctl import threadpool_info, threadpool_limits

    from agents.evaluation import run_episodes

    seen = []

    class Watching:  # zero control that notes the threads it is called with
        def predict(self, obs, state=None, episode_start=None, deterministic=True):
            blas = [pool["num_threads"] for pool in threadpool_info() if pool["user_api"] == "blas"]
            seen.append((numba.get_num_threads(), torch.get_num_threads(), max(blas)))
            return np.zeros((len(obs), 3), dtype=np.float32), state

    pools = numba.config.NUMBA_NUM_THREADS
    if pools < 2:  # one core: numba's pool has one thread, so run the check where it has two
        name = "test_episodes_are_scored_on_one_thread_and_the_threads_are_restored"
        done = subprocess.run(
            [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", f"{__file__}::{name}"],
            env={**os.environ, "NUMBA_NUM_THREADS": "2"},
            capture_output=True,
            text=True,
        )
        assert done.returncode == 0, done.stdout[-3000:]  # pytest exits 0 only if the test ran and passed
        return
    before = (numba.get_num_threads(), torch.get_num_threads())
    try:
        numba.set_num_threads(pools)
        torch.set_num_threads(2)
        with threadpool_limits(limits=2, user_api="blas"):
            costs = {}
            for single in (True, False):
                seen.clear()
                metrics, _ = run_episodes(Watching(), make_vec_env(ENV, 2, SHORT), 3, single_thread=single)
                costs[single] = metrics["score"]
                assert set(seen) == ({(1, 1, 1)} if single else {(pools, 2, 2)})
                assert (numba.get_num_threads(), torch.get_num_threads()) == (pools, 2)
                assert max(p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas") == 2
    finally:
        numba.set_num_threads(before[0])
        torch.set_num_threads(before[1])
    np.testing.assert_array_equal(costs[True], costs[False])
