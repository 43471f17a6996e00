"""Other people's RL code on the registered envs: torchrl's wrappers (its own spec checks) on the
native vector env in both auto-reset modes it accepts and on its own vectorised ``GymEnv``,
Gymnasium's vector wrappers, and rl-zoo3's train script with the recipes the project ships. torchrl
and rl-zoo3 install with the ``clients`` extra (CI installs it)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import riser_gym  # noqa: F401  (registers the ids)
from tests.limits import HANG_GUARD_S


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


def test_the_docs_torchrl_example_runs_and_the_default_autoreset_is_refused():
    """docs/environments.md's torchrl block, run as written; and the reason it names: torchrl's
    GymWrapper refuses the NEXT_STEP default (if torchrl ever accepts it, the docs should say so)."""
    pytest.importorskip("torchrl")
    import re
    from pathlib import Path

    from torchrl.envs import GymWrapper

    page = (Path(__file__).resolve().parents[2] / "docs" / "environments.md").read_text()
    block = re.search(r"<!-- example:torchrl -->\n```python\n(.*?)\n```", page, re.S)
    assert block, "docs/environments.md has no torchrl example block"
    namespace: dict = {}
    exec(compile(block.group(1), "docs/environments.md:torchrl", "exec"), namespace)
    assert tuple(namespace["rollout"].batch_size) == (4, 5)
    with pytest.raises(Exception, match="(?i)autoreset|auto-reset|NEXT_STEP|next_step"):
        GymWrapper(gym.make_vec("RiserVessel3D-v1", 2))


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


@pytest.mark.parametrize(
    ("algo", "env_id", "overrides"),
    [
        ("ppo", "RiserVessel3D-v1", ["n_envs:2", "n_steps:128", "batch_size:64", "n_epochs:1"]),
        ("sac", "RiserVessel3DRandomResidual-v1", ["n_envs:1", "learning_starts:50", "batch_size:32"]),
        ("ppo_lstm", "RiserVessel3DRandom-v1", ["n_envs:2", "n_steps:64", "batch_size:64", "n_epochs:1"]),
        ("sac", "RiserVessel3DRandom-v1", ["n_envs:1", "batch_size:32"]),  # ActionRepeat, ActionScale, PreviousAction
        ("td3", "RiserVessel3DResidual-v1", ["n_envs:1", "learning_starts:50", "batch_size:32"]),  # PreviousAction
    ],
)
def test_rl_zoo3_trains_with_the_shipped_recipe(tmp_path, algo, env_id, overrides):
    """rl-zoo3's own train script on the registered id with agents/hyperparams/<algo>.yml as it
    is (its ActionRepeat wrapper, normalisation and policy kwargs), budget and batch shrunk."""
    pytest.importorskip("rl_zoo3")
    import os
    import subprocess
    import sys
    from pathlib import Path

    import yaml  # rl-zoo3's dependency

    conf = Path(__file__).resolve().parents[2] / "agents" / "hyperparams" / f"{algo}.yml"
    command = [sys.executable, "-m", "rl_zoo3.train", "--algo", algo, "--env", env_id, "--gym-packages", "riser_gym"]
    command += ["--conf-file", str(conf), "-n", "256", "--eval-freq", "-1", "-f", str(tmp_path), "--seed", "0"]
    command += ["--log-interval", "-1", "--hyperparams", *overrides]
    # one torch thread: the MLPs are tiny, and on a busy 2-core machine torch's thread pool made
    # this run 5x slower (68 s against 12 s for the SAC case, measured side by side)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    done = subprocess.run(command, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=HANG_GUARD_S)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    run = tmp_path / algo / f"{env_id}_1"
    from agents.factory import algorithm_class

    model = algorithm_class(algo).load(run / f"{env_id}.zip", device="cpu")
    env = gym.make(env_id)
    from agents.recipes import _wrappers  # the recipe loader's own reading of env_wrapper

    if _wrappers(yaml.safe_load(conf.read_text())[env_id].get("env_wrapper"), env_id)["previous_action"]:
        from riser_gym.wrappers import PreviousAction

        # rl-zoo3 applied the recipe's wrapper: the model observes the previous action too
        assert model.observation_space.shape[0] == env.observation_space.shape[0] + 3
        env = PreviousAction(env)
    obs, _ = env.reset(seed=0)
    action, _ = model.predict(obs, deterministic=True)
    assert action.shape == (3,) and np.all(np.abs(action) <= 1)
    if algo == "ppo":  # 128 decisions of 1 s per env: a whole episode each, counted in 0.1 s periods
        lengths = [int(line.split(",")[1]) for line in (run / "0.monitor.csv").read_text().splitlines()[2:]]
        assert lengths == [1000]
