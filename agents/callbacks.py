"""The training run's callback (``train.py``): periodic evaluation next to the adaptive law
(and of the untrained policy, a residual's base law, as a candidate of model selection), critic
warm-up with the actor frozen, crash-safe checkpoints (:mod:`agents.checkpoints`), the exact
budget and a clean stop."""

from __future__ import annotations

import contextlib
import copy
import json
import pickle
import random
import time
from pathlib import Path

import numpy as np
import torch
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import unwrap_vec_normalize

from agents import checkpoints, rundir
from agents.checkpoints import env_state
from agents.config import OFF_POLICY
from agents.evaluation import run_episodes
from agents.factory import POLICY_NAMES, evaluation_stack, make_vec_env

__all__ = [
    "WALL_CLOCK",
    "RunCallback",
    "actor_parameters",
    "atomic_model_save",
    "frozen",
    "random_state",
    "seeded",
    "set_random_state",
]

WALL_CLOCK = "wall_s"
"""The key of an evaluation's training seconds so far in ``evaluations.json``: machine time, not
a result of the run's seed (a resumed run's history equals the uninterrupted one's without it)."""


def seeded(history: list[dict]) -> list[dict]:
    """An evaluation history without its wall-clock field: what the run's seed determines."""
    return [{k: v for k, v in entry.items() if k != WALL_CLOCK} for entry in history]


def actor_parameters(model) -> list:
    """The parameters of an on-policy model's actor: its action head, its noise's log-std, the
    policy half of its MLP and, for recurrent PPO with separate LSTMs, the actor's LSTM (a shared
    LSTM is the critic's too, and stays trainable)."""
    policy = model.policy
    modules = [policy.action_net, policy.mlp_extractor.policy_net]
    if not getattr(policy, "share_features_extractor", True):
        modules.append(policy.pi_features_extractor)
    if hasattr(policy, "lstm_actor") and not policy.shared_lstm:
        modules.append(policy.lstm_actor)
    parameters = [p for module in modules for p in module.parameters()]
    if isinstance(getattr(policy, "log_std", None), torch.nn.Parameter):
        parameters.append(policy.log_std)
    return parameters


@contextlib.contextmanager
def frozen(parameters: list):
    """``parameters`` take no gradient inside (Adam skips a parameter without one: neither it nor
    its moments change), and their ``requires_grad`` is restored after."""
    previous = [p.requires_grad for p in parameters]
    for p in parameters:
        p.requires_grad_(False)
    try:
        yield
    finally:
        for p, flag in zip(parameters, previous, strict=True):
            p.requires_grad_(flag)


def random_state(model) -> dict:
    # SB3 draws from the global generators (minibatch order, replay sampling, action noise)
    state = {"torch": torch.get_rng_state(), "numpy": np.random.get_state(), "random": random.getstate()}  # noqa: NPY002
    if getattr(model.action_space, "_np_random", None) is not None:
        state["action_space"] = model.action_space.np_random.bit_generator.state
    if hasattr(model, "key"):  # SBX: JAX's explicit keys (the updates', the policy's, its exploration noise's)
        state["jax"] = {"key": model.key, "policy": model.policy.key, "noise": model.policy.noise_key}
    return state


def set_random_state(model, state: dict) -> None:
    torch.set_rng_state(state["torch"])
    np.random.set_state(state["numpy"])  # noqa: NPY002
    random.setstate(state["random"])
    if "action_space" in state:
        model.action_space.np_random.bit_generator.state = state["action_space"]
    if "jax" in state:
        model.key, model.policy.key, model.policy.noise_key = (state["jax"][k] for k in ("key", "policy", "noise"))


def atomic_model_save(model, path: Path) -> None:
    checkpoints.atomic_write(path, lambda temporary: model.save(temporary, exclude=["train"]))


