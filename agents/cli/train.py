"""Train an SB3 agent on a riser task, with checkpoints, resume and periodic evaluation
against the paper's adaptive law.

    python train.py --algo sac --env RiserVessel3D-v1 --residual --timesteps 200000 --seed 0 \
        --n-envs 8 --out runs/sac-residual
    python train.py --resume runs/sac-residual        # continue an interrupted run

The run directory holds ``config.json`` (every setting, the resolved hyperparameters and the
package versions: enough to repeat the run), ``checkpoints/`` (every ``--checkpoint-freq``
steps: the model, the replay buffer, the env stack's and the random generators' states,
complete or set aside, see :mod:`agents.checkpoints`), ``best_model.zip`` (best periodic
evaluation), ``final_model.zip``, ``evaluations.json``, ``summary.json`` (written last: the run
is finished) and TensorBoard logs in ``tb/``.

Faults: every file is written atomically (the temporary files of dead processes are deleted by
``--resume`` and ``--force``); one process at a time holds a run directory (an ``flock`` on
``.lock``); a run writes its marker first (:mod:`agents.rundir`), and ``--force`` deletes only
a run's own files, refusing a directory that holds anything else; SIGINT or SIGTERM saves a
checkpoint at the next rollout start and exits (status 130 / 143); ``--resume`` continues from
the newest complete checkpoint and repeats the uninterrupted run exactly (same final model),
says so and exits 0 for a finished run, and refuses flags that contradict the run's settings.
Every setting is checked, and the env and model are built (the env stepped once), before any
file is written.
"""

from __future__ import annotations

import argparse
import json
import math
import signal
import sys
import time
from pathlib import Path

import numpy as np

from agents.cli import parse_env_kwargs
from agents.rundir import CONFIG
from baselines.residual import BASE_LAWS

#: Baselines a residual agent can correct (the one name table; importing it loads no controller,
#: so ``--help`` stays light).
BASE_NAMES = list(BASE_LAWS)

DEFAULT_EVAL_SEED = 10_000  # evaluation seeds seed..seed+k never overlap training seeds (< 10_000)


