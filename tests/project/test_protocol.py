"""The evaluation protocol is defined once (riser_gym.protocol) and every entry point uses it."""

from __future__ import annotations

import numpy as np
import pytest

from riser_gym import protocol


def test_the_three_seed_ranges_are_disjoint_and_ordered():
    assert 0 < protocol.VALIDATION_SEED < protocol.TEST_SEED
    assert protocol.seed_split(0) == "train"
    assert protocol.seed_split(protocol.VALIDATION_SEED - 1) == "train"
    assert protocol.seed_split(protocol.VALIDATION_SEED) == "validation"
    assert protocol.seed_split(protocol.TEST_SEED - 1) == "validation"
    assert protocol.seed_split(protocol.TEST_SEED) == "test"
    seeds = protocol.test_seeds()
    assert len(seeds) == protocol.TEST_EPISODES and {protocol.seed_split(s) for s in seeds} == {"test"}
    with pytest.raises(ValueError, match=r"--seeds must be a training seed in \[0, 10000\)"):
        protocol.check_training_seed("--seeds", protocol.VALIDATION_SEED)


def test_every_entry_point_defaults_to_the_protocol():
    from agents.cli import evaluate
    from agents.run import RunConfig
    from agents.sweep.trials import make_trial

    args = evaluate.parse_args(["--env", "RiserVessel3DRandom-v1"])
    assert (args.seed, args.episodes, args.split) == (protocol.TEST_SEED, None, None)  # resolved by the task
    evaluate.check_arguments(args)
    assert args.episodes == protocol.TEST_EPISODES
    assert RunConfig().eval_seed == protocol.VALIDATION_SEED
    trial = make_trial({"name": "t", "train": {}}, {}, sweep_out=__import__("pathlib").Path("/tmp/x"), name="t")
    assert (trial["evaluate"]["seed"], trial["evaluate"]["episodes"]) == (protocol.TEST_SEED, protocol.TEST_EPISODES)
    from results.manifest import load

    manifest = load()
    assert (manifest.seed, manifest.episodes) == (protocol.TEST_SEED, protocol.TEST_EPISODES)


def test_tuning_refuses_seeds_outside_the_training_range(capsys):
    from baselines import tune_pd

    with pytest.raises(SystemExit):
        tune_pd.main(["--env", "RiserVessel3DRandom-v1", "--seeds", "0", str(protocol.TEST_SEED)])
    assert "--seeds must be a training seed" in capsys.readouterr().err


def test_normalized_score_is_zero_at_zero_control_and_one_at_lqg():
    costs = np.array([80.0, 20.0, 50.0, 10.0])
    scores = protocol.normalized_score(costs, zero_cost=80.0, lqg_cost=20.0)
    np.testing.assert_allclose(scores, [0.0, 1.0, 0.5, 70.0 / 60.0])
    # LQG worse than zero control: the same scale, LQG at -1, zero control still at 0
    np.testing.assert_allclose(protocol.normalized_score([20.0, 30.0], zero_cost=20.0, lqg_cost=30.0), [0.0, -1.0])
    with pytest.raises(ValueError, match="J_zero != J_LQG"):
        protocol.normalized_score(costs, zero_cost=20.0, lqg_cost=20.0)


def test_bound_normalized_score_is_zero_at_zero_control_and_one_at_the_bound():
    costs = np.array([80.0, 20.0, 50.0, 10.0, 120.0])
    scores = protocol.bound_normalized_score(costs, zero_cost=80.0, clairvoyant_cost=10.0)
    np.testing.assert_allclose(scores, [0.0, 60.0 / 70.0, 30.0 / 70.0, 1.0, -40.0 / 70.0])
    # not degenerate where a design is worse than zero control: the scale is the bound's
    assert protocol.bound_normalized_score(900.0, zero_cost=100.0, clairvoyant_cost=20.0) == pytest.approx(-10.0)
    # per-episode references broadcast: each episode on its own scale
    per_episode = protocol.bound_normalized_score([30.0, 30.0], zero_cost=[100.0, 50.0], clairvoyant_cost=[20.0, 30.0])
    np.testing.assert_allclose(per_episode, [70.0 / 80.0, 1.0])
    for bad in (80.0, 90.0, np.nan):  # a bound at or above zero control's cost is a bug, not a scale
        with pytest.raises(ValueError, match="J_clair < J_zero"):
            protocol.bound_normalized_score(costs, zero_cost=80.0, clairvoyant_cost=bad)


