"""How rough a sea the heave scenario can take: slack troughs against the mechanism's cost.

    python -m results.studies.mechanism.heave_sea [--episodes 20] [--policy lqg] [--no-score] K:HS_LOW:HS_HIGH ...

For each sea ``K:HS_LOW:HS_HIGH`` (the tensioner's stiffness [N/m] and the test split's significant
height range [m]; everything else heave v2 hard's test split), on the suite's test seeds: each
episode's least top tension over its 100 s relative to its pre-tension (``T0 + k_t eta``, negative
where the riser would go slack: the tension is held at 0 there), the episodes that slacken, and
the policy's mean cost with the heave on and with the tensioner's stiffness 0, its crashes, and
the drop ``1 - J_off / J_on`` over all episodes and over the ones that did not crash. Run under
``nice`` on a shared machine; the table of results/studies/mechanism.md ("Heave v2: slack") is its
output.
"""

from __future__ import annotations

import argparse
import copy

import numpy as np

from riser_gym import protocol, registered_kwargs, scenarios
from riser_gym.registration import SUITE_BASE_ID


def sea_kwargs(stiffness: float, low: float, high: float) -> dict:
    kwargs = copy.deepcopy(scenarios.scenario_kwargs("heave", "hard", "test", 2))
    kwargs["heave"].update(tensioner_stiffness=stiffness, significant_height=[low, high])
    return kwargs


def least_tension(kwargs: dict, episodes: int) -> np.ndarray:
    """Per test episode, ``min_t (T0 + k_t eta(t)) / T0`` over the episode (the drawn plant's ``T0``)."""
    from riser_gym.envs import RiserVesselVectorEnv

    vec = RiserVesselVectorEnv(num_envs=episodes, n_elements=20, **{**registered_kwargs(SUITE_BASE_ID), **kwargs})
    vec.reset(seed=protocol.TEST_SEED)
    sim, t = vec.task.sim, np.arange(0.0, 100.0, 0.05)
    k = kwargs["heave"]["tensioner_stiffness"]
    out = []
    for e in range(episodes):
        tension = sim._params[e].T
        out.append(float((tension + k * sim._heave_model[e].heave(t)).min() / tension))
    vec.close()
    return np.array(out)


def score(name: str, kwargs: dict, episodes: int) -> tuple[np.ndarray, np.ndarray]:
    from agents.evaluation import run_episodes
    from agents.factory import load_policy

    policy, venv = load_policy(name, SUITE_BASE_ID, episodes, kwargs)
    result, _ = run_episodes(policy, venv, protocol.TEST_SEED)
    venv.close()
    return np.asarray(result["score"], dtype=float), np.asarray(result["diverged"], dtype=bool)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("seas", nargs="+", help="K:HS_LOW:HS_HIGH, e.g. 7.5e7:10:11")
    parser.add_argument("--episodes", type=int, default=protocol.TEST_EPISODES)
    parser.add_argument("--policy", default="lqg")
    parser.add_argument("--no-score", action="store_true", help="the tensions only (seconds)")
    args = parser.parse_args(argv)
    print(
        "| tensioner [N/m] | Hs [m] | least T / T0 (worst episode) | slack episodes | J on | crashed | J off | drop "
        "| drop, no crash |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for sea in args.seas:
        k, low, high = map(float, sea.split(":"))
        kwargs = sea_kwargs(k, low, high)
        ratios = least_tension(kwargs, args.episodes)
        cells = [
            f"{k:.2g}",
            f"{low:g}-{high:g}",
            f"{ratios.min():.2f}",
            f"{int((ratios <= 0).sum())} of {args.episodes}",
        ]
        if args.no_score:
            cells += ["-"] * 5
        else:
            on, crashed = score(args.policy, kwargs, args.episodes)
            off, _ = score(
                args.policy, {**kwargs, "heave": {**kwargs["heave"], "tensioner_stiffness": 0.0}}, args.episodes
            )
            kept = ~crashed
            cells += [
                f"{on.mean():.2f}",
                str(int(crashed.sum())),
                f"{off.mean():.2f}",
                f"{100 * (1 - off.mean() / on.mean()):.1f} %",
            ]
            cells.append(f"{100 * (1 - off[kept].mean() / on[kept].mean()):.1f} %" if kept.any() else "-")
        print("| " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
