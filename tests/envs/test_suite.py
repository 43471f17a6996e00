"""The task suite: every scenario at every level is registered, passes both env checkers, is
deterministic given a seed, and its test split differs from its training split."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import riser_gym
from riser_gym import scenarios
from riser_gym.envs.task import TaskConfig
from riser_gym.registration import REGISTERED_ID, SUITE_BASE_ID, registered_kwargs, suite_env_ids

SUITE = [(s, level, env_id) for s, levels in riser_gym.suite().items() for level, env_id in levels.items()]
#: Version 2's ids (issue 34): the four scenarios' v2 levels and the composite offshore family.
SUITE_V2 = [(s, level, env_id) for s, levels in riser_gym.suite(2).items() for level, env_id in levels.items()]
#: A short episode keeps the checks cheap; the models' physics is tested in their own modules.
SHORT = {"max_episode_steps": 30}


def test_suite_lists_four_scenarios_at_three_levels_all_registered():
    ids = riser_gym.suite()
    assert list(ids) == list(scenarios.SCENARIOS) and len(ids) >= 4
    for levels in ids.values():
        assert list(levels) == list(scenarios.LEVELS) == ["easy", "medium", "hard"]
    flat = [env_id for levels in ids.values() for env_id in levels.values()]
    assert len(set(flat)) == len(flat) == 12
    assert set(flat) == set(suite_env_ids(1))
    base = registered_kwargs(SUITE_BASE_ID)
    for scenario, level, env_id in SUITE:
        assert registered_kwargs(env_id) == {**base, "scenario": scenario, "level": level}
        assert gym.spec(env_id).kwargs == {**base, "scenario": scenario, "level": level, REGISTERED_ID: env_id}


def test_suite_v2_has_the_four_scenarios_and_offshore_beside_v1():
    """v2's ids are registered beside v1's (kept, so that committed results stay reproducible),
    each with ``suite_version=2``; v1's registered kwargs are unchanged (no ``suite_version``)."""
    ids = riser_gym.suite(2)
    assert list(ids) == [*scenarios.SCENARIOS, "offshore"]
    flat = [env_id for levels in ids.values() for env_id in levels.values()]
    assert len(set(flat)) == len(flat) == 15 and all(env_id.endswith("-v2") for env_id in flat)
    assert set(suite_env_ids()) == set(suite_env_ids(1)) | set(flat)
    assert ids["offshore"]["hard"] == "RiserOffshoreHard-v2"
    base = registered_kwargs(SUITE_BASE_ID)
    for scenario, level, env_id in SUITE_V2:
        expected = {**base, "scenario": scenario, "level": level, "suite_version": 2}
        assert registered_kwargs(env_id) == expected
        assert gym.spec(env_id).kwargs == {**expected, REGISTERED_ID: env_id}
        config = gym.make(env_id, n_elements=20).unwrapped.config
        assert config.suite_version == 2 and config.registered_id == env_id
    assert "suite_version" not in registered_kwargs("RiserVIVHard-v1")
    with pytest.raises(ValueError, match=r"suite_version must be one of \[1, 2\], got 3"):
        riser_gym.suite(3)


def test_offshore_is_every_scenario_at_once_on_each_split():
    """Each offshore level and split is the union of the four scenarios' v2 settings there, less
    VIV's vibration cost (the composite charges the displacement from rest: station keeping too)."""
    for level in scenarios.LEVELS:
        for split in scenarios.SPLITS:
            union = {}
            for scenario in scenarios.SCENARIOS:
                union.update(scenarios.scenario_kwargs(scenario, level, split, 2))
            del union["displacement_reference"]  # VIV v2's vibration cost is not composed
            assert scenarios.scenario_kwargs("offshore", level, split, 2) == union
            config = TaskConfig(scenario="offshore", level=level, split=split, suite_version=2)
            assert None not in (config.viv, config.heave, config.actuator, config.sensor_faults)
            assert config.displacement_reference == "rest"
    with pytest.raises(ValueError, match="scenario must be one of .* in suite v1, got 'offshore'"):
        TaskConfig(scenario="offshore", level="hard")


