"""Test-split costs of zero control, PD with the random task's gains and PD with the suite task's
own gains (``PDController.from_env``), on one suite task:

    python -m results.studies.pd_suite.pd_suite_eval RiserActuatorHard-v1 [more ids] [--episodes 20 --seed 20000]

What ``python evaluate.py --env <id> --env-kwargs '{"split": "test"}' --policies zero pd
--seed 20000 --episodes 20 --no-plots`` does (evaluate.py's scoring loop,
:func:`agents.evaluation.run_episodes`, on the SB3 adapter with the task's registered kwargs and
time limit, env ``i`` seeded ``seed + i``), for a suite id, which evaluate.py does not accept
yet, and with the random preset as a third policy, paired on the same seeds. Prints one
Markdown row per task: mean cost ± 95 % CI half-width, the paired difference tuned - random
and the preset key ``from_env`` took.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

import riser_gym  # noqa: F401  (registers the ids)
from agents.evaluation import run_episodes, summarize
from baselines.base import env_config
from baselines.classical import PD_GAINS, PDController, ZeroController, pd_preset
from riser_gym.envs.sb3 import make_sb3_vec_env


def scores(env_id: str, episodes: int, seed: int) -> dict:
    out = {}
    for name in ("zero", "pd_random", "pd"):
        venv = make_sb3_vec_env(env_id, num_envs=episodes, split="test")
        if name == "zero":
            policy = ZeroController.from_env(venv)
        elif name == "pd_random":
            policy = PDController.from_env(venv, kp=PD_GAINS["random"][0], kd=PD_GAINS["random"][1])
        else:
            policy = PDController.from_env(venv)
            out["preset"] = pd_preset(env_config(venv))
        metrics, _ = run_episodes(policy, venv, seed, trace_env=None)
        venv.close()
        out[name] = metrics["score"]
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("env_ids", nargs="+")
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--seed", type=int, default=20000)
    parser.add_argument("--json", default=None, help="also write the per-episode costs here")
    args = parser.parse_args()
    print("| task | preset | zero | PD random preset | PD tuned | tuned - random (paired) |")
    print("|---|---|---|---|---|---|")
    dump = {}
    for env_id in args.env_ids:
        s = scores(env_id, args.episodes, args.seed)
        cell = {k: summarize(s[k]) for k in ("zero", "pd_random", "pd")}
        diff = summarize(np.asarray(s["pd"]) - np.asarray(s["pd_random"]))
        row = [f"{cell[k]['mean']:.2f} ± {cell[k]['ci95']:.2f}" for k in ("zero", "pd_random", "pd")]
        print(
            f"| {env_id} | {s['preset']} | {' | '.join(row)} | {diff['mean']:+.2f} ± {diff['ci95']:.2f} |", flush=True
        )
        dump[env_id] = {"preset": s["preset"], **{k: np.asarray(s[k]).tolist() for k in ("zero", "pd_random", "pd")}}
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"seed": args.seed, "episodes": args.episodes, "split": "test", "tasks": dump}, f, indent=1)


if __name__ == "__main__":
    main()
