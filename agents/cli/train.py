"""Train an SB3 agent on a riser task, with checkpoints, resume and periodic evaluation
against the paper's adaptive law.

    python train.py --algo ppo --env RiserVessel3DRandom-v1 --no-residual   # the recipe, a quick budget
    python train.py --algo ppo --env RiserVessel3DRandom-v1 --no-residual --recipe   # the whole recipe
    python train.py --resume runs/ppo-RiserVessel3DRandom-v1-s0                  # continue a run

Every setting the command does not give comes from the recipe of the algorithm for the task
(``agents/hyperparams/<algo>.yml``; a residual agent: the entry of the task's residual id), except
the budget, ``--timesteps`` (default 30000, minutes on two cores; ``--recipe`` takes the recipe's
budget too); ``--no-recipe`` takes none (SB3's hyperparameters). The output says which recipe,
and ``config.json`` records it (``recipe``). This module maps the command line onto a
:class:`agents.run.RunConfig` and hands it to the engine (:mod:`agents.engine`).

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
import sys
from pathlib import Path

from agents.cli import parse_env_kwargs
from agents.run import RunConfig
from agents.rundir import CONFIG
from baselines.residual import BASE_LAWS

#: Baselines a residual agent can correct (the one name table; importing it loads no controller,
#: so ``--help`` stays light).
BASE_NAMES = list(BASE_LAWS)
#: The defaults of the run's settings (written once, in :class:`RunConfig`).
DEFAULTS = RunConfig()


def build_parser() -> argparse.ArgumentParser:
    from agents.config import ALGORITHMS

    d = DEFAULTS
    recipe = "the recipe's, else"
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter, allow_abbrev=False
    )
    parser.add_argument("--algo", default=d.algo, choices=sorted(ALGORITHMS), help=f"SB3 algorithm (default: {d.algo})")
    parser.add_argument("--env", default=d.env, help=f"registered task id (default: {d.env})")
    parser.add_argument(
        "--residual",
        action=argparse.BooleanOptionalAction,
        default=d.residual,
        help="learn a correction on top of the adaptive law (default: on)",
    )
    parser.add_argument(
        "--alpha",
        type=float,
        default=d.alpha,
        help=f"residual size, a fraction of the force limits, in [0, 1] (default: {recipe} {d.alpha})",
    )
    parser.add_argument(
        "--base",
        default=d.base,
        choices=BASE_NAMES,
        help=f"the baseline the residual corrects (default: {recipe} {d.base}, the paper's law)",
    )
    parser.add_argument(
        "--smoothing",
        type=float,
        default=d.smoothing,
        help=f"low-pass factor in [0, 1) of the residual correction (default: {recipe} {d.smoothing:g}, none)",
    )
    parser.add_argument(
        "--normalize",
        action=argparse.BooleanOptionalAction,
        default=d.normalize,
        help=f"running normalisation of the agent's observations (default: {recipe} off)",
    )
    parser.add_argument(
        "--normalize-reward",
        action=argparse.BooleanOptionalAction,
        default=d.normalize_reward,
        help="scale the reward by a running estimate of the return's std while training "
        f"(VecNormalize); evaluation always scores the raw reward (default: {recipe} off)",
    )
    parser.add_argument(
        "--rate-penalty",
        type=float,
        default=d.rate_penalty,
        help="charge the rate cost this many times (>= 0) in the reward the agent learns from, while "
        f"training only: a smoothness regulariser; evaluation always scores the task (default: {d.rate_penalty:g}, "
        "the task's)",
    )
    parser.add_argument(
        "--zero-init",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="zero the action head, so that the untrained agent's action is 0: the base law for a "
        "residual agent, zero control (which never crashes) from scratch "
        "(default: on with a recipe; with --no-recipe, on for residual agents)",
    )
    parser.add_argument(
        "--critic-warmup",
        type=int,
        default=None,
        metavar="STEPS",
        help="env steps at the start in which only the critic learns, the actor frozen (PPO, recurrent PPO) "
        "(default: a residual run with a recipe its first 4 rollouts, else 0)",
    )
    parser.add_argument(
        "--evaluate-start",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="evaluate the untrained policy at step 0 as a candidate of model selection: a residual run's "
        "selected model is then never worse than its base law on the validation episodes (default: on for "
        "residual runs)",
    )
    parser.add_argument(
        "--action-repeat",
        type=int,
        default=d.action_repeat,
        help="control periods (0.1 s each) an action is held for by the agent while training; "
        f"the score stays the 0.1 s task's (default: {recipe} {d.action_repeat})",
    )
    parser.add_argument(
        "--action-ramp",
        action=argparse.BooleanOptionalAction,
        default=d.action_ramp,
        help="with --action-repeat k: ramp each action in from the previous one over its k periods "
        f"(a first-order hold) instead of holding it; evaluation acts alike (default: {recipe} off)",
    )
    parser.add_argument(
        "--action-scale",
        type=float,
        default=d.action_scale,
        help="from scratch: the agent's unit action is this fraction, in (0, 1], of the force limits "
        f"(the task and its score unchanged; default: {recipe} {d.action_scale:g})",
    )
    parser.add_argument(
        "--history", type=int, default=d.history, help=f"observations stacked for the agent (default: {recipe} 1)"
    )
    parser.add_argument(
        "--previous-action",
        action=argparse.BooleanOptionalAction,
        default=d.previous_action,
        help=f"append the agent's previous action to its observation: the rate cost depends on it (default: {recipe} "
        "off)",
    )
    parser.add_argument(
        "--privileged-critic",
        action=argparse.BooleanOptionalAction,
        default=d.privileged_critic,
        help="the critic sees the simulator's true state in training, the actor only the sensors (ppo, sac; "
        f"agents/privileged.py; default: {recipe} off)",
    )
    parser.add_argument(
        "--timesteps",
        type=int,
        default=d.timesteps,
        help=f"total env steps (default: {d.timesteps}, a quick run; with --recipe the recipe's budget)",
    )
    parser.add_argument("--seed", type=int, default=d.seed, help=f"training seed, in [0, 10000) (default: {d.seed})")
    parser.add_argument(
        "--n-envs", type=int, default=d.n_envs, help=f"parallel envs in the batch (default: {recipe} {d.n_envs})"
    )
    parser.add_argument("--out", default=None, help="run directory (default: runs/<algo>[-residual]-<env>-s<seed>)")
    parser.add_argument("--resume", default=None, metavar="RUN_DIR", help="continue the run in RUN_DIR")
    parser.add_argument(
        "--eval-freq", type=int, default=d.eval_freq, help=f"env steps between evaluations (default: {d.eval_freq})"
    )
    parser.add_argument(
        "--eval-episodes",
        type=int,
        default=d.eval_episodes,
        help=f"episodes per evaluation (default: {d.eval_episodes})",
    )
    parser.add_argument("--eval-seed", type=int, default=d.eval_seed, help="first evaluation seed")
    parser.add_argument("--checkpoint-freq", type=int, default=d.checkpoint_freq, help="env steps between checkpoints")
    parser.add_argument(
        "--hp",
        nargs="*",
        default=[],
        metavar="KEY=VALUE",
        help="override hyperparameters (agents/config.py names them), e.g. --hp learning_rate=1e-3",
    )
    parser.add_argument(
        "--recipe",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="--recipe: the whole recipe of the algorithm for this task, its budget too "
        "(agents/hyperparams/<algo>.yml, rl-zoo3's format; a residual agent: the residual id's entry); "
        "--no-recipe: none, SB3's hyperparameters (default: the recipe's settings and hyperparameters, "
        "the --timesteps budget)",
    )
    parser.add_argument(
        "--env-kwargs",
        default="{}",
        help="JSON dict of env keyword arguments (a suite task trains on its training split: split 'test' is "
        "refused, it is held out for evaluate.py)",
    )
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


def given_flags(parser: argparse.ArgumentParser, args: argparse.Namespace, argv: list[str]) -> dict:
    """``{dest: value}`` of the flags written on the command line (not their defaults); the
    parser takes no abbreviations, so each is one of its option strings."""
    given = {}
    for token in argv:
        action = parser._option_string_actions.get(token.split("=", 1)[0]) if token.startswith("--") else None
        if action is not None and action.dest != "help":
            given[action.dest] = getattr(args, action.dest)
    return given


#: Flags that are not run settings.
_NOT_SETTINGS = ("resume", "no_progress", "force", "hp", "env_kwargs")


def run_config(given: dict) -> RunConfig:
    """The run of a new command's given flags (:meth:`RunConfig.from_settings`), checked."""
    settings = {dest: value for dest, value in given.items() if dest not in _NOT_SETTINGS}
    settings["env_kwargs"] = parse_env_kwargs(given.get("env_kwargs", "{}"))
    if "env_kwargs" not in given:
        del settings["env_kwargs"]
    settings["progress_bar"] = not given.get("no_progress", False)
    config = RunConfig.from_settings(settings, given.get("hp", []))
    config.check()
    return config