def build_parser() -> argparse.ArgumentParser:
    from agents.config import ALGORITHMS

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--algo", default="ppo", choices=sorted(ALGORITHMS), help="SB3 algorithm (default: ppo)")
    parser.add_argument("--env", default="RiserVessel3D-v1", help="registered task id (default: RiserVessel3D-v1)")
    parser.add_argument(
        "--residual",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="learn a correction on top of the adaptive law (default: on)",
    )
    parser.add_argument(
        "--alpha",
        type=float,
        default=None,
        help="residual size, a fraction of the force limits, in [0, 1] (default: per algorithm, agents/config.py)",
    )
    parser.add_argument(
        "--base",
        default="adaptive",
        choices=BASE_NAMES,
        help="the baseline the residual corrects (default: adaptive, the paper's law)",
    )
    parser.add_argument(
        "--smoothing",
        type=float,
        default=0.0,
        help="low-pass factor in [0, 1) of the residual correction (default: 0, none)",
    )
    parser.add_argument(
        "--normalize",
        action=argparse.BooleanOptionalAction,
        default=False,
        help="running normalisation of the agent's observations (default: off)",
    )
    parser.add_argument(
        "--normalize-reward",
        action=argparse.BooleanOptionalAction,
        default=False,
        help="scale the reward by a running estimate of the return's std while training "
        "(VecNormalize); evaluation always scores the raw reward (default: off)",
    )
    parser.add_argument(
        "--rate-penalty",
        type=float,
        default=1.0,
        help="charge the rate cost this many times (>= 0) in the reward the agent learns from, while "
        "training only: a smoothness regulariser; evaluation always scores the task (default: 1, the task's)",
    )
    parser.add_argument(
        "--zero-init",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="zero the action head, so that the untrained agent's action is 0: the base law for a "
        "residual agent, zero control (which never crashes) from scratch "
        "(default: on for residual agents, off from scratch)",
    )
    parser.add_argument(
        "--action-repeat",
        type=int,
        default=1,
        help="control periods (0.1 s each) an action is held for by the agent while training; "
        "the score stays the 0.1 s task's (default: 1)",
    )
    parser.add_argument(
        "--action-ramp",
        action=argparse.BooleanOptionalAction,
        default=False,
        help="with --action-repeat k: ramp each action in from the previous one over its k periods "
        "(a first-order hold) instead of holding it; evaluation acts alike (default: off)",
    )
    parser.add_argument(
        "--action-scale",
        type=float,
        default=1.0,
        help="from scratch: the agent's unit action is this fraction, in (0, 1], of the force limits "
        "(the task and its score unchanged; the good policies stay within 0.2-0.3 of them; default: 1)",
    )
    parser.add_argument("--history", type=int, default=1, help="observations stacked for the agent (default: 1)")
    parser.add_argument(
        "--previous-action",
        action=argparse.BooleanOptionalAction,
        default=False,
        help="append the agent's previous action to its observation: the rate cost depends on it (default: off)",
    )
    parser.add_argument("--timesteps", type=int, default=30_000, help="total env steps (default: 30000)")
    parser.add_argument("--seed", type=int, default=0, help="training seed, in [0, 10000) (default: 0)")
    parser.add_argument("--n-envs", type=int, default=8, help="parallel envs in the batch (default: 8)")
    parser.add_argument("--out", default=None, help="run directory (default: runs/<algo>[-residual]-<env>-s<seed>)")
    parser.add_argument("--resume", default=None, metavar="RUN_DIR", help="continue the run in RUN_DIR")
    parser.add_argument("--eval-freq", type=int, default=5_000, help="env steps between evaluations (default: 5000)")
    parser.add_argument("--eval-episodes", type=int, default=4, help="episodes per evaluation (default: 4)")
    parser.add_argument("--eval-seed", type=int, default=DEFAULT_EVAL_SEED, help="first evaluation seed")
    parser.add_argument("--checkpoint-freq", type=int, default=10_000, help="env steps between checkpoints")
    parser.add_argument(
        "--hp",
        nargs="*",
        default=[],
        metavar="KEY=VALUE",
        help="override hyperparameters of agents/config.py, e.g. --hp learning_rate=1e-3",
    )
    parser.add_argument(
        "--recipe",
        action=argparse.BooleanOptionalAction,
        default=False,
        help="take the settings this command does not give (n_envs, budget, normalisation, action "
        "repeat, hyperparameters; zero-init on) from the recipe of the algorithm for this task, "
        "agents/hyperparams/<algo>.yml (rl-zoo3's format; a residual agent: the residual id's entry)",
    )
    parser.add_argument("--env-kwargs", default="{}", help="JSON dict of env keyword arguments")
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    parser.add_argument(
        "--force",
        action="store_true",
        help="start over in a run directory that holds a run: its run files (config, "
        "checkpoints, evaluations, models, logs) are deleted first; a directory holding anything "
        "else is refused",
    )
    return parser


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    return build_parser().parse_args(argv)


def _fail(message: str) -> None:
    print(f"train.py: error: {message}", file=sys.stderr)
    raise SystemExit(2)


