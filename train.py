"""Train an SB3 agent on a riser task, with checkpoints, resume and periodic evaluation
against the paper's adaptive law.

    python train.py --algo sac --env RiserVessel3D-v1 --residual --timesteps 200000 --seed 0 \
        --n-envs 8 --out runs/sac-residual
    python train.py --resume runs/sac-residual        # continue an interrupted run

The run directory holds ``config.json`` (every setting, the resolved hyperparameters and the
package versions: enough to repeat the run), ``checkpoints/`` (model and replay buffer every
``--checkpoint-freq`` steps), ``best_model.zip`` (best periodic evaluation),
``final_model.zip``, ``evaluations.json`` and TensorBoard logs in ``tb/``.
"""

from __future__ import annotations

import argparse
import copy
import json
import re
import sys
import time
from pathlib import Path

import numpy as np

#: Baselines a residual agent can correct (``agents.factory.POLICY_NAMES``; kept here so that
#: ``--help`` needs no heavy import).
BASE_NAMES = ["adaptive", "adaptive_pd", "pd", "sgn", "zero", "lqg", "adaptive_kf", "sgn_kf", "pd_kf"]

DEFAULT_EVAL_SEED = 10_000  # evaluation seeds seed..seed+k never overlap training seeds (< 10_000)


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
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
    parser.add_argument("--base", default="adaptive", choices=BASE_NAMES,
                        help="the baseline the residual corrects (default: adaptive, the paper's law)")  # fmt: skip
    parser.add_argument("--smoothing", type=float, default=0.0,
                        help="low-pass factor in [0, 1) of the residual correction (default: 0, none)")  # fmt: skip
    parser.add_argument("--normalize", action=argparse.BooleanOptionalAction, default=False,
                        help="running normalisation of the agent's observations (default: off)")  # fmt: skip
    parser.add_argument("--normalize-reward", action=argparse.BooleanOptionalAction, default=False,
                        help="scale the reward by a running estimate of the return's std while training "
                             "(VecNormalize); evaluation always scores the raw reward (default: off)")  # fmt: skip
    parser.add_argument("--zero-init", action=argparse.BooleanOptionalAction, default=None,
                        help="zero the action head, so that the untrained agent's action is 0: the base law for a "
                             "residual agent, zero control (which never crashes) from scratch "
                             "(default: on for residual agents, off from scratch)")  # fmt: skip
    parser.add_argument("--action-repeat", type=int, default=1,
                        help="control periods (0.1 s each) an action is held for by the agent while training; "
                             "the score stays the 0.1 s task's (default: 1)")  # fmt: skip
    parser.add_argument("--history", type=int, default=1, help="observations stacked for the agent (default: 1)")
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
    parser.add_argument("--env-kwargs", default="{}", help="JSON dict of env keyword arguments")
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    parser.add_argument("--force", action="store_true",
                        help="start over in a run directory that holds a run: its run files (config, "
                             "checkpoints, evaluations, models, logs) are deleted first")  # fmt: skip
    return parser.parse_args(argv)


def _fail(message: str) -> None:
    print(f"train.py: error: {message}", file=sys.stderr)
    raise SystemExit(2)


def validate(args: argparse.Namespace) -> dict:
    """Check every setting before any work starts; return the run's config dict."""
    from agents.config import RESIDUAL_ALPHA, default_hyperparameters, parse_overrides
    from agents.factory import check_env_id

    try:
        check_env_id(args.env)
        overrides = parse_overrides(args.algo, args.hp)
        env_kwargs = json.loads(args.env_kwargs)
    except ValueError as error:  # json.JSONDecodeError is a ValueError
        _fail(str(error))
    if not isinstance(env_kwargs, dict):
        _fail(f"--env-kwargs must be a JSON object, got {args.env_kwargs!r}")
    if args.alpha is None:
        args.alpha = RESIDUAL_ALPHA[args.algo]
    checks = [
        (args.timesteps >= 1, f"--timesteps must be >= 1, got {args.timesteps}"),
        (args.n_envs >= 1, f"--n-envs must be >= 1, got {args.n_envs}"),
        (0 <= args.seed < DEFAULT_EVAL_SEED, f"--seed must be in [0, {DEFAULT_EVAL_SEED}), got {args.seed}"),
        (0.0 <= args.alpha <= 1.0, f"--alpha must be in [0, 1], got {args.alpha}"),
        (0.0 <= args.smoothing < 1.0, f"--smoothing must be in [0, 1), got {args.smoothing}"),
        (args.history >= 1, f"--history must be >= 1, got {args.history}"),
        (args.action_repeat >= 1, f"--action-repeat must be >= 1, got {args.action_repeat}"),
        (args.action_repeat == 1 or not args.residual,
         "--action-repeat needs --no-residual (a residual's base law acts every period)"),
        (args.eval_freq >= 1 and args.checkpoint_freq >= 1, "--eval-freq and --checkpoint-freq must be >= 1"),
        (args.eval_episodes >= 1, f"--eval-episodes must be >= 1, got {args.eval_episodes}"),
    ]
    for ok, message in checks:
        if not ok:
            _fail(message)
    hyperparameters = default_hyperparameters(args.algo, args.env)
    hyperparameters.update(overrides)
    out = args.out or f"runs/{args.algo}{'-residual' if args.residual else ''}-{args.env}-s{args.seed}"
    if (Path(out) / "config.json").exists() and not args.force:
        _fail(f"{out} already holds a run: use --resume {out} to continue it, or --force to overwrite")
    return {
        "algo": args.algo, "env": args.env, "residual": args.residual, "alpha": args.alpha,
        "history": args.history, "normalize": args.normalize, "normalize_reward": args.normalize_reward,
        "action_repeat": args.action_repeat,
        "zero_init": args.residual if args.zero_init is None else args.zero_init,
        "smoothing": args.smoothing, "base": args.base,
        "timesteps": args.timesteps, "seed": args.seed,
        "n_envs": args.n_envs,
        "out": out, "eval_freq": args.eval_freq, "eval_episodes": args.eval_episodes,
        "eval_seed": args.eval_seed, "checkpoint_freq": args.checkpoint_freq,
        "hyperparameters": hyperparameters, "env_kwargs": env_kwargs,
        "progress_bar": not args.no_progress,
    }  # fmt: skip


