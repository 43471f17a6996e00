"""The training engine: build a run's env stack and model, restore it from a checkpoint, train it.

:func:`train` runs (or continues) the run a :class:`agents.run.RunConfig` describes in its run
directory (:class:`agents.rundir.RunDir`): the env and the model are built before any file is
written; one process at a time holds the directory (an ``flock`` on ``.lock``); a new run
writes its marker, then ``config.json``; ``force`` deletes only a run's own files; a resumed run
continues from its newest complete checkpoint (newer incomplete ones are set aside) and repeats
the uninterrupted run exactly; SIGINT or SIGTERM saves a checkpoint at the next rollout start
and exits (status 130 / 143). ``agents/cli/train.py`` maps a command line onto this.
"""

from __future__ import annotations

import json
import pickle
import signal
import sys
import time
from pathlib import Path

import numpy as np

from agents import rundir
from agents.run import RunConfig
from agents.rundir import RunDir, RunExists

__all__ = [
    "RunExists",
    "StopRequest",
    "build",
    "load_model",
    "make_training_env",
    "restore",
    "train",
    "versions",
]


def versions() -> dict:
    import gymnasium
    import stable_baselines3
    import torch

    import riser_gym

    found = {
        "riser_gym": riser_gym.__version__,
        "stable_baselines3": stable_baselines3.__version__,
        "gymnasium": gymnasium.__version__,
        "torch": torch.__version__,
        "numpy": np.__version__,
        "python": sys.version.split()[0],
    }
    if "sbx" in sys.modules:  # an SBX run's learner
        found.update(sbx=sys.modules["sbx"].__version__, jax=sys.modules["jax"].__version__)
    return found


class StopRequest:
    """SIGINT/SIGTERM while training: the first asks for a checkpoint at the next clean point
    (the start of a rollout) and a clean exit; a second exits at once."""

    def __init__(self) -> None:
        self.signum: int | None = None
        self._previous: dict = {}

    def __enter__(self):
        import threading

        if threading.current_thread() is threading.main_thread():  # signals reach the main thread only
            for signum in (signal.SIGINT, signal.SIGTERM):
                self._previous[signum] = signal.signal(signum, self._handle)
        return self

    def __exit__(self, *exc) -> None:
        for signum, handler in self._previous.items():
            signal.signal(signum, handler)

    def _handle(self, signum, frame) -> None:
        if self.signum is not None:
            print(f"\n{signal.Signals(signum).name} again: exiting without a checkpoint", file=sys.stderr, flush=True)
            raise SystemExit(128 + signum)
        self.signum = signum
        print(
            f"\n{signal.Signals(signum).name}: saving a checkpoint at the next rollout start, then exiting "
            "(send it again to exit at once)",
            file=sys.stderr,
            flush=True,
        )


#: The task's info entries of the training env's per-env infos: the termination reason, so that a
#: callback can tell a crash from the time limit. SB3's learners and the episode monitor read none.
TRAINING_INFO_KEYS = ("termination_code",)


def make_training_env(config: RunConfig, n_envs: int | None = None):
    """The run's training env stack (``n_envs`` envs, the run's by default): the agent-side
    transforms, the training-only reward changes and the episode monitor. Its per-env infos
    carry :data:`TRAINING_INFO_KEYS` only (every entry is in the adapter's ``batch_info``):
    building all of them is most of the adapter's cost at 64 envs."""
    from agents.factory import make_vec_env

    return make_vec_env(
        config.env,
        config.n_envs if n_envs is None else n_envs,
        config.env_kwargs,
        normalize_reward=config.normalize_reward,
        action_repeat=config.action_repeat,
        action_ramp=config.action_ramp,
        rate_penalty=config.rate_penalty,
        monitor=True,
        info_keys=TRAINING_INFO_KEYS,
        privileged_state=config.privileged_critic,
        gamma=config.gamma,
        **config.agent_stack,
    )


def build(config: RunConfig, fresh_model: bool = True):
    """``(venv, model)``: the run's training env stack and, with ``fresh_model``, a new model
    (else ``None``: a resumed run loads its own). Nothing is written: every setting that SB3 or
    the env refuses fails here, before the run directory is touched."""
    from agents.factory import make_model

    venv = make_training_env(config)
    model = None
    if fresh_model:
        model = make_model(
            config.algo,
            venv,
            config.hyperparameters,
            config.seed,
            str(config.run_dir / rundir.TENSORBOARD),
            zero_init=config.zero_init,
        )
        venv.seed(config.seed)
    return venv, model


def restore(config: RunConfig, run_dir: str | Path, checkpoint, venv):
    """``(model, evaluations)`` of ``checkpoint`` (:func:`agents.checkpoints.newest_complete`'s),
    with ``venv``'s state and the random generators set as they were: the run continues exactly."""
    from agents.callbacks import set_random_state
    from agents.checkpoints import set_env_state
    from agents.factory import load_model

    model = load_model(
        config.algo,
        checkpoint.part(rundir.CHECKPOINT_MODEL),
        env=venv,
        tensorboard_log=str(Path(run_dir) / rundir.TENSORBOARD),
        force_reset=False,
    )
    if checkpoint.has(rundir.CHECKPOINT_REPLAY_BUFFER):
        model.load_replay_buffer(checkpoint.part(rundir.CHECKPOINT_REPLAY_BUFFER))
    set_env_state(venv, pickle.loads(checkpoint.part(rundir.CHECKPOINT_ENV).read_bytes()))
    set_random_state(model, pickle.loads(checkpoint.part(rundir.CHECKPOINT_RANDOM).read_bytes()))
    return model, json.loads(checkpoint.part(rundir.CHECKPOINT_EVALUATIONS).read_text())