def check_out(config: RunConfig, force: bool) -> None:
    """The run directory may receive this new run (else a ``ValueError``)."""
    from agents.rundir import RunDir, RunExists

    out = config.run_dir
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out} is a file, not a directory")
    if (out / CONFIG).exists() and not force:
        raise ValueError(f"{out} already holds a run: use --resume {out} to continue it, or --force to overwrite")
    if force:
        try:
            RunDir(out).check_force()
        except RunExists as error:
            raise ValueError(str(error)) from None


def resume_config(resume: str, given: dict) -> RunConfig:
    """The stored run in ``resume``; a flag that contradicts it is refused (a resumed run keeps
    every setting it started with)."""
    from agents.config import parse_overrides

    config = RunConfig.load(resume)
    stored = config.to_dict()
    conflicts = []
    for dest, value in given.items():
        if dest in ("resume", "no_progress"):
            continue
        if dest == "force":
            conflicts.append("--force (a resumed run is continued; to start over, drop --resume)")
        elif dest == "out":
            if Path(value).resolve() != Path(resume).resolve():
                conflicts.append(f"--out {value} (the run is {resume})")
        elif dest == "hp":
            for key, wanted in parse_overrides(config.algo, value).items():
                if config.hyperparameters.get(key) != wanted:
                    conflicts.append(f"--hp {key}={wanted} (the run has {config.hyperparameters.get(key)})")
        elif dest == "recipe":
            if bool(config.recipe) != bool(value):
                was = f"started from {config.recipe}" if config.recipe else "not started from a recipe"
                conflicts.append(f"{'--recipe' if value else '--no-recipe'} (the run was {was})")
        elif dest == "env_kwargs":
            if json.loads(value) != config.env_kwargs:
                conflicts.append(f"--env-kwargs {value} (the run has {json.dumps(config.env_kwargs)})")
        elif dest in stored and stored[dest] != value:
            conflicts.append(f"--{dest.replace('_', '-')} {value} (the run has {stored[dest]})")
    if conflicts:
        raise ValueError(
            f"--resume {resume} keeps the run's settings (its config.json); these flags "
            f"contradict them: {'; '.join(conflicts)}"
        )
    return config.replace(out=resume, progress_bar=not given.get("no_progress", False))