@pytest.mark.parametrize(
    ("env_id", "kwargs"),
    [
        ("RiserVIVHard-v1", {"scenario": "heave"}),
        ("RiserVIVHard-v1", {"level": "easy"}),
        ("RiserHeaveEasy-v1", {"displacement_noise": 0.0}),
        ("RiserActuatorMedium-v1", {"domain_randomization": False}),
        ("RiserVessel3DRandom-v1", {"scenario": "viv", "level": "hard"}),
        ("RiserVessel3D-v1", {"scenario": "actuator", "level": "easy"}),
        ("RiserVessel3DRandom-v1", {"slope_noise": 0.0}),
        ("RiserVessel3DRandomResidual-v1", {"scenario": "viv", "level": "hard"}),
        ("RiserVIVHard-v2", {"suite_version": 1}),
        ("RiserOffshoreHard-v2", {"scenario": "viv"}),
        ("RiserOffshoreEasy-v2", {"level": "hard"}),
        ("RiserHeaveHard-v1", {"suite_version": 2}),
        ("RiserVessel3DRandom-v1", {"suite_version": 2}),
    ],
)
def test_a_registered_id_refuses_kwargs_that_make_it_another_task(env_id, kwargs):
    """A suite id is its scenario, level and base kwargs; a base id has no scenario: either changed
    under the id is a one-line error naming the id and the kwarg, on every front end."""
    name = next(iter(kwargs))
    for make in (gym.make, lambda i, **k: gym.make_vec(i, num_envs=2, **k)):
        with pytest.raises(ValueError, match=rf"^{env_id.replace('Residual', '')} fixes {name}=") as error:
            make(env_id, **kwargs)
        assert "\n" not in str(error.value)
        if "Residual" in env_id:
            break  # a residual id is a single env (make_vec runs it in SyncVectorEnv, tested above)
    with pytest.raises(ValueError, match=rf"{name}="):
        from riser_gym.envs.sb3 import make_sb3_vec_env

        make_sb3_vec_env(env_id.replace("Residual", ""), 1, **kwargs)


def test_the_free_kwargs_and_the_registered_values_pass_and_the_classes_build_any_variant():
    """What an id leaves free (the split, the mesh, the weights) and its own values are accepted;
    a variant is built by the env classes without an id."""
    from riser_gym.envs import RiserVesselEnv

    env = gym.make("RiserVIVHard-v1", split="test", n_elements=20, scenario="viv", level="hard", rate_weight=5.0)
    assert env.unwrapped.config.split == "test" and env.unwrapped.config.n_elements == 20
    env.close()
    variant = RiserVesselEnv(**{**registered_kwargs("RiserVIVHard-v1"), "displacement_noise": 0.0, "n_elements": 20})
    assert variant.config.scenario == "viv" and variant.config.displacement_noise == 0.0
    with pytest.raises(ValueError, match="env must be a riser task id"):
        registered_kwargs("RiserBogus-v1")


@pytest.mark.parametrize(("scenario", "level", "env_id"), SUITE + SUITE_V2, ids=[i for *_, i in SUITE + SUITE_V2])
def test_every_suite_task_passes_both_checkers_on_both_splits(scenario, level, env_id):
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    for split in scenarios.SPLITS:
        env = gym.make(env_id, split=split, **SHORT)
        check_env(env.unwrapped, skip_render_check=True)
        sb3_check_env(env.unwrapped, warn=False)
        env.close()


def _rollout(env_id: str, seed: int, split: str) -> tuple[np.ndarray, np.ndarray]:
    env = gym.make(env_id, split=split, **SHORT)
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(0)
    observations, rewards = [obs], []
    for _ in range(SHORT["max_episode_steps"]):
        obs, reward, terminated, truncated, _ = env.step(rng.uniform(-0.3, 0.3, 3).astype(np.float32))
        observations.append(obs)
        rewards.append(reward)
        if terminated or truncated:
            break
    env.close()
    return np.array(observations), np.array(rewards)


