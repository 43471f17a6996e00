"""Documented search of the LQG design knobs on training seeds: ``python -m baselines.tune_lqg``.

The LQG controller (:mod:`baselines.lqg`) takes its model and cost from the env; what is left
to choose are the knobs of :class:`baselines.lqg.LQGDesign`: the effort scale of the design
on the transverse axes and on heave (against saturating the actuators: LQR knows no limits),
and the filter's process noise (the unmodelled force on the vessel and distributed load). The
presets :data:`baselines.lqg.LQG_PRESETS` are this search's results (docs/baselines.md).

Score: the env's episode cost, averaged over the training episodes: one episode of
``RiserVessel3D-v1`` (deterministic) or ``RiserVessel3DRandom-v1`` seeded ``--seeds`` (default
0..15, training seeds of :mod:`riser_gym.protocol` only). Every candidate runs its
episodes in one batched SB3 VecEnv through ``predict`` on the same seeds.

Search: coordinate descent from the default design over the grids of :data:`GRID` (each knob
in turn takes every value of its grid with the others fixed, and keeps the best if it lowers
the score by more than 0.01 %), two passes.
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np

from riser_gym.protocol import check_training_seed

__all__ = ["GRID", "episode_scores", "tune"]

EPISODE_STEPS = 1000
TRAINING_SEEDS = tuple(range(16))
#: The values each knob may take (``effort_pq`` sets the p and q entries of ``effort_scale``,
#: ``effort_r`` the heave entry).
GRID = {
    "effort_pq": (0.1, 0.3, 1.0, 3.0),
    "effort_r": (0.1, 0.3, 1.0, 3.0, 10.0),
    "force_noise": (5e3, 2e4, 8e4, 3.2e5),
    "load_noise": (0.01, 0.05, 0.2, 0.8),
}


def _with(design, knob: str, value: float):
    if knob == "effort_pq":
        return dataclasses.replace(design, effort_scale=(value, value, design.effort_scale[2]))
    if knob == "effort_r":
        return dataclasses.replace(design, effort_scale=(*design.effort_scale[:2], value))
    return dataclasses.replace(design, **{knob: value})


def episode_scores(make_policy, env_id: str, seeds, steps: int = EPISODE_STEPS, **env_kwargs) -> np.ndarray:
    """Episode costs ``(len(seeds),)`` of the policy ``make_policy(venv)`` on ``env_id`` (with
    ``env_kwargs`` over its registered ones; ``inf`` where an episode terminated)."""
    from riser_gym.envs.sb3 import make_sb3_vec_env

    seeds = [int(s) for s in seeds]
    venv = make_sb3_vec_env(env_id, num_envs=len(seeds), max_episode_steps=None, **env_kwargs)
    venv._seeds = list(seeds)  # per-env seeds, read at the next reset (see tune_pd)
    observation = venv.reset()
    policy = make_policy(venv)
    total = np.zeros(len(seeds))
    failed = np.zeros(len(seeds), dtype=bool)
    episode_start = np.ones(len(seeds), dtype=bool)
    for _ in range(steps):
        action, _ = policy.predict(observation, episode_start=episode_start)
        episode_start[:] = False
        observation, reward, done, _ = venv.step(action)
        total -= reward
        failed |= done
    venv.close()
    total[failed] = np.inf
    return total


def tune(env_id: str = "RiserVessel3D-v1", seeds=(0,), passes: int = 2, verbose: bool = True):
    """Run the search; returns ``(design, mean score)``."""
    from baselines.lqg import LQGController, LQGDesign

    start = time.perf_counter()

    def say(text: str) -> None:
        if verbose:
            print(text, flush=True)

    def score(design) -> float:
        try:
            return float(np.mean(episode_scores(lambda v: LQGController.from_env(v, design=design), env_id, seeds)))
        except ValueError as error:  # a design that does not stabilise
            say(f"    refused: {error}")
            return float("inf")

    design = LQGDesign()
    best = score(design)
    say(f"env {env_id}, seeds {list(seeds)}; default design: {best:.4g}")
    for sweep in range(passes):
        for knob, values in GRID.items():
            trials = {value: score(_with(design, knob, value)) for value in values}
            value = min(trials, key=trials.get)
            text = ", ".join(f"{v:g}: {s:.4g}" for v, s in trials.items())
            say(f"  pass {sweep + 1}, {knob}: {text} ({time.perf_counter() - start:.0f} s)")
            if trials[value] < best * (1.0 - 1e-4):
                design, best = _with(design, knob, value), trials[value]
    say(f"done in {time.perf_counter() - start:.0f} s; mean score {best:.4g}")
    say(f"design = {design}")
    return design, best


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="RiserVessel3D-v1", help="registered task id")
    parser.add_argument(
        "--seeds", type=int, nargs="+", default=None, help="training seeds (default: 0 nominal, 0..15 random)"
    )
    parser.add_argument("--passes", type=int, default=2, help="coordinate-descent passes (default: 2)")
    args = parser.parse_args(argv)
    random_task = "Random" in args.env
    seeds = args.seeds if args.seeds is not None else (TRAINING_SEEDS if random_task else (0,))
    try:
        for seed in seeds:
            check_training_seed("--seeds", seed)
    except ValueError as error:
        parser.error(str(error))
    if args.passes < 1:
        parser.error(f"--passes must be >= 1, got {args.passes}")
    tune(args.env, seeds, args.passes)


if __name__ == "__main__":
    main()