#: A short episode on a coarse mesh: the protocol's choices, not the physics, are under test.
SHORT = {"max_episode_steps": 20, "horizon_steps": 20, "n_elements": 10}


def _evaluate(tmp_path, name: str, *argv: str) -> tuple[dict, list[dict], str]:
    import csv
    import json

    from agents.cli import evaluate

    out = tmp_path / name
    evaluate.main(["--policies", "pd", "--episodes", "2", "--env-kwargs", json.dumps(SHORT), "--no-plots", *argv,
                   "--out", str(out)])  # fmt: skip
    with open(out / "episodes.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    return json.loads((out / "summary.json").read_text()), rows, (out / "summary.md").read_text()


def test_evaluate_scores_a_suite_task_on_its_test_split_by_default_and_records_it(tmp_path):
    summary, rows, table = _evaluate(tmp_path, "default", "--env", "RiserActuatorHard-v1")
    assert summary["split"] == protocol.REPORTED_SPLIT == "test" and summary["env_kwargs"] == SHORT
    assert {row["split"] for row in rows} == {"test"}
    assert table.startswith("Env `RiserActuatorHard-v1`, test split, 2 episodes")
    _, told, _ = _evaluate(tmp_path, "told", "--env", "RiserActuatorHard-v1", "--split", "test")
    _, train, _ = _evaluate(tmp_path, "train", "--env", "RiserActuatorHard-v1", "--split", "train")
    assert [r["score"] for r in told] == [r["score"] for r in rows]  # the default is the test split
    assert {r["split"] for r in train} == {"train"} and [r["score"] for r in train] != [r["score"] for r in rows]
    nominal, nominal_rows, _ = _evaluate(tmp_path, "nominal", "--env", "RiserVessel3D-v1")
    assert nominal["split"] is None and "split" not in nominal_rows[0]  # a base task has one condition set


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--env", "RiserVessel3D-v1", "--split", "test"], "--split: RiserVessel3D-v1 is a base task"),
        (["--env", "RiserVIVHard-v1", "--env-kwargs", '{"split": "train"}'], "--env-kwargs: the split is --split's"),
        (["--env", "RiserVIVHard-v1", "--episodes", "1"], r"--episodes must be in \[2, 10000\] \(two for an interval"),
        (["--policies", "pd", "runs/does_not_exist"], "policy 'runs/does_not_exist': no run directory"),
    ],
)
def test_evaluate_refuses_what_the_protocol_does_not_allow_in_one_line(tmp_path, capsys, argv, message):
    from agents.cli import evaluate

    with pytest.raises(SystemExit):
        evaluate.main([*argv, "--out", str(tmp_path / "out")])
    error = capsys.readouterr().err.strip()
    assert len(error.splitlines()) == 1
    assert __import__("re").search(message, error), error


def test_training_refuses_the_test_split(tmp_path, capsys):
    from agents import apg
    from agents.cli import train

    with pytest.raises(SystemExit):
        train.main(["--env", "RiserVIVHard-v1", "--env-kwargs", '{"split": "test"}', "--out", str(tmp_path / "r")])
    assert "split 'test' is held out for the reported numbers" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()
    with pytest.raises(ValueError, match="split 'test' is held out"):
        apg.train("RiserVIVHard-v1", iterations=1, batch=1, window=2, env_kwargs={"split": "test"})


def _deterministic_cases():
    from riser_gym import registered_kwargs, scenarios

    actuator = scenarios.scenario_kwargs("actuator", "hard")
    cases = {env_id: registered_kwargs(env_id) for env_id in ("RiserVessel3D-v1", "RiserVessel3DRandom-v1")}
    cases["nominal+actuator"] = actuator
    cases["nominal+noise"] = {"displacement_noise": 1e-3}
    for scenario in scenarios.SCENARIOS:
        env_id = scenarios.suite_id(scenario, "hard")
        cases[env_id] = registered_kwargs(env_id)
        cases[f"{scenario} alone"] = {"scenario": scenario, "level": "hard", "domain_randomization": False,
                                      "displacement_noise": 0.0, "slope_noise": 0.0}  # fmt: skip
    return cases


