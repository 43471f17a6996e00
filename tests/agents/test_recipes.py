"""Training recipes kept as data (agents/hyperparams/<algo>.yml, rl-zoo3's format): every entry
is complete and valid, train.py --recipe trains with it (explicit flags win), and the committed
models of the headline were trained with exactly the shipped recipe."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest
import yaml

from agents.cli import train
from agents.config import ALGORITHMS
from agents.recipes import RECIPE_DIR, load_recipe, recipe_key
from riser_gym import ENV_IDS, RESIDUAL_ENV_IDS

ROOT = Path(__file__).resolve().parents[2]
TASKS = sorted(ENV_IDS)


@pytest.mark.parametrize("algo", sorted(ALGORITHMS))
def test_every_registered_id_has_a_complete_recipe(algo):
    """rl-zoo3 fills what an entry leaves out from SB3's defaults, which differ from
    agents/config.py's: so each entry gives every hyperparameter."""
    entries = yaml.safe_load((RECIPE_DIR / f"{algo}.yml").read_text())
    assert set(entries) == set(ENV_IDS) | set(RESIDUAL_ENV_IDS)
    fields = {field.name for field in dataclasses.fields(ALGORITHMS[algo])}
    for env_id in TASKS:
        for residual in (False, True):
            recipe = load_recipe(algo, env_id, residual)
            assert recipe.source == f"agents/hyperparams/{algo}.yml#{recipe_key(env_id, residual)}"
            assert set(recipe["hyperparameters"]) == fields, recipe.source
            assert ("alpha" in recipe) == residual
            if residual:
                assert recipe["action_repeat"] == 1  # the base law acts every period


def test_recipe_key_is_the_tasks_residual_id():
    assert recipe_key("RiserVessel3D-v1", False) == "RiserVessel3D-v1"
    assert recipe_key("RiserVessel3D-v1", True) == "RiserVessel3DResidual-v1"
    assert recipe_key("RiserVessel3DRandom-v1", True) == "RiserVessel3DRandomResidual-v1"
    with pytest.raises(ValueError, match="no residual id"):
        recipe_key("CartPole-v1", True)


def _config(path: Path) -> dict:
    return json.loads(path.read_text())


def _settings(config: dict) -> dict:
    keys = ("n_envs", "timesteps", "normalize", "normalize_reward", "action_repeat", "history", "hyperparameters")
    keys += tuple(key for key in ("previous_action", "action_ramp", "action_scale") if key in config)
    out = {key: config[key] for key in keys}
    if config["residual"]:
        out.update(alpha=config["alpha"], base=config["base"])
    return out


@pytest.mark.parametrize(
    "patterns",
    [
        ["RiserVessel3D*_ppo_scratch_s*"],  # the base tasks' (the suite's: results/experiments.yaml, suite:)
        # the residual recipe: a longer horizon on the nominal plant only
        ["RiserVessel3D-v1_ppo_residual_horizon_2M_s*", "RiserVessel3DRandom-v1_ppo_residual_recipe_2M_s*"],
        ["RiserVessel3D*_sac_scratch_s*"],  # the base tasks' (the suite's: results/experiments.yaml, suite:)
        ["*_td3_scratch_s*"],
        ["*_sac_residual_recipe_s*"],
        ["*_td3_residual_recipe_s*"],
    ],
)
def test_the_committed_models_were_trained_with_the_shipped_recipe(patterns):
    runs = sorted(run for pattern in patterns for run in (ROOT / "results" / "models").glob(pattern))
    assert {_config(run / "config.json")["env"] for run in runs} == set(TASKS)
    for run in runs:
        config = _config(run / "config.json")
        recipe = dict(load_recipe(config["algo"], config["env"], config["residual"]))
        assert config["zero_init"], run.name
        assert _settings(config) == {key: recipe[key] for key in _settings(config)}, run.name
        assert config["env_kwargs"] == recipe.get("task_kwargs", {}), run.name


def test_train_recipe_fills_what_the_command_does_not_give(tmp_path):
    out = tmp_path / "run"
    train.main(
        [
            *("--algo", "ppo", "--no-residual", "--env", "RiserVessel3DRandom-v1", "--recipe"),
            *("--n-envs", "2", "--timesteps", "512", "--eval-freq", "512", "--eval-episodes", "1"),
            *("--hp", "gamma=0.98", "--out", str(out), "--no-progress"),
        ]
    )
    config = _config(out / "config.json")
    recipe = load_recipe("ppo", "RiserVessel3DRandom-v1", False)
    assert config["recipe"] == "agents/hyperparams/ppo.yml#RiserVessel3DRandom-v1"
    assert (config["n_envs"], config["timesteps"], config["hyperparameters"]["gamma"]) == (2, 512, 0.98)
    assert config["action_repeat"] == recipe["action_repeat"] == 10
    assert config["normalize"] and config["normalize_reward"] and config["zero_init"]
    assert {k: v for k, v in config["hyperparameters"].items() if k != "gamma"} == {
        k: v for k, v in recipe["hyperparameters"].items() if k != "gamma"
    }
    train.main(["--resume", str(out), "--recipe", "--no-progress"])  # agrees with the run: nothing to do


