"""The suite's criterion (issue 34): on every scenario's hard level, switching the scenario's
mechanism off lowers the best design's cost by at least 20 %.

    python -m results.studies.mechanism.criterion [--episodes 8] [--version 2] [--scenarios viv heave ...]

For each scenario, on its hard level's test split (the suite's test seeds from
:data:`riser_gym.protocol.TEST_SEED`), every design of the scenario (LQG and the designs that know
the scenario's model, :func:`baselines.registry.scenario_baselines`), and zero control, is scored as the level is, and
with the mechanism off, all else equal (the plant's and the sensors' draws, the current's mean
drag):

* ``viv``: the wake's lift off (``lift_coefficient = 0``): no vortex shedding, no lock-in; the
  mean drag (and so the mean shape the v2 cost is measured from) stays;
* ``heave``: the tensioner's stiffness 0: the tension stays at its pre-tension;
* ``actuator``: the ideal instantaneous force (``actuator = None``);
* ``sensor_faults``: healthy sensors (``sensor_faults = None``).

The best design is the policy of least mean cost with the mechanism on (zero control included: on
the v2 VIV cost it can be the best); the criterion is
``1 - J_off / J_on >= 0.2`` for it. Writes ``results/studies/mechanism/criterion_v<version>.json``
and prints the table quoted in docs/suite.md. Run under ``nice`` on a shared machine.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from riser_gym import protocol, scenarios
from riser_gym.registration import SUITE_BASE_ID

OUT = Path(__file__).resolve().parent
#: The least relative drop of the best design's cost when the mechanism is switched off.
CRITERION = 0.2
#: The policies scored per scenario: zero control, LQG and the scenario-aware designs (lqg_wake
#: left out: its per-period cost is ten times the others'; docs/baselines.md).
DESIGNS = {
    "viv": ("zero", "lqg", "lqg_viv", "lqg_vibration"),
    "heave": ("zero", "lqg", "lqg_heave"),
    "actuator": ("zero", "lqg", "lqg_actuator", "lqg_actuator_train"),
    "sensor_faults": ("zero", "lqg", "lqg_faults"),
}


def mechanism_off(scenario: str, settings: dict) -> dict:
    """The scenario's settings (a level's kwargs) with its mechanism switched off (module docstring)."""
    out = dict(settings)
    if scenario == "viv":
        out["viv"] = {**settings["viv"], "lift_coefficient": 0.0}
    elif scenario == "heave":
        out["heave"] = {**settings["heave"], "tensioner_stiffness": 0.0}
    elif scenario in ("actuator", "sensor_faults"):
        out[scenario] = None
    else:
        raise ValueError(f"no mechanism switch for scenario {scenario!r}")
    return out


def score(name: str, env_kwargs: dict, episodes: int) -> np.ndarray:
    """Per-episode costs of the policy ``name`` on the random task plus ``env_kwargs``, test seeds."""
    from agents.evaluation import run_episodes
    from agents.factory import load_policy

    policy, venv = load_policy(name, SUITE_BASE_ID, episodes, env_kwargs)
    result, _ = run_episodes(policy, venv, protocol.TEST_SEED)
    venv.close()
    return np.asarray(result["score"], dtype=float)


def measure(scenario: str, version: int, episodes: int, level: str = "hard") -> dict:
    on = scenarios.scenario_kwargs(scenario, level, "test", version)
    off = mechanism_off(scenario, on)
    rows = {}
    for name in DESIGNS[scenario]:
        cost_on, cost_off = score(name, on, episodes), score(name, off, episodes)
        rows[name] = {"on": cost_on.tolist(), "off": cost_off.tolist()}
        print(f"  {scenario} v{version} {name}: on {cost_on.mean():.3f}, off {cost_off.mean():.3f}", flush=True)
    best = min(rows, key=lambda n: np.mean(rows[n]["on"]))
    j_on, j_off = float(np.mean(rows[best]["on"])), float(np.mean(rows[best]["off"]))
    drop = 1.0 - j_off / j_on
    meets = drop >= CRITERION
    return {"level": level, "designs": rows, "best": best, "J_on": j_on, "J_off": j_off, "drop": drop, "meets": meets}


def table(results: dict, version: int) -> str:
    lines = [
        f"| scenario (hard, test split, suite v{version}) | best design | J, mechanism on | J, mechanism off "
        "| drop | meets 20 % |",
        "|---|---|---|---|---|---|",
    ]
    for scenario, r in results.items():
        lines.append(
            f"| {scenario} | {r['best']} | {r['J_on']:.3f} | {r['J_off']:.3f} | {100 * r['drop']:.1f} % | "
            f"{'yes' if r['meets'] else 'no'} |"
        )
    return "\n".join(lines)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=8)
    parser.add_argument("--version", type=int, default=2, choices=scenarios.VERSIONS)
    parser.add_argument("--scenarios", nargs="+", default=list(DESIGNS), choices=list(DESIGNS))
    args = parser.parse_args(argv)
    path = OUT / f"criterion_v{args.version}.json"
    for scenario in args.scenarios:
        measured = measure(scenario, args.version, args.episodes)
        # read again before writing: another run may have recorded another scenario meanwhile
        results = json.loads(path.read_text())["results"] if path.is_file() else {}
        results[scenario] = {**measured, "episodes": args.episodes}
        record = {"seed": protocol.TEST_SEED, "results": results}
        path.write_text(json.dumps(record, indent=1))
    print(table(results, args.version))


if __name__ == "__main__":
    main()
