"""How much the decision interval costs: the tuned PD and the adaptive law with each action held
for k control periods (``agents.factory.ActionRepeatPolicy``, as an agent trained with
``--action-repeat k`` acts), or ramped in over them (``--action-ramp``), and the PPO runs of the
decision-interval study, on the held-out seeds 20000-20019.
Writes ``results/studies/decision_interval/tuned_pd_held.md``.

    python results/studies/decision_interval/decision_interval.py [run_dir ...]
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT))

from agents.evaluation import run_episodes  # noqa: E402
from agents.factory import POLICY_NAMES, ActionRepeatPolicy, load_policy, make_vec_env  # noqa: E402

TASKS = ("RiserVessel3D-v1", "RiserVessel3DRandom-v1")
EPISODES, SEED = 20, 20_000
REPEATS = (1, 2, 5, 10)


def held_law(name: str, env_id: str, repeat: int, ramp: bool = False) -> float:
    venv = make_vec_env(env_id, EPISODES)
    law = POLICY_NAMES[name].from_env(venv)
    metrics, _ = run_episodes(ActionRepeatPolicy(law, repeat, ramp) if repeat > 1 else law, venv, SEED)
    return float(np.mean(metrics["score"]))


def main(runs: list[str]) -> None:
    lines = ["| policy | decision interval | " + " | ".join(f"`{t}`" for t in TASKS) + " |", "|---|---|---|---|"]
    for name in ("pd", "adaptive"):
        for repeat in REPEATS:
            scores = [held_law(name, env_id, repeat) for env_id in TASKS]
            lines.append(f"| {name}, held | {0.1 * repeat:.1f} s | " + " | ".join(f"{s:.1f}" for s in scores) + " |")
        for repeat in REPEATS[1:]:
            scores = [held_law(name, env_id, repeat, ramp=True) for env_id in TASKS]
            lines.append(f"| {name}, ramped | {0.1 * repeat:.1f} s | " + " | ".join(f"{s:.1f}" for s in scores) + " |")
    for run in runs:
        env_id = next(t for t in TASKS if Path(run).name.startswith(t + "_"))
        policy, venv = load_policy(run, env_id, EPISODES)
        metrics, _ = run_episodes(policy, venv, SEED)
        repeat = getattr(policy, "repeat", 1)
        name = Path(run).name + (" (ramped)" if getattr(policy, "ramp", False) else "")
        cells = [f"{np.mean(metrics['score']):.1f}" if t == env_id else "-" for t in TASKS]
        lines.append(f"| {name} | {0.1 * repeat:.1f} s | " + " | ".join(cells) + " |")
    table = "\n".join(lines)
    out = ROOT / "results" / "studies" / "decision_interval" / "tuned_pd_held.md"
    out.write_text(
        f"Mean score over {EPISODES} held-out episodes (seeds {SEED}-{SEED + EPISODES - 1}); "
        f"`python results/studies/decision_interval/decision_interval.py {' '.join(runs)}`.\n\n{table}\n"
    )
    print(table)


if __name__ == "__main__":
    main(sys.argv[1:])