def validate(args: argparse.Namespace, recipe=None) -> dict:
    """Check every setting before any work starts; return the run's config dict. ``recipe``
    (:func:`apply_recipe`'s) gives the hyperparameters that ``--hp`` does not."""
    from agents.config import RESIDUAL_ALPHA, check_hyperparameters, default_hyperparameters, parse_overrides
    from agents.factory import check_env_id, check_task_kwargs

    try:
        check_env_id(args.env)
        overrides = parse_overrides(args.algo, args.hp)
        env_kwargs = parse_env_kwargs(args.env_kwargs)
    except ValueError as error:
        _fail(str(error))
    try:
        check_task_kwargs(args.env, env_kwargs)
    except ValueError as error:
        _fail(f"--env-kwargs: {error}")
    if args.alpha is None:
        args.alpha = RESIDUAL_ALPHA[args.algo]
    checks = [
        (args.timesteps >= 1, f"--timesteps must be >= 1, got {args.timesteps}"),
        (args.n_envs >= 1, f"--n-envs must be >= 1, got {args.n_envs}"),
        (0 <= args.seed < DEFAULT_EVAL_SEED, f"--seed must be in [0, {DEFAULT_EVAL_SEED}), got {args.seed}"),
        (0.0 <= args.alpha <= 1.0, f"--alpha must be in [0, 1], got {args.alpha}"),
        (0.0 <= args.smoothing < 1.0, f"--smoothing must be in [0, 1), got {args.smoothing}"),
        (args.history >= 1, f"--history must be >= 1, got {args.history}"),
        (
            math.isfinite(args.rate_penalty) and args.rate_penalty >= 0.0,
            f"--rate-penalty must be a finite number >= 0, got {args.rate_penalty}",
        ),
        (args.action_repeat >= 1, f"--action-repeat must be >= 1, got {args.action_repeat}"),
        (not args.action_ramp or args.action_repeat > 1, "--action-ramp needs --action-repeat > 1"),
        (
            math.isfinite(args.action_scale) and 0.0 < args.action_scale <= 1.0,
            f"--action-scale must be in (0, 1], got {args.action_scale}",
        ),
        (
            args.action_scale == 1.0 or not args.residual,
            "--action-scale needs --no-residual (a residual's size is --alpha)",
        ),
        (
            args.action_repeat == 1 or not args.residual,
            "--action-repeat needs --no-residual (a residual's base law acts every period)",
        ),
        (args.eval_freq >= 1 and args.checkpoint_freq >= 1, "--eval-freq and --checkpoint-freq must be >= 1"),
        (args.eval_episodes >= 1, f"--eval-episodes must be >= 1, got {args.eval_episodes}"),
    ]
    for ok, message in checks:
        if not ok:
            _fail(message)
    hyperparameters = default_hyperparameters(args.algo, args.env)
    hyperparameters.update(recipe["hyperparameters"] if recipe else {})
    hyperparameters.update(overrides)
    try:
        check_hyperparameters(args.algo, hyperparameters)
    except ValueError as error:
        _fail(str(error))
    out = args.out or f"runs/{args.algo}{'-residual' if args.residual else ''}-{args.env}-s{args.seed}"
    if Path(out).exists() and not Path(out).is_dir():
        _fail(f"--out {out} is a file, not a directory")
    if (Path(out) / CONFIG).exists() and not args.force:
        _fail(f"{out} already holds a run: use --resume {out} to continue it, or --force to overwrite")
    if args.force:
        try:
            check_force(Path(out))
        except RunExists as error:
            _fail(str(error))
    return {
        "algo": args.algo,
        "env": args.env,
        "residual": args.residual,
        "alpha": args.alpha,
        "history": args.history,
        "previous_action": args.previous_action,
        "normalize": args.normalize,
        "normalize_reward": args.normalize_reward,
        "rate_penalty": args.rate_penalty,
        "action_repeat": args.action_repeat,
        "action_ramp": args.action_ramp,
        "action_scale": args.action_scale,
        "zero_init": args.residual if args.zero_init is None else args.zero_init,
        "smoothing": args.smoothing,
        "base": args.base,
        "timesteps": args.timesteps,
        "seed": args.seed,
        "n_envs": args.n_envs,
        "out": out,
        "eval_freq": args.eval_freq,
        "eval_episodes": args.eval_episodes,
        "eval_seed": args.eval_seed,
        "checkpoint_freq": args.checkpoint_freq,
        "hyperparameters": hyperparameters,
        "env_kwargs": env_kwargs,
        "progress_bar": not args.no_progress,
        "recipe": recipe.source if recipe else None,
    }


def apply_recipe(args: argparse.Namespace, argv: list[str] | None):
    """With ``--recipe``: every setting that the command line does not give comes from the
    recipe (:func:`agents.recipes.load_recipe`), and the action head starts at zero; returns
    the recipe (its hyperparameters are merged by :func:`validate`)."""
    from agents.recipes import load_recipe

    try:
        recipe = load_recipe(args.algo, args.env, args.residual)
    except ValueError as error:
        _fail(f"--recipe: {error}")
    given = explicit_flags(argv)
    for dest, value in recipe.items():
        if dest not in ("hyperparameters", "task_kwargs") and dest not in given:
            setattr(args, dest, value)
    if recipe.get("task_kwargs"):  # the task's kwargs of the entry, those of --env-kwargs winning
        try:
            given_kwargs = parse_env_kwargs(args.env_kwargs)
        except ValueError as error:
            _fail(str(error))
        args.env_kwargs = json.dumps({**recipe["task_kwargs"], **given_kwargs})
    if "zero_init" not in given:
        args.zero_init = True
    return recipe


