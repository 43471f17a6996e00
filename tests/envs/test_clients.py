"""Other people's RL code on the registered envs: torchrl's wrappers (its own spec checks) on the
native vector env in both auto-reset modes it accepts and on its own vectorised ``GymEnv``, and
Gymnasium's vector wrappers. torchrl installs with the ``clients`` extra (CI installs it)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import riser_gym  # noqa: F401  (registers the ids)


@pytest.mark.parametrize("mode", [AutoresetMode.SAME_STEP, AutoresetMode.DISABLED], ids=lambda m: m.value)
def test_torchrl_wraps_the_native_vector_env(mode):
    pytest.importorskip("torchrl")
    from torchrl.envs import GymWrapper
    from torchrl.envs.utils import check_env_specs

    env = GymWrapper(gym.make_vec("RiserVessel3D-v1", 2, autoreset_mode=mode, max_episode_steps=3))
    check_env_specs(env)
    rollout = env.rollout(7, break_when_any_done=False)
    assert rollout["next", "reward"].shape == (2, 7, 1)
    done = rollout["next", "done"].squeeze(-1)
    assert done[:, 2].all() and done[:, 5].all() and not done[:, [0, 1, 3, 4, 6]].any()  # episodes of 3 steps
    if mode == AutoresetMode.SAME_STEP:  # torchrl reads the (all numeric) info here
        assert rollout["next", "termination_code"].eq(0).all()


def test_torchrl_vectorises_the_single_env():
    pytest.importorskip("torchrl")
    from torchrl.envs import GymEnv
    from torchrl.envs.utils import check_env_specs

    env = GymEnv("riser_gym:RiserVessel3DRandom-v1", num_envs=2)  # the prefix: its workers import riser_gym
    check_env_specs(env)
    assert env.rollout(3)["next", "reward"].shape == (2, 3, 1)
    env.close()


def test_gymnasium_vector_wrappers_on_the_native_env():
    env = gym.wrappers.vector.RecordEpisodeStatistics(gym.make_vec("RiserVessel3D-v1", 2, max_episode_steps=3))
    env.reset(seed=0)
    for _ in range(3):
        _, _, _, truncated, info = env.step(np.zeros((2, 3), dtype=np.float32))
    assert truncated.all() and info["_episode"].all() and np.all(info["episode"]["l"] == 3)