@pytest.mark.parametrize(("case", "kwargs"), list(_deterministic_cases().items()))
def test_a_task_draws_nothing_exactly_when_its_config_says_so(case, kwargs):
    """``TaskConfig.random_draws`` is empty exactly when the env's generator is never drawn from,
    through a reset and steps (sensor faults and noise draw every step): its state after them is a
    freshly seeded one's. Where it is empty, two seeds give the same episode."""
    from gymnasium.utils import seeding

    from riser_gym.envs import RiserVesselEnv

    def rollout(seed: int) -> tuple[np.ndarray, bool, tuple]:
        env = RiserVesselEnv(**kwargs, n_elements=SHORT["n_elements"])
        observations = [env.reset(seed=seed)[0]]
        for k in range(15):
            observations.append(env.step(np.full(3, 0.1 * np.sin(k), dtype=np.float32))[0])
        untouched = env.np_random.bit_generator.state == seeding.np_random(seed)[0].bit_generator.state
        return np.array(observations), untouched, env.config.random_draws

    first, untouched, draws = rollout(3)
    assert untouched == (draws == ()), (case, draws)
    if not draws:
        np.testing.assert_array_equal(rollout(4)[0], first)


def _trial(env: str, **evaluate) -> dict:
    from agents.sweep import make_trial

    spec = {"name": "t", "grid": {"algo": ["ppo"]}, "train": {"env": env, "residual": False, "timesteps": 64,
            "n_envs": 2, "seed": 0}, "evaluate": {"policies": ["zero"], "episodes": 2, **evaluate}}  # fmt: skip
    return make_trial(spec, {"algo": "ppo"}, __import__("pathlib").Path("/tmp/never"), name="t")


def test_a_sweep_evaluates_the_split_evaluate_py_does_and_selects_on_the_training_split():
    from agents.sweep import SpecError, evaluate_argv
    from agents.sweep.trials import _validate_evaluate

    default = _trial("RiserVIVHard-v1")
    _validate_evaluate(default)
    assert "--split" not in evaluate_argv(default)  # evaluate.py's default: the test split
    told = _trial("RiserVIVHard-v1", split="train", seed=protocol.VALIDATION_SEED + 5000)
    _validate_evaluate(told)
    assert evaluate_argv(told)[-2:] == ["--split", "train"]
    for bad, message in (
        (_trial("RiserVIVHard-v1", seed=15000), "evaluate.seed 15000 is not a test seed"),
        (_trial("RiserVIVHard-v1", split="nosuch"), "evaluate.split: split must be one of"),
        (_trial("RiserVessel3D-v1", split="test"), "evaluate.split: RiserVessel3D-v1 is a base task"),
        (_trial("RiserVIVHard-v1", env_kwargs={"split": "train"}), "the split is evaluate.split's"),
    ):
        with pytest.raises(SpecError, match=message):
            _validate_evaluate(bad)


@pytest.mark.parametrize(
    ("module", "argv", "message"),
    [
        ("results.paired", ["RiserBogus-v1", "lqg", "pd"], "env must be a riser task id"),
        ("results.paired", ["RiserVIVHard-v1", "lqg", "nosuch"], "'nosuch' is not scored on RiserVIVHard-v1"),
        ("results.paired", ["RiserVIVEasy-v1", "lqg", "pd", "--split", "train"], "no committed episodes on the train"),
        ("results.suite", ["--no-evaluate", "--only", "RiserBogus-v1"], "--only: not suite tasks"),
        ("results.suite", ["--no-evaluate", "--policies", "nosuch"], "--policies: ['nosuch'] are neither"),
        (
            "results.suite",
            ["--only", "RiserHeaveHard-v2", "--policies", "results/models/RiserVIVHard-v1_suite_ppo_scratch_s0"],
            "were trained on ['RiserVIVHard-v1'], not on --only RiserHeaveHard-v2",
        ),
        ("results.reproduce", ["--train", "nosuch"], "--train must be one of ppo_scratch"),
    ],
)
def test_the_results_commands_answer_a_bad_task_policy_or_split_in_one_line(capsys, module, argv, message):
    """Before any work or file written (``results.suite`` would rewrite its pages otherwise)."""
    import importlib

    with pytest.raises(SystemExit) as exit_:
        importlib.import_module(module).main(argv)
    error = capsys.readouterr().err
    assert exit_.value.code == 2 and error.count("\n") == 1 and message in error, error