def versions() -> dict:
    import gymnasium
    import stable_baselines3
    import torch

    import riser_gym

    return {
        "riser_gym": riser_gym.__version__,
        "stable_baselines3": stable_baselines3.__version__,
        "gymnasium": gymnasium.__version__,
        "torch": torch.__version__,
        "numpy": np.__version__,
        "python": sys.version.split()[0],
    }


def check_force(run_dir: Path) -> None:
    """``--force`` may clear ``run_dir``: it holds nothing but a run's files, and any
    ``config.json`` in it is a run's (or the run's marker is there); else :class:`RunExists`
    naming what is in the way (nothing is deleted)."""
    from agents import rundir

    if not run_dir.is_dir():
        return
    foreign = rundir.foreign_entries(run_dir)
    if foreign:
        more = f" (and {len(foreign) - 1} more)" if len(foreign) > 1 else ""
        raise RunExists(
            f"--force: {run_dir} holds {foreign[0]}{more}, which no run of this project wrote: refusing to "
            "delete it (choose another --out, or move it away)"
        )
    if (run_dir / CONFIG).exists() and not rundir.is_run_directory(run_dir):
        try:
            rundir.read_run_config(run_dir)
            why = ""
        except (ValueError, OSError) as error:
            why = f" ({error})"
        raise RunExists(f"--force: {run_dir / CONFIG} is not the config of a riser-gym run{why}: refusing to delete it")


def is_finished(run_dir: Path, config: dict) -> bool:
    """The run trained its whole budget: ``summary.json`` (written last) says so."""
    from agents.rundir import FINAL_MODEL, SUMMARY

    try:
        summary = json.loads((run_dir / SUMMARY).read_text())
    except (OSError, ValueError):
        return False
    steps = summary.get("timesteps") if isinstance(summary, dict) else None
    if not isinstance(steps, int) or isinstance(steps, bool):
        return False  # a damaged summary: the run is resumed from its checkpoints
    return (run_dir / FINAL_MODEL).is_file() and steps >= config["timesteps"] - (config["n_envs"] - 1)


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


def build(config: dict):
    """The run's training env stack and a fresh model (nothing written yet): every setting
    that SB3 or the env refuses fails here, before the run directory is touched."""
    from agents.factory import agent_stack, make_model, make_vec_env
    from agents.rundir import TENSORBOARD

    venv = make_vec_env(
        config["env"],
        config["n_envs"],
        config["env_kwargs"],
        normalize_reward=config.get("normalize_reward", False),
        action_repeat=config.get("action_repeat", 1),
        action_ramp=config.get("action_ramp", False),
        rate_penalty=config.get("rate_penalty", 1.0),
        monitor=True,
        gamma=config["hyperparameters"].get("gamma", 0.99),
        **agent_stack(config),
    )
    zero_init = config.get("zero_init", config["residual"])
    model = make_model(
        config["algo"],
        venv,
        config["hyperparameters"],
        config["seed"],
        str(Path(config["out"]) / TENSORBOARD),
        zero_init=zero_init,
    )
    venv.seed(config["seed"])
    return venv, model