def versions() -> dict:
    import gymnasium
    import stable_baselines3
    import torch

    import riser_gym

    return {
        "riser_gym": riser_gym.__version__, "stable_baselines3": stable_baselines3.__version__,
        "gymnasium": gymnasium.__version__, "torch": torch.__version__, "numpy": np.__version__,
        "python": sys.version.split()[0],
    }  # fmt: skip


def latest_checkpoint(run_dir: Path) -> tuple[Path | None, int]:
    best, steps = None, -1
    for path in (run_dir / "checkpoints").glob("rl_model_*_steps.zip"):
        match = re.fullmatch(r"rl_model_(\d+)_steps\.zip", path.name)
        if match and int(match.group(1)) > steps:
            best, steps = path, int(match.group(1))
    return best, steps


def make_callbacks(config: dict, run_dir: Path):
    from stable_baselines3.common.callbacks import BaseCallback, CheckpointCallback
    from stable_baselines3.common.vec_env import unwrap_vec_normalize

    from agents.evaluation import run_episodes
    from agents.factory import POLICY_NAMES, ActionRepeatPolicy, make_vec_env

    n_envs = config["n_envs"]
    checkpoint = CheckpointCallback(
        save_freq=max(1, config["checkpoint_freq"] // n_envs), save_path=str(run_dir / "checkpoints"),
        save_replay_buffer=config["algo"] in ("sac", "td3"), save_vecnormalize=True,
    )  # fmt: skip

    class BaselineEval(BaseCallback):
        """Every ``eval_freq`` steps: score the agent on fixed seeds next to the adaptive law,
        log both to TensorBoard, keep the best model."""

        def __init__(self) -> None:
            super().__init__()
            self.log_path = run_dir / "evaluations.json"
            self.history = json.loads(self.log_path.read_text()) if self.log_path.exists() else []
            self.best = min((h["score"] for h in self.history), default=np.inf)
            self.next_eval = config["eval_freq"]
            self.baseline_score = None

        def _evaluate(self) -> None:
            k = config["eval_episodes"]
            kwargs = dict(env_kwargs=config["env_kwargs"])
            if self.baseline_score is None:
                venv = make_vec_env(config["env"], k, **kwargs)
                metrics, _ = run_episodes(POLICY_NAMES["adaptive"].from_env(venv), venv, config["eval_seed"])
                self.baseline_score = float(np.mean(metrics["score"]))
            venv = make_vec_env(config["env"], k, residual=config["residual"], alpha=config["alpha"],
                                history=config["history"], normalize=config["normalize"],
                                smoothing=config.get("smoothing", 0.0), base=config.get("base", "adaptive"),
                                **kwargs)  # fmt: skip
            training_norm = self.model.get_vec_normalize_env()
            if training_norm is not None and config["normalize"]:  # evaluate with the statistics learnt so far
                eval_norm = unwrap_vec_normalize(venv)
                eval_norm.obs_rms = copy.deepcopy(training_norm.obs_rms)
                eval_norm.training = False
            repeat = config.get("action_repeat", 1)
            policy = ActionRepeatPolicy(self.model, repeat) if repeat > 1 else self.model
            metrics, _ = run_episodes(policy, venv, config["eval_seed"])
            score = float(np.mean(metrics["score"]))
            relative = score / self.baseline_score
            self.logger.record("eval/score", score)
            self.logger.record("eval/adaptive_score", self.baseline_score)
            self.logger.record("eval/score_relative_to_adaptive", relative)
            self.history.append({"timesteps": int(self.num_timesteps), "score": score,
                                 "adaptive_score": self.baseline_score, "relative": relative})  # fmt: skip
            if score < self.best:
                self.best = score
                self.model.save(run_dir / "best_model.zip")
                if training_norm is not None:
                    training_norm.save(run_dir / "best_vecnormalize.pkl")
            self.log_path.write_text(json.dumps(self.history, indent=1))

        def _on_step(self) -> bool:
            if self.num_timesteps >= self.next_eval:
                self.next_eval = (self.num_timesteps // config["eval_freq"] + 1) * config["eval_freq"]
                self._evaluate()
            return True

        def _on_training_end(self) -> None:
            if not self.history or self.history[-1]["timesteps"] != self.num_timesteps:
                self._evaluate()

    return [checkpoint, BaselineEval()]


#: What a run directory holds (``train``); ``--force`` deletes these and nothing else, so that a
#: new run never inherits an old run's evaluations, best model or checkpoints.
RUN_FILES = ("config.json", "evaluations.json", "summary.json", "best_model.zip", "final_model.zip",
             "best_vecnormalize.pkl", "vecnormalize.pkl")  # fmt: skip
RUN_DIRS = ("checkpoints", "tb")


def clear_run(run_dir: Path) -> None:
    """Delete a previous run's files from ``run_dir`` (only those :data:`RUN_FILES`, :data:`RUN_DIRS`)."""
    import shutil

    for name in RUN_FILES:
        (run_dir / name).unlink(missing_ok=True)
    for name in RUN_DIRS:
        if (run_dir / name).is_dir():
            shutil.rmtree(run_dir / name)


def train(config: dict, resume: bool = False) -> Path:
    from stable_baselines3.common.vec_env import unwrap_vec_normalize

    from agents.factory import ALGORITHM_CLASSES, make_model, make_vec_env

    run_dir = Path(config["out"])
    run_dir.mkdir(parents=True, exist_ok=True)
    checkpoint, done_steps = latest_checkpoint(run_dir) if resume else (None, 0)
    stats = run_dir / "checkpoints" / f"rl_model_vecnormalize_{done_steps}_steps.pkl"
    venv = make_vec_env(config["env"], config["n_envs"], config["env_kwargs"], residual=config["residual"],
                        alpha=config["alpha"], history=config["history"], normalize=config.get("normalize", False),
                        normalize_reward=config.get("normalize_reward", False),
                        action_repeat=config.get("action_repeat", 1), monitor=True,
                        gamma=config["hyperparameters"].get("gamma", 0.99),
                        smoothing=config.get("smoothing", 0.0), base=config.get("base", "adaptive"),
                        normalize_stats=stats if checkpoint is not None and stats.exists() else None)  # fmt: skip
    norm = unwrap_vec_normalize(venv)
    if norm is not None:
        norm.training = True  # statistics keep updating while training, also after a resume
    venv.seed(config["seed"])
    if checkpoint is not None:
        model = ALGORITHM_CLASSES[config["algo"]].load(checkpoint, env=venv, device="cpu",
                                                       tensorboard_log=str(run_dir / "tb"))  # fmt: skip
        buffer = run_dir / "checkpoints" / f"rl_model_replay_buffer_{done_steps}_steps.pkl"
        if buffer.exists():
            model.load_replay_buffer(buffer)
        print(f"resuming {run_dir} from step {model.num_timesteps} ({checkpoint.name})")
    else:
        if resume:
            print(f"no checkpoint in {run_dir}: starting from scratch")
        model = make_model(config["algo"], venv, config["hyperparameters"], config["seed"], str(run_dir / "tb"),
                           zero_init=config.get("zero_init", config["residual"]))  # fmt: skip
        config = {**config, "versions": versions(), "command": " ".join(sys.argv)}
        (run_dir / "config.json").write_text(json.dumps(config, indent=1))
    remaining = config["timesteps"] - model.num_timesteps
    start = time.perf_counter()
    if remaining > 0:
        model.learn(total_timesteps=remaining, callback=make_callbacks(config, run_dir),
                    reset_num_timesteps=checkpoint is None, progress_bar=config["progress_bar"],
                    tb_log_name="run")  # fmt: skip
    model.save(run_dir / "final_model.zip")
    if norm is not None:
        norm.save(run_dir / "vecnormalize.pkl")
    wall = time.perf_counter() - start
    summary = {"timesteps": int(model.num_timesteps), "wall_s_this_session": wall}
    evaluations = run_dir / "evaluations.json"
    if evaluations.exists():
        summary["last_evaluation"] = json.loads(evaluations.read_text())[-1]
    (run_dir / "summary.json").write_text(json.dumps(summary, indent=1))
    print(f"trained {model.num_timesteps} steps in {wall:.0f} s -> {run_dir}")
    if "last_evaluation" in summary:
        ev = summary["last_evaluation"]
        print(f"last evaluation: score {ev['score']:.4g} (adaptive law {ev['adaptive_score']:.4g}, "
              f"ratio {ev['relative']:.3f})")  # fmt: skip
    return run_dir


def main(argv: list[str] | None = None) -> None:
    args = parse_args(argv)
    if args.resume is not None:
        from agents.factory import read_run_config

        try:
            config = read_run_config(args.resume)
        except ValueError as error:
            _fail(str(error))
        config["out"] = args.resume
        config["progress_bar"] = not args.no_progress
        train(config, resume=True)
        return
    config = validate(args)
    if args.force and (Path(config["out"]) / "config.json").exists():
        clear_run(Path(config["out"]))
    train(config)


if __name__ == "__main__":
    main()
