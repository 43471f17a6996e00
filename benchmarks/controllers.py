"""Controller speed: what each model-based baseline costs per control period, beside the env's
own step, on the hard level of the suite scenario it is designed for (the designs of every
task on the random task).

    python benchmarks/controllers.py [--envs 20 64] [--periods 50] [--repeats 3]

For each baseline and batch size it runs the baseline in closed loop on a native vector env of
that size for ``--periods`` control periods (after a warm-up of 5) and times the policy's
``predict`` and the env's ``step`` separately, single-threaded as training runs them
(:func:`agents.threads.single_threaded_learner`: numba, torch and numpy's BLAS on one thread;
``--threads default`` keeps the libraries' own thread pools, which on few cores spin and slow
the env's step after every filter update). Prints milliseconds per period for the whole
batch, the policy's share, and the policy's cost relative to LQG's on the same batch; each
figure is the best of ``--repeats`` runs (the least disturbed by other load on a shared
machine). A residual agent on a base law calls the law every 0.1 s period, so the policy's time
per period sets what 1M env steps of residual training cost: ``1e6 / num_envs`` periods.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np

from baselines.registry import BASELINES
from riser_gym import scenarios
from riser_gym.registration import SUITE_BASE_ID

#: The baselines timed (names of baselines/registry.py), LQG first: every ratio is to it.
TIMED = ("lqg", "pd", "adaptive", "adaptive_kf", "lqg_actuator", "lqg_viv", "lqg_wake", "lqg_faults", "lqg_heave")


def task_of(name: str) -> tuple[str, dict]:
    """``(env id, env kwargs)`` a baseline is timed on: its scenario's hard level, test split."""
    scenario = BASELINES[name].scenario
    if scenario is None:
        return SUITE_BASE_ID, {}
    return scenarios.suite()[scenario]["hard"], {"split": "test"}


def best_seconds(name: str, num_envs: int, periods: int, repeats: int) -> tuple[float, float]:
    """``(policy, env)`` seconds per control period for the batch, each the best of ``repeats``."""
    from agents.factory import load_policy

    env_id, kwargs = task_of(name)
    policy, venv = load_policy(name, env_id, num_envs, kwargs)
    best_policy = best_env = np.inf
    for repeat in range(repeats):
        venv.seed(repeat)
        obs = venv.reset()
        state, start = None, np.ones(num_envs, dtype=bool)
        spent_policy = spent_env = 0.0
        for period in range(5 + periods):
            t0 = time.perf_counter()
            actions, state = policy.predict(obs, state=state, episode_start=start, deterministic=True)
            t1 = time.perf_counter()
            obs, _, dones, _ = venv.step(actions)
            t2 = time.perf_counter()
            start = dones
            if period >= 5:
                spent_policy += t1 - t0
                spent_env += t2 - t1
        best_policy = min(best_policy, spent_policy / periods)
        best_env = min(best_env, spent_env / periods)
    venv.close()
    return best_policy, best_env


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--envs", type=int, nargs="+", default=[20, 64], help="batch sizes (native vector env)")
    parser.add_argument("--periods", type=int, default=50, help="timed control periods per run")
    parser.add_argument("--repeats", type=int, default=3, help="timed runs per figure (best is kept)")
    parser.add_argument(
        "--threads", choices=["training", "default"], default="training", help="one thread as training, or the pools"
    )
    args = parser.parse_args()
    if args.threads == "training":
        from agents.threads import single_threaded_learner

        single_threaded_learner()
    for flag, values in (("--envs", args.envs), ("--periods", [args.periods]), ("--repeats", [args.repeats])):
        if min(values) < 1:
            parser.error(f"{flag} must be >= 1, got {min(values)}")
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores; threads: {args.threads}")
    print(
        f"{'baseline':>12} | {'task':>26} | {'envs':>4} | {'policy ms':>9} | {'env ms':>7} | "
        f"{'policy share':>12} | {'vs LQG':>6} | {'1M steps, policy':>16}"
    )
    for num_envs in args.envs:
        lqg = None
        for name in TIMED:
            policy, env = best_seconds(name, num_envs, args.periods, args.repeats)
            if name == "lqg":
                lqg = policy
            ratio = f"{policy / lqg:5.1f}x" if lqg else "     -"
            million = 1e6 / num_envs * policy / 60
            print(
                f"{name:>12} | {task_of(name)[0]:>26} | {num_envs:>4} | {policy * 1e3:>9.2f} | {env * 1e3:>7.2f} | "
                f"{policy / (policy + env):>11.0%} | {ratio:>6} | {million:>12.1f} min"
            )


if __name__ == "__main__":
    main()
