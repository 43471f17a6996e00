"""What SB3's off-policy warm-up costs here: for its first ``learning_starts`` steps SAC and TD3
act uniformly at random in the action space, whatever the policy. Scores 8 nominal-task episodes
under uniform random actions, at 0.1 s and at 1 s decisions (zero control scores 236).

    python results/studies/offpolicy_scratch/warmup_cost.py
"""

from __future__ import annotations

import numpy as np

from riser_gym.envs.sb3 import make_sb3_vec_env


def main(episodes: int = 8) -> None:
    for repeat in (1, 10):
        venv = make_sb3_vec_env("RiserVessel3D-v1", num_envs=episodes, action_repeat=repeat)
        venv.seed(0)
        venv.reset()
        rng = np.random.default_rng(0)
        total, done, crashed = np.zeros(episodes), np.zeros(episodes, bool), np.zeros(episodes, bool)
        while not done.all():
            _, reward, dones, infos = venv.step(rng.uniform(-1, 1, (episodes, 3)).astype(np.float32))
            total += np.where(done, 0.0, reward)
            for e in np.flatnonzero(dones & ~done):
                crashed[e] = infos[e]["termination_code"] != 0
            done |= dones
        print(
            f"decisions every {0.1 * repeat:.1f} s: uniform random actions score {-total.mean():.0f}, "
            f"crashed {crashed.sum()}/{episodes}"
        )


if __name__ == "__main__":
    main()