def load_model(config: RunConfig, run_dir: str | Path, model_path: str | Path | None = None):
    """The trained model of the run (its best policy, :meth:`RunDir.best_policy`, or ``model_path``)."""
    from agents import factory

    path, _ = RunDir(run_dir).best_policy(model_path)
    return factory.load_model(config.algo, path)


def _newest_checkpoint(run: RunDir):
    from agents import checkpoints

    checkpoint, incomplete = checkpoints.newest_complete(run / rundir.CHECKPOINTS, required=rundir.CHECKPOINT_PARTS)
    for path, reason in incomplete:
        print(f"setting aside {path.name}: {reason}")
    checkpoints.set_aside([path for path, _ in incomplete])
    old = sorted((run / rundir.CHECKPOINTS).glob("rl_model_*_steps.zip")) if checkpoint is None else []
    if old:
        raise RunExists(
            f"{run} has only checkpoints of an earlier train.py ({old[-1].name}), which "
            "cannot be resumed exactly: start over with --force"
        )
    return checkpoint


def train(config: RunConfig, resume: bool = False, force: bool = False, built: tuple | None = None) -> Path:
    """Train (or, with ``resume``, continue) the run ``config`` describes in ``config.run_dir``
    (module docstring); ``built``: :func:`build`'s ``(venv, model)`` if already built (a resume's
    model may be ``None``: it is restored from the checkpoint, or built if there is none)."""
    from stable_baselines3.common.vec_env import unwrap_vec_normalize

    from agents import checkpoints
    from agents.callbacks import RunCallback, atomic_model_save

    run = RunDir(config.run_dir)
    venv, model = built if built is not None else build(config, fresh_model=not resume)
    run.path.mkdir(parents=True, exist_ok=True)
    with checkpoints.run_lock(run.path):
        history: list[dict] = []
        for path in rundir.remove_stale_temporaries(run.path):
            print(f"removed {path.name}, left by a process that is gone")
        if not resume:
            if run.holds_run() and not force:
                raise RunExists(
                    f"{run} already holds a run: use --resume {run} to continue it, or --force to overwrite"
                )
            if force:
                run.clear()  # checked again, under the lock
            rundir.write_marker(run.path)
            config = config.replace(versions=versions(), command=" ".join(sys.argv))
            config.save(run.path)
        elif run.is_finished(config.timesteps, config.n_envs):
            summary = json.loads((run / rundir.SUMMARY).read_text())
            print(f"{run} finished training ({summary['timesteps']} steps): nothing to do")
            return run.path
        else:
            checkpoint = _newest_checkpoint(run)
            if checkpoint is None:
                print(f"no complete checkpoint in {run}: starting from scratch")
                if model is None:
                    venv, model = build(config)
            else:
                model, history = restore(config, run.path, checkpoint, venv)
                print(f"resuming {run} from step {model.num_timesteps} ({checkpoint.path.name})")
        norm = unwrap_vec_normalize(venv)
        if norm is not None:
            norm.training = True  # statistics keep updating while training, also after a resume
        remaining = config.timesteps - model.num_timesteps
        start = time.perf_counter()
        with StopRequest() as stop:
            callback = RunCallback(config, run.path, history, stop)
            model.learn(
                total_timesteps=remaining,
                callback=callback,
                reset_num_timesteps=model.num_timesteps == 0,
                progress_bar=config.progress_bar,
                tb_log_name="run",
            )
        if callback.stopped:
            print(
                f"stopped: checkpoint of step {callback.last_checkpoint} saved; continue with "
                f"python train.py --resume {run}",
                file=sys.stderr,
            )
            raise SystemExit(128 + stop.signum)
        del model.train  # the callback's wrapper (an instance attribute)
        atomic_model_save(model, run / rundir.FINAL_MODEL)
        if norm is not None:
            checkpoints.atomic_write(run / rundir.FINAL_NORMALIZER, norm.save)
        wall = time.perf_counter() - start
        summary = {"timesteps": int(model.num_timesteps), "budget": config.timesteps, "wall_s_this_session": wall}
        if callback.history:
            summary["last_evaluation"] = callback.history[-1]
        checkpoints.atomic_write_text(run / rundir.SUMMARY, json.dumps(summary, indent=1))
    print(f"trained {model.num_timesteps} steps in {wall:.0f} s -> {run}")
    if "last_evaluation" in summary:
        ev = summary["last_evaluation"]
        print(
            f"last evaluation: score {ev['score']:.4g} (adaptive law {ev['adaptive_score']:.4g}, "
            f"ratio {ev['relative']:.3f})"
        )
    return run.path
