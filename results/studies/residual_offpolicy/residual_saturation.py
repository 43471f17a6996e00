"""How hard a residual agent pushes: the mean |c| of its deterministic residual action ``c`` (in
units of ``alpha`` times the force limits, per axis p, q, r), the share of steps with |c| > 0.9
(at its bounds) and the mean |c_k - c_{k-1}|, over seeded episodes of a task.

    python results/studies/residual_offpolicy/residual_saturation.py <env id> <first seed> <episodes> <run or model> ...
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[3]))

import riser_gym  # noqa: E402, F401  (registers the tasks)
from agents.factory import load_policy, model_files, read_run_config  # noqa: E402


def residual_actions(policy, venv, seed: int, steps: int) -> np.ndarray:
    """The residual actions, shape (steps, envs, 3), of one batch of episodes of ``steps`` steps
    (the task's time limit; an episode that crashes earlier restarts and the actions after the
    restart are kept)."""
    venv.seed(seed)
    obs = venv.reset()
    actions = []
    for _ in range(steps):
        action, _ = policy.predict(obs, deterministic=True)
        actions.append(np.asarray(action, dtype=float))
        obs, _, _, _ = venv.step(action)
    return np.stack(actions)


def _axes(values) -> str:
    return ", ".join(f"{x:.2f}" for x in values)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("env")
    parser.add_argument("seed", type=int)
    parser.add_argument("episodes", type=int)
    parser.add_argument("policies", nargs="+")
    args = parser.parse_args(argv)
    print("| policy | mean abs c (p, q, r) | share at the bounds (p, q, r) | mean abs change per step |")
    print("|---|---|---|---|")
    for name in args.policies:
        run_dir, _, _ = model_files(name)
        if not read_run_config(run_dir)["residual"]:
            raise SystemExit(f"{name}: not a residual agent")
        policy, venv = load_policy(name, args.env, args.episodes)
        actions = residual_actions(policy, venv, args.seed, gym.spec(args.env).max_episode_steps)
        c, change = np.abs(actions), np.abs(np.diff(actions, axis=0)).mean()
        print(f"| {name} | {_axes(c.mean((0, 1)))} | {_axes((c > 0.9).mean((0, 1)))} | {change:.3f} |")


if __name__ == "__main__":
    main()