def _restore(config: dict, run_dir: Path, checkpoint, venv):
    import pickle

    from agents import rundir
    from agents.callbacks import set_random_state
    from agents.checkpoints import set_env_state
    from agents.factory import algorithm_class

    model = algorithm_class(config["algo"]).load(
        checkpoint.part(rundir.CHECKPOINT_MODEL),
        env=venv,
        device="cpu",
        tensorboard_log=str(run_dir / rundir.TENSORBOARD),
        force_reset=False,
    )
    if checkpoint.has(rundir.CHECKPOINT_REPLAY_BUFFER):
        model.load_replay_buffer(checkpoint.part(rundir.CHECKPOINT_REPLAY_BUFFER))
    set_env_state(venv, pickle.loads(checkpoint.part(rundir.CHECKPOINT_ENV).read_bytes()))
    set_random_state(model, pickle.loads(checkpoint.part(rundir.CHECKPOINT_RANDOM).read_bytes()))
    return model, json.loads(checkpoint.part(rundir.CHECKPOINT_EVALUATIONS).read_text())


def train(config: dict, resume: bool = False, force: bool = False, built: tuple | None = None) -> Path:
    """Train (or, with ``resume``, continue) the run ``config`` describes in ``config["out"]``.

    The env and the model are built before any file is written; the run directory is held
    exclusively (:func:`agents.checkpoints.run_lock`) while training. A resumed run starts from
    its newest complete checkpoint (newer incomplete ones are set aside in
    ``checkpoints/broken/``) and repeats the uninterrupted run exactly; a finished run is left
    as it is."""
    from stable_baselines3.common.vec_env import unwrap_vec_normalize

    from agents import checkpoints, rundir
    from agents.callbacks import RunCallback, atomic_model_save

    run_dir = Path(config["out"])
    venv, model = built if built is not None else build(config)
    run_dir.mkdir(parents=True, exist_ok=True)
    with checkpoints.run_lock(run_dir):
        history: list[dict] = []
        for path in rundir.remove_stale_temporaries(run_dir):
            print(f"removed {path.name}, left by a process that is gone")
        if not resume:
            if (run_dir / CONFIG).exists() and not force:
                raise RunExists(
                    f"{run_dir} already holds a run: use --resume {run_dir} to continue it, or --force to overwrite"
                )
            if force:
                check_force(run_dir)  # again, under the lock
                rundir.clear_run(run_dir)
            rundir.write_marker(run_dir)
            config = {**config, "versions": versions(), "command": " ".join(sys.argv)}
            checkpoints.atomic_write_text(run_dir / CONFIG, json.dumps(config, indent=1))
        elif is_finished(run_dir, config):
            summary = json.loads((run_dir / rundir.SUMMARY).read_text())
            print(f"{run_dir} finished training ({summary['timesteps']} steps): nothing to do")
            return run_dir
        else:
            checkpoint, incomplete = checkpoints.newest_complete(
                run_dir / rundir.CHECKPOINTS, required=rundir.CHECKPOINT_PARTS
            )
            for path, reason in incomplete:
                print(f"setting aside {path.name}: {reason}")
            checkpoints.set_aside([path for path, _ in incomplete])
            old = sorted((run_dir / rundir.CHECKPOINTS).glob("rl_model_*_steps.zip")) if checkpoint is None else []
            if old:
                raise RunExists(
                    f"{run_dir} has only checkpoints of an earlier train.py ({old[-1].name}), which "
                    "cannot be resumed exactly: start over with --force"
                )
            if checkpoint is None:
                print(f"no complete checkpoint in {run_dir}: starting from scratch")
            else:
                model, history = _restore(config, run_dir, checkpoint, venv)
                print(f"resuming {run_dir} from step {model.num_timesteps} ({checkpoint.path.name})")
        norm = unwrap_vec_normalize(venv)
        if norm is not None:
            norm.training = True  # statistics keep updating while training, also after a resume
        remaining = config["timesteps"] - model.num_timesteps
        start = time.perf_counter()
        with StopRequest() as stop:
            callback = RunCallback(config, run_dir, history, stop)
            model.learn(
                total_timesteps=remaining,
                callback=callback,
                reset_num_timesteps=model.num_timesteps == 0,
                progress_bar=config["progress_bar"],
                tb_log_name="run",
            )
        if callback.stopped:
            print(
                f"stopped: checkpoint of step {callback.last_checkpoint} saved; continue with "
                f"python train.py --resume {run_dir}",
                file=sys.stderr,
            )
            raise SystemExit(128 + stop.signum)
        del model.train  # the callback's wrapper (an instance attribute)
        atomic_model_save(model, run_dir / rundir.FINAL_MODEL)
        if norm is not None:
            checkpoints.atomic_write(run_dir / rundir.FINAL_NORMALIZER, norm.save)
        wall = time.perf_counter() - start
        summary = {"timesteps": int(model.num_timesteps), "budget": config["timesteps"], "wall_s_this_session": wall}
        if callback.history:
            summary["last_evaluation"] = callback.history[-1]
        checkpoints.atomic_write_text(run_dir / rundir.SUMMARY, json.dumps(summary, indent=1))
    print(f"trained {model.num_timesteps} steps in {wall:.0f} s -> {run_dir}")
    if "last_evaluation" in summary:
        ev = summary["last_evaluation"]
        print(
            f"last evaluation: score {ev['score']:.4g} (adaptive law {ev['adaptive_score']:.4g}, "
            f"ratio {ev['relative']:.3f})"
        )
    return run_dir


