"""Where a policy's score comes from: the mean of each cost part (displacement, effort, rate,
termination) over seeded episodes, for baselines or trained runs. With ``--ramp``, a run trained
with ``--action-repeat k`` and its action held is evaluated with its actions ramped in over the
k periods instead (``ActionRepeatPolicy(ramp=True)``), the same decisions otherwise.

    python results/studies/decision_interval/cost_parts.py <env id> <first seed> <episodes> [--ramp] <policy> ...
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[3]))

from agents.factory import ActionRepeatPolicy, load_policy  # noqa: E402
from riser_gym.envs.task import COST_KEYS  # noqa: E402


def cost_parts(policy, venv, seed: int) -> dict[str, float]:
    n = venv.num_envs
    venv.seed(seed)
    obs = venv.reset()
    totals = {key: np.zeros(n) for key in COST_KEYS}
    active, start, state = np.ones(n, dtype=bool), np.ones(n, dtype=bool), None
    while active.any():
        actions, state = policy.predict(obs, state=state, episode_start=start, deterministic=True)
        obs, _, dones, infos = venv.step(actions)
        for e in np.flatnonzero(active):
            for key in COST_KEYS:
                totals[key][e] += infos[e][key]
            active[e] &= not dones[e]
        start = dones
    return {key: float(value.mean()) for key, value in totals.items()}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("env")
    parser.add_argument("seed", type=int)
    parser.add_argument("episodes", type=int)
    parser.add_argument("--ramp", action="store_true", help="ramp a held run's actions in instead")
    parser.add_argument("policies", nargs="+")
    args = parser.parse_args(argv)
    print(f"{args.env}, {args.episodes} episodes from seed {args.seed}; mean cost parts")
    for name in args.policies:
        policy, venv = load_policy(name, args.env, args.episodes)
        label = Path(name).name
        if args.ramp and isinstance(policy, ActionRepeatPolicy):
            policy, label = ActionRepeatPolicy(policy.model, policy.repeat, ramp=True), label + " (ramped)"
        parts = cost_parts(policy, venv, args.seed)
        cells = ", ".join(f"{key.replace('_cost', '')} {value:.1f}" for key, value in parts.items())
        print(f"{label}: score {sum(parts.values()):.1f} ({cells})")


if __name__ == "__main__":
    main()