def _describe(config: RunConfig, whole_recipe: bool) -> str:
    if config.recipe is None:
        return "no recipe: SB3's hyperparameters and the defaults of agents/run.py"
    budget = (
        "its budget too" if whole_recipe else f"the budget --timesteps {config.timesteps} (--recipe for the recipe's)"
    )
    return f"recipe {config.recipe}: its settings and hyperparameters, {budget}"


def main(argv: list[str] | None = None) -> None:
    from riser_gym.extras import MissingExtra, require

    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        require("rl", what="train.py")
    except MissingExtra as error:
        _fail(str(error))
    from agents import engine
    from agents.checkpoints import RunLocked

    given = given_flags(parser, args, argv)
    resume = args.resume is not None
    try:
        if resume:
            config = resume_config(args.resume, given)
        else:
            config = run_config(given)
            check_out(config, args.force)
    except ValueError as error:
        _fail(str(error))
    if not resume:
        print(f"train.py: {_describe(config, args.recipe is True)}")
    try:
        built = engine.build(config, fresh_model=not resume)
    except (ValueError, TypeError) as error:  # a setting that SB3 or the env refuses
        _fail(f"invalid setting: {error}")
    try:
        engine.train(config, resume=resume, force=args.force, built=built)
    except (RunLocked, engine.RunExists) as error:
        _fail(str(error))
    except OSError as error:  # a read-only or full disk, a path that is a file, ...
        _fail(f"cannot write the run directory {config.run_dir}: {error}")


if __name__ == "__main__":
    main()