@pytest.mark.parametrize(("scenario", "level", "env_id"), SUITE + SUITE_V2, ids=[i for *_, i in SUITE + SUITE_V2])
def test_every_suite_task_is_deterministic_given_a_seed(scenario, level, env_id):
    first = _rollout(env_id, 20_000, "test")
    second = _rollout(env_id, 20_000, "test")
    np.testing.assert_array_equal(first[0], second[0])
    np.testing.assert_array_equal(first[1], second[1])
    other = _rollout(env_id, 20_001, "test")
    assert not np.array_equal(first[1], other[1])  # the seed matters


def test_a_v2_task_unchanged_from_v1_is_v1_s_episodes_and_a_changed_one_has_no_twin():
    """The committed v1 results stand for a v2 task only where it is the same task: its twin's
    rollouts are its own, step for step, on both splits; the v2 tasks whose mechanism changed have none."""
    twins = {env_id: scenarios.earlier_twin(s, level, 2) for s, level, env_id in SUITE_V2}
    assert twins["RiserActuatorHard-v2"] == "RiserActuatorHard-v1"
    assert twins["RiserSensorFaultsHard-v2"] == "RiserSensorFaultsHard-v1"
    for changed in ("VIV", "Heave", "Offshore"):
        assert all(twins[f"Riser{changed}{level}-v2"] is None for level in ("Easy", "Medium", "Hard"))
    for split in scenarios.SPLITS:
        v1, v2 = (
            _rollout("RiserSensorFaultsHard-v1", 20_003, split),
            _rollout("RiserSensorFaultsHard-v2", 20_003, split),
        )
        np.testing.assert_array_equal(v1[0], v2[0])
        np.testing.assert_array_equal(v1[1], v2[1])
    assert scenarios.earlier_twin("actuator", "hard", 1) is None  # nothing before v1


@pytest.mark.parametrize("scenario", list(scenarios.SCENARIOS))
def test_splits_differ_and_levels_differ(scenario):
    for level in scenarios.LEVELS:
        train = scenarios.scenario_kwargs(scenario, level, "train")
        test = scenarios.scenario_kwargs(scenario, level, "test")
        assert train and test and train != test
        TaskConfig(scenario=scenario, level=level, split="test")  # builds and checks
    levels = [scenarios.scenario_kwargs(scenario, level) for level in scenarios.LEVELS]
    assert all(a != b for i, a in enumerate(levels) for b in levels[i + 1 :])


def test_scenario_arguments_are_checked():
    with pytest.raises(ValueError, match=r"scenario must be one of \['viv', 'actuator'"):
        TaskConfig(scenario="tsunami", level="hard")
    with pytest.raises(ValueError, match=r"level must be one of \['easy', 'medium', 'hard'\], got 'extreme'"):
        TaskConfig(scenario="viv", level="extreme")
    with pytest.raises(ValueError, match=r"split must be one of \['train', 'test'\], got 'validation'"):
        TaskConfig(scenario="viv", level="hard", split="validation")
    with pytest.raises(ValueError, match="needs a level"):
        TaskConfig(scenario="viv")
    with pytest.raises(ValueError, match="level, split and suite_version need a scenario"):
        TaskConfig(split="test")
    field = next(iter(scenarios.scenario_kwargs("actuator", "hard")))
    with pytest.raises(ValueError, match=f"{field} is set by scenario 'actuator'"):
        TaskConfig(scenario="actuator", level="hard", **{field: scenarios.scenario_kwargs("actuator", "easy")[field]})
    with pytest.raises(ValueError, match="split must be one of"):
        gym.make("RiserVIVHard-v1", split="validation")