class RunExists(RuntimeError):
    """The run directory holds a run that this command may not overwrite or resume."""


def explicit_flags(argv: list[str] | None) -> dict:
    """The flags given on the command line (not their defaults), as ``{dest: value}``."""
    parser = build_parser()
    for action in parser._actions:
        action.default = argparse.SUPPRESS
    return vars(parser.parse_args(argv))


def resume_config(args: argparse.Namespace, argv: list[str] | None) -> dict:
    """The stored config of the run in ``--resume``; a flag that contradicts it is refused
    (a resumed run keeps every setting it started with)."""
    from agents.config import parse_overrides
    from agents.rundir import read_run_config

    config = read_run_config(args.resume)
    conflicts = []
    for dest, value in explicit_flags(argv).items():
        flag = "--" + dest.replace("_", "-")
        if dest in ("resume", "no_progress"):
            continue
        if dest == "force":
            conflicts.append("--force (a resumed run is continued; to start over, drop --resume)")
        elif dest == "out":
            if Path(value).resolve() != Path(args.resume).resolve():
                conflicts.append(f"--out {value} (the run is {args.resume})")
        elif dest == "hp":
            for key, given in parse_overrides(config["algo"], value).items():
                if config["hyperparameters"].get(key) != given:
                    conflicts.append(f"--hp {key}={given} (the run has {config['hyperparameters'].get(key)})")
        elif dest == "recipe":
            if bool(config.get("recipe")) != value:
                conflicts.append(
                    f"{'--recipe' if value else '--no-recipe'} (the run was "
                    f"{'started from ' + config['recipe'] if config.get('recipe') else 'not started from a recipe'})"
                )
        elif dest == "env_kwargs":
            if json.loads(value) != config["env_kwargs"]:
                conflicts.append(f"--env-kwargs {value} (the run has {json.dumps(config['env_kwargs'])})")
        elif dest in config and config[dest] != value:
            conflicts.append(f"{flag} {value} (the run has {config[dest]})")
    if conflicts:
        raise ValueError(
            f"--resume {args.resume} keeps the run's settings (its config.json); these flags "
            f"contradict them: {'; '.join(conflicts)}"
        )
    config["out"] = args.resume
    config["progress_bar"] = not args.no_progress
    return config


def main(argv: list[str] | None = None) -> None:
    from riser_gym.extras import MissingExtra, require

    args = parse_args(argv)
    try:
        require("rl", what="train.py")
    except MissingExtra as error:
        _fail(str(error))
    from agents.checkpoints import RunLocked

    if args.resume is not None:
        try:
            config = resume_config(args, argv)
        except ValueError as error:
            _fail(str(error))
    else:
        config = validate(args, apply_recipe(args, argv) if args.recipe else None)
    try:
        built = build(config)
    except (ValueError, TypeError) as error:  # a setting that SB3 or the env refuses
        _fail(f"invalid setting: {error}")
    try:
        train(config, resume=args.resume is not None, force=args.force, built=built)
    except (RunLocked, RunExists) as error:
        _fail(str(error))
    except OSError as error:  # a read-only or full disk, a path that is a file, ...
        _fail(f"cannot write the run directory {config['out']}: {error}")


if __name__ == "__main__":
    main()
