"""What the VIV scenario's cost is made of, for LQG and zero control: the hard level's test split
as it is, with the wake's lift off (``lift_coefficient = 0``: the mean drag alone), and without
the current (``speed = 0``), on the suite's 20 test episodes.

    python -m results.studies.suite_diagnostics.viv_drag [--level hard]

A controller at the boundary can damp the lift's vibration; the mean drag's static deflection along
the riser it can only shift. The numbers are quoted in docs/suite.md.
"""

from __future__ import annotations

import argparse

from riser_gym import protocol, scenarios
from riser_gym.registration import SUITE_BASE_ID

POLICIES = ("lqg", "lqg_viv", "zero")


def variants(level: str) -> dict[str, dict]:
    """The test split's ``viv`` kwargs, and the same with the lift off and with still water."""
    viv = scenarios.scenario_kwargs("viv", level, "test")["viv"]
    return {
        "as it is": viv,
        "lift off (mean drag alone)": {**viv, "lift_coefficient": 0.0},
        "no current": {**viv, "speed": [0.0, 0.0]},
    }


def main(argv=None) -> None:
    from agents.evaluation import run_episodes
    from agents.factory import load_policy

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--level", default="hard", choices=sorted(scenarios.LEVELS))
    args = parser.parse_args(argv)
    print(f"| VIV {args.level}, test split | " + " | ".join(POLICIES) + " |")
    print("|---|" + "---|" * len(POLICIES))
    for label, viv in variants(args.level).items():
        costs = []
        for name in POLICIES:
            policy, venv = load_policy(name, SUITE_BASE_ID, protocol.TEST_EPISODES, {"viv": viv})
            result, _ = run_episodes(policy, venv, protocol.TEST_SEED)
            venv.close()
            costs.append(f"{result['score'].mean():.2f}")
        print(f"| {label} | " + " | ".join(costs) + " |")


if __name__ == "__main__":
    main()