class RunCallback(BaseCallback):
    """The run's one callback: evaluations on the grid ``eval_freq, 2 eval_freq, ...`` (the
    last one after training ends, so that it scores the final model), checkpoints, the exact
    budget and a clean stop when ``self.stop.signum`` is set (a signal, :class:`StopRequest`).

    With ``config.evaluate_start`` the untrained policy is evaluated at step 0 too, a candidate of
    the best model like every later evaluation (for a zero-initialised residual it is the base
    law, so a run whose updates only harm is selected as its base). The updates that follow
    rollouts ending within ``config.critic_warmup`` env steps train the critic alone (the actor's
    parameters frozen, :func:`actor_parameters`).

    Checkpoints are taken at the start of a rollout, the one point where nothing is in flight:
    the model has just been updated and the random generators are those the next rollout
    starts from (kept from just after the update, before SB3 resamples gSDE's noise), so a run
    resumed from one repeats the uninterrupted run exactly.

    Each evaluation records ``wall_s``, the seconds of training (evaluations included) up to it,
    summed over the sessions of a resumed run; a resumed session counts on from its checkpoint's
    last evaluation. It is the one field in which a resumed run differs from the uninterrupted
    one (:data:`WALL_CLOCK`).

    Args:
        config: the run's :class:`agents.run.RunConfig`.
        run_dir: the run directory.
        history: the evaluations so far (a resumed run's, from its checkpoint).
        stop: anything with a ``signum`` attribute, ``None`` until a stop is asked for.
    """

    def __init__(self, config, run_dir: Path, history: list[dict], stop) -> None:
        super().__init__()
        self.config, self.run_dir, self.stop = config, Path(run_dir), stop
        self.history = list(history)
        self.best = min((h["score"] for h in self.history), default=np.inf)
        self.baseline_score = self.history[-1]["adaptive_score"] if self.history else None
        self.stopped = False
        self.last_checkpoint: int | None = None
        self.rng_snapshot: dict | None = None
        self.wall_before = float(self.history[-1].get(WALL_CLOCK, 0.0)) if self.history else 0.0
        self.session_start = time.perf_counter()

    def _on_training_start(self) -> None:
        self.session_start = time.perf_counter()
        done = self.num_timesteps
        self.next_eval = (done // self.config.eval_freq + 1) * self.config.eval_freq
        self.next_checkpoint = (done // self.config.checkpoint_freq + 1) * self.config.checkpoint_freq
        self.rng_snapshot = random_state(self.model)
        learn_step = self.model.train
        warmup = self.config.critic_warmup

        def train_then_snapshot(*args, **kwargs):
            warming = self.model.num_timesteps <= warmup
            with frozen(actor_parameters(self.model)) if warming else contextlib.nullcontext():
                learn_step(*args, **kwargs)
            self.rng_snapshot = random_state(self.model)

        self.model.train = train_then_snapshot  # an instance attribute; kept out of every save
        if self.config.evaluate_start and self.num_timesteps == 0 and not self.history:
            self._evaluate()  # deterministic episodes on their own envs: no generator of the run moves

    def _on_rollout_end(self) -> None:
        self.rng_snapshot = random_state(self.model)  # off-policy agents before learning_starts

    def _on_rollout_start(self) -> None:
        if self.num_timesteps >= self.next_checkpoint or self.stop.signum is not None:
            every = self.config.checkpoint_freq
            self.next_checkpoint = (self.num_timesteps // every + 1) * every
            self.checkpoint()
        if self.stop.signum is not None:
            self.stopped = True

    def checkpoint(self) -> None:

        model = self.model
        parts = {
            rundir.CHECKPOINT_MODEL: lambda path: model.save(path, exclude=["train"]),
            rundir.CHECKPOINT_ENV: lambda path: path.write_bytes(pickle.dumps(env_state(model.get_env()))),
            rundir.CHECKPOINT_RANDOM: lambda path: path.write_bytes(pickle.dumps(self.rng_snapshot)),
            rundir.CHECKPOINT_EVALUATIONS: lambda path: path.write_text(json.dumps(self.history, indent=1)),
        }
        if self.config.algo in OFF_POLICY:
            parts[rundir.CHECKPOINT_REPLAY_BUFFER] = model.save_replay_buffer
        written = checkpoints.write_checkpoint(self.run_dir / rundir.CHECKPOINTS, self.num_timesteps, parts)
        self.last_checkpoint = written.steps

    def _evaluate(self) -> None:
        k = self.config.eval_episodes
        kwargs = dict(env_kwargs=self.config.env_kwargs)
        if self.baseline_score is None:
            venv = make_vec_env(self.config.env, k, **kwargs)
            metrics, _ = run_episodes(POLICY_NAMES["adaptive"].from_env(venv), venv, self.config.eval_seed)
            self.baseline_score = float(np.mean(metrics["score"]))
        policy, venv = evaluation_stack(self.model, self.config, k)
        training_norm = self.model.get_vec_normalize_env()
        if training_norm is not None and self.config.normalize:  # evaluate with the statistics learnt so far
            eval_norm = unwrap_vec_normalize(venv)
            eval_norm.obs_rms = copy.deepcopy(training_norm.obs_rms)
            eval_norm.training = False
        metrics, _ = run_episodes(policy, venv, self.config.eval_seed)
        score = float(np.mean(metrics["score"]))
        relative = score / self.baseline_score
        self.logger.record("eval/score", score)
        self.logger.record("eval/adaptive_score", self.baseline_score)
        self.logger.record("eval/score_relative_to_adaptive", relative)
        self.history.append(
            {
                "timesteps": int(self.num_timesteps),
                "score": score,
                "adaptive_score": self.baseline_score,
                "relative": relative,
                WALL_CLOCK: self.wall_before + time.perf_counter() - self.session_start,
            }
        )
        if score < self.best:
            self.best = score
            if training_norm is not None:
                checkpoints.atomic_write(self.run_dir / rundir.BEST_NORMALIZER, training_norm.save)
            atomic_model_save(self.model, self.run_dir / rundir.BEST_MODEL)
        checkpoints.atomic_write_text(self.run_dir / rundir.EVALUATIONS, json.dumps(self.history, indent=1))

    def _on_step(self) -> bool:
        if self.stopped:
            return False
        # the last evaluation waits for the end of training, so that it scores the final model
        # (after PPO's last update, which follows the rollout's last step)
        if self.num_timesteps >= self.next_eval and self.num_timesteps < self.config.timesteps:
            self.next_eval = (self.num_timesteps // self.config.eval_freq + 1) * self.config.eval_freq
            self._evaluate()
        # the budget is exact: an on-policy rollout that would run past it is cut short (and
        # not learnt from); SB3 would otherwise finish it and overshoot by up to n_steps * n_envs
        rollout_step, rollout_steps = self.locals.get("n_steps"), self.locals.get("n_rollout_steps")
        if self.num_timesteps >= self.config.timesteps and rollout_step is not None and rollout_steps is not None:
            return rollout_step + 1 >= rollout_steps
        return True

    def _on_training_end(self) -> None:
        if self.stopped:
            return
        if not self.history or self.history[-1]["timesteps"] != self.num_timesteps:
            self._evaluate()
