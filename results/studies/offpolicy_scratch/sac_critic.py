"""Does SAC's critic know what its policy's actions cost? For each complete checkpoint of a SAC
run: roll out the deterministic policy on the run's own training env stack (its reward
normaliser frozen at the checkpoint), and compare the critic's Q(s, a) (the smaller of the twin
critics) with the discounted return that actually followed (same gamma, same normalised reward
scale). Q far above the realised return is over-estimation: the actor climbs it into actions
that crash.

    python results/studies/offpolicy_scratch/sac_critic.py runs/sac_probe/<run> [--episodes 8]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import torch


def rollout(model, venv, gamma: float, episodes: int):
    """(q, g, score, crashed) arrays over every decision of ``episodes`` episodes."""
    from stable_baselines3.common.vec_env import unwrap_vec_normalize

    norm = unwrap_vec_normalize(venv)
    norm.training = False
    n = venv.num_envs
    qs, gs, scores, crashes = [], [], [], []
    while len(scores) < episodes:
        obs = venv.reset()
        rewards, q_values = [[] for _ in range(n)], [[] for _ in range(n)]
        raw_total, done, crashed = np.zeros(n), np.zeros(n, bool), np.zeros(n, bool)
        while not done.all():
            action, _ = model.predict(obs, deterministic=True)
            with torch.no_grad():
                o = torch.as_tensor(obs, dtype=torch.float32)
                a = torch.as_tensor(model.policy.scale_action(action), dtype=torch.float32)
                q = torch.min(*model.critic(o, a)).squeeze(-1).numpy()
            obs, reward, dones, infos = venv.step(action)
            raw = norm.get_original_reward()
            for e in np.flatnonzero(~done):
                rewards[e].append(float(reward[e]))
                q_values[e].append(float(q[e]))
                raw_total[e] += raw[e]
                if dones[e]:
                    crashed[e] = infos[e]["termination_code"] != 0
            done |= dones
        for e in range(n):
            g, returns = 0.0, []
            for r in reversed(rewards[e]):
                g = r + gamma * g
                returns.append(g)
            qs += q_values[e]
            gs += returns[::-1]
        scores += list(-raw_total)
        crashes += list(crashed)
    return np.array(qs), np.array(gs), np.array(scores), np.array(crashes)


def main() -> None:
    from agents.checkpoints import find_checkpoints, verify
    from agents.engine import build, restore
    from agents.run import RunConfig

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run")
    parser.add_argument("--episodes", type=int, default=8)
    args = parser.parse_args()
    run = Path(args.run)
    config = RunConfig.load(run).replace(out=str(run))
    gamma = config.gamma
    rows = []
    for checkpoint in sorted(find_checkpoints(run / "checkpoints"), key=lambda c: c.steps):
        if verify(checkpoint) is not None:
            continue
        venv, _ = build(config, fresh_model=False)
        model, _ = restore(config, run, checkpoint, venv)  # as train.py --resume restores it
        q, g, scores, crashed = rollout(model, venv, gamma, args.episodes)
        rows.append(
            {
                "decisions": checkpoint.steps,
                "score": float(scores.mean()),
                "crashed": f"{int(crashed.sum())}/{len(crashed)}",
                "mean_Q": float(q.mean()),
                "mean_return": float(g.mean()),
                "Q_minus_return": float((q - g).mean()),
                "corr": float(np.corrcoef(q, g)[0, 1]),
            }
        )
        print(rows[-1], flush=True)
    print(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
