"""The typed run model (agents/run.py): every committed config.json loads, the checks name the
parameter and its range, a plain train.py run trains with the recipe, and the sweep checks its
trials with RunConfig.check itself, no train.py process or parser involved."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from agents.recipes import load_recipe
from agents.run import RunConfig

ROOT = Path(__file__).resolve().parents[2]
COMMITTED = sorted((ROOT / "results").rglob("config.json"))


def test_every_committed_config_loads_and_round_trips(tmp_path):
    assert len(COMMITTED) > 100
    for path in COMMITTED:
        config = RunConfig.load(path.parent)
        raw = json.loads(path.read_text())
        for key in ("algo", "env", "residual", "alpha", "timesteps", "seed", "hyperparameters", "env_kwargs"):
            assert getattr(config, key) == raw[key], (path, key)
        assert config.zero_init == raw.get("zero_init", raw["residual"]), path  # the default of its time
        assert config.recipe is None or config.recipe.startswith("agents/hyperparams/"), path
        config.save(tmp_path)
        assert RunConfig.load(tmp_path) == config


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"timesteps": 0}, "--timesteps must be >= 1, got 0"),
        (
            {"seed": 9_995},
            r"--seed must be in \[0, 9992\] \(its 8 envs are seeded seed, seed \+ 1, \.\.\.: training seeds, "
            r"below the validation seeds 10000\+\), got 9995",
        ),
        ({"alpha": 1.5}, r"--alpha must be in \[0, 1\], got 1.5"),
        ({"smoothing": 1.0}, r"--smoothing must be in \[0, 1\), got 1.0"),
        ({"action_scale": 0.5}, "--action-scale needs --no-residual"),
        ({"residual": False, "action_ramp": True}, "--action-ramp needs --action-repeat > 1"),
        ({"hyperparameters": {"gamma": 1.5}}, r"--hp gamma must be in \(0, 1\] for ppo, got 1.5"),
        ({"hyperparameters": {"buffer_size": 10}}, "--hp buffer_size is not a hyperparameter of ppo"),
        ({"env": "CartPole-v1"}, "env must be a riser task id"),
        ({"base": "nope"}, "--base must be one of"),
    ],
)
def test_check_names_the_parameter_and_its_range(changes, message):
    config = RunConfig(out="unused").replace(**changes)
    with pytest.raises(ValueError, match=message):
        config.check()


def test_the_budget_in_env_steps_counts_each_decisions_control_periods():
    """``env_steps`` is the budget in the task's 0.1 s periods: a run of 100000 decisions held for
    10 periods each is 1M env steps; without a repeat the two counts agree."""
    assert RunConfig(timesteps=100_000, action_repeat=10).env_steps == 1_000_000
    assert RunConfig(timesteps=30_000).env_steps == 30_000


def test_from_settings_takes_the_recipe_for_what_is_not_given():
    quick = RunConfig.from_settings({"algo": "sac", "env": "RiserVessel3DRandom-v1"})
    recipe = load_recipe("sac", "RiserVessel3DRandom-v1", True)
    assert quick.recipe == "agents/hyperparams/sac.yml#RiserVessel3DRandomResidual-v1"
    assert (quick.alpha, quick.n_envs, quick.hyperparameters) == (0.1, 16, recipe["hyperparameters"])
    assert quick.timesteps == RunConfig().timesteps and quick.zero_init
    whole = RunConfig.from_recipe("sac", "RiserVessel3DRandom-v1", residual=True, n_envs=4)
    assert (whole.timesteps, whole.n_envs) == (recipe["timesteps"], 4)
    plain = RunConfig.from_settings({"algo": "td3", "recipe": False, "residual": False}, ["gamma=0.98"])
    assert plain.recipe is None and plain.hyperparameters == {"gamma": 0.98} and not plain.zero_init
    with pytest.raises(ValueError, match="--hp expects key=value"):
        RunConfig.from_settings({"algo": "ppo"}, ["nope=1"])


def test_a_plain_train_command_trains_with_the_recipe(tmp_path):
    """``train.py --algo ppo --env RiserVessel3DRandom-v1`` (a tiny budget): the recipe's
    hyperparameters and settings, said in the output and recorded in config.json."""
    out = tmp_path / "run"
    command = [sys.executable, str(ROOT / "train.py"), "--algo", "ppo", "--env", "RiserVessel3DRandom-v1"]
    command += ["--timesteps", "64", "--eval-episodes", "1", "--out", str(out), "--no-progress"]
    done = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    entry = "agents/hyperparams/ppo.yml#RiserVessel3DRandomResidual-v1"  # residual by default
    assert f"recipe {entry}" in done.stdout
    config = json.loads((out / "config.json").read_text())
    recipe = load_recipe("ppo", "RiserVessel3DRandom-v1", True)
    assert config["recipe"] == entry
    # a base task's residual recipe as it was searched (the safe start's low noise and critic
    # warm-up are the suite tasks'), its start evaluated as a candidate of model selection
    assert config["hyperparameters"] == recipe["hyperparameters"]
    assert (config["n_envs"], config["alpha"], config["base"], config["zero_init"]) == (64, 0.5, "adaptive", True)
    assert (config["critic_warmup"], config["evaluate_start"]) == (0, True)
    assert config["timesteps"] == 64


def test_the_sweep_checks_its_trials_without_train_py(monkeypatch):
    from agents.sweep import trials

    def refuse(*args, **kwargs):
        raise AssertionError("a trial was checked through a process or train.py's parser")

    monkeypatch.setattr(subprocess, "run", refuse)
    monkeypatch.setattr(subprocess, "Popen", refuse)
    monkeypatch.setattr("agents.cli.train.build_parser", refuse)
    config = trials._validate_train({"algo": "td3", "env": "RiserVessel3D-v1", "residual": True}, {"tau": 0.01}, "t")
    assert config["alpha"] == 0.1 and config["hyperparameters"]["tau"] == 0.01
    with pytest.raises(trials.SpecError, match=r"trial t: --alpha must be in \[0, 1\], got 2"):
        trials._validate_train({"algo": "td3", "alpha": 2}, {}, "t")


@pytest.mark.parametrize("algo", ["ppo", "sac"])  # PPO: ramped repeat; SAC: held repeat, scale, previous action
def test_a_checkpointed_training_stack_with_each_transform_continues_exactly(algo):
    """The state of every layer of a run's training stack (agents.checkpoints.env_state), loaded
    into a fresh stack, steps on exactly as the original: a resumed run repeats the uninterrupted one."""
    import pickle

    import numpy as np

    from agents.checkpoints import env_state, set_env_state
    from agents.engine import make_training_env

    config = RunConfig.from_recipe(algo, "RiserVessel3D-v1", n_envs=3, env_kwargs={"max_episode_steps": 25})
    original = make_training_env(config)
    original.seed(1)
    original.reset()
    rng = np.random.default_rng(0)
    for _ in range(3):
        original.step(rng.uniform(-1, 1, (3, 3)).astype(np.float32))
    state = pickle.loads(pickle.dumps(env_state(original)))
    restored = make_training_env(config)
    restored.seed(5)
    restored.reset()
    set_env_state(restored, state)
    for _ in range(6):  # across the episodes' ends
        action = rng.uniform(-1, 1, (3, 3)).astype(np.float32)
        for a, b in zip(original.step(action)[:3], restored.step(action)[:3], strict=True):
            np.testing.assert_array_equal(a, b)