def test_a_recipes_task_kwargs_reach_the_env_and_given_ones_win(tmp_path, monkeypatch):
    """env_kwargs of the task in an entry (rl-zoo3 passes them to gym.make) become the run's
    env kwargs; --env-kwargs wins key by key."""
    from agents import recipes

    monkeypatch.setattr(recipes, "RECIPE_DIR", tmp_path)
    entry = yaml.safe_load((RECIPE_DIR / "sac.yml").read_text())["RiserVessel3D-v1"]
    entry["env_kwargs"] = {"observation_window": 10, "max_episode_steps": 50}
    (tmp_path / "sac.yml").write_text(yaml.safe_dump({"RiserVessel3D-v1": entry}))
    assert recipes.load_recipe("sac", "RiserVessel3D-v1", False)["task_kwargs"] == entry["env_kwargs"]
    out = tmp_path / "run"
    train.main(
        [
            *("--algo", "sac", "--no-residual", "--recipe", "--env-kwargs", '{"max_episode_steps": 20}'),
            *("--n-envs", "2", "--timesteps", "64", "--eval-freq", "64", "--eval-episodes", "1"),
            *("--out", str(out), "--no-progress"),
        ]
    )
    assert _config(out / "config.json")["env_kwargs"] == {"observation_window": 10, "max_episode_steps": 20}


def test_resume_refuses_recipe_for_a_run_started_without_one(tmp_path, capsys):
    out = tmp_path / "run"
    args = ["--no-residual", "--no-recipe", "--n-envs", "2", "--timesteps", "256", "--eval-freq", "256"]
    train.main([*args, "--eval-episodes", "1", "--out", str(out), "--no-progress"])
    with pytest.raises(SystemExit) as exit_info:
        train.main(["--resume", str(out), "--recipe"])
    assert exit_info.value.code == 2
    assert "--recipe (the run was not started from a recipe)" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ({"policy": "CnnPolicy"}, "policy must be MlpPolicy"),
        ({"env_wrapper": ["gymnasium.wrappers.TimeAwareObservation"]}, "is not one train.py knows"),
        (
            {"env_wrapper": ["riser_gym.wrappers.PreviousAction", {"riser_gym.wrappers.ActionRepeat": {"repeat": 10}}]},
            "PreviousAction before ActionRepeat",
        ),
        ({"gamma": 1.5}, "gamma must be in \\(0, 1\\]"),
        ({"learning_rat": 1e-3}, "--hp expects key=value with key one of"),
        ({"policy_kwargs": "dict(ortho_init=False)"}, "policy_kwargs 'ortho_init'"),
        ({"env_kwargs": {"alpha": 0.3}}, "env_kwargs 'alpha' is not a task keyword"),
        ({"env_wrapper": [{"riser_gym.wrappers.ActionRepeat": {"repeat": 10, "hold": 1}}]}, "takes repeat and ramp"),
        (
            {"env_wrapper": ["riser_gym.wrappers.PreviousAction", {"riser_gym.wrappers.ActionScale": {"scale": 0.5}}]},
            "PreviousAction before ActionScale",
        ),
        (
            {"env_wrapper": [{"riser_gym.wrappers.ActionScale": {"scale": 0.5}}, "riser_gym.wrappers.ActionRepeat"]},
            "ActionScale before ActionRepeat",
        ),
        (
            {"env_wrapper": [{"riser_gym.wrappers.ActionScale": {"scale": 1.5}}]},
            "ActionScale: action_scale must be a finite number in \\(0, 1\\], got 1.5",
        ),
        ({"env_wrapper": ["riser_gym.wrappers.PreviousAction"] * 2}, "lists PreviousAction twice"),
        ({"env_kwargs": {"observation_windw": 10}}, "env_kwargs 'observation_windw' is not a task keyword"),
    ],
)
def test_a_bad_recipe_entry_is_named_with_its_file_and_entry(tmp_path, entry, message):
    path = tmp_path / "ppo.yml"
    path.write_text(yaml.safe_dump({"default": {"n_envs": 4, **entry}}))
    with pytest.raises(ValueError, match=message) as error:
        load_recipe("ppo", "RiserVessel3D-v1", False, path)
    assert str(error.value).startswith("ppo.yml#default")


def test_the_default_entry_serves_an_id_without_its_own(tmp_path):
    path = tmp_path / "td3.yml"
    path.write_text(yaml.safe_dump({"default": {"n_envs": 3, "noise_type": "normal", "noise_std": 0.2}}))
    recipe = load_recipe("td3", "RiserVessel3DRandom-v1", False, path)
    assert recipe.source == "td3.yml#default"
    assert recipe["n_envs"] == 3 and recipe["hyperparameters"] == {"action_noise_std": 0.2}
    path.write_text(yaml.safe_dump({"RiserVessel3D-v1": {"n_envs": 3}}))
    with pytest.raises(ValueError, match="no entry for RiserVessel3DRandom-v1"):
        load_recipe("td3", "RiserVessel3DRandom-v1", False, path)
