"""Every committed model acts as it did before the agents-layer redesign, bit for bit.

``data/regression_8c9fab1.npz`` was recorded ONCE with the pre-redesign code (integration's
commit 8c9fab1) by ``data/record_regression.py``: for a sample of committed models, one of each
algorithm and agent-side transform (PPO ramped and held, observation normalisation, SAC with
ActionScale and PreviousAction, TD3, residual PPO on the adaptive law and on PD, residual SAC and
TD3, RecurrentPPO, an old ``config.json``, APG from scratch and residual), the first steps of
seeded episodes through evaluate.py's stack and through the training env stack. This is a
regression guard: the claim it checks is "unchanged from before", so the reference is the old
code's output, not an independent truth.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

DATA = Path(__file__).with_name("data")
sys.path.insert(0, str(DATA))
from record_regression import MODEL_DIR, MODELS, N_ENVS, TRAIN_STEPS, evaluation_rollout  # noqa: E402

REFERENCE = np.load(DATA / "regression_8c9fab1.npz")


def _check(name: str, part: str, record: dict) -> None:
    for key, value in record.items():
        expected = REFERENCE[f"{name}/{part}/{key}"]
        np.testing.assert_array_equal(value, expected, err_msg=f"{name} {part} {key}")
        assert value.dtype == expected.dtype, f"{name} {part} {key}: {value.dtype} != {expected.dtype}"


@pytest.mark.parametrize("name", MODELS)
def test_committed_model_acts_as_before(name):
    from agents.factory import load_policy

    run = MODEL_DIR / name
    config = json.loads((run / ("config.json" if (run / "config.json").is_file() else "apg.json")).read_text())
    policy, venv = load_policy(str(run), config["env"].replace("-v0", "-v1"), N_ENVS)
    _check(name, "eval", evaluation_rollout(policy, venv))
    if "algo" not in config or config["env"].endswith("-v0"):
        return
    from agents.engine import load_model, make_training_env
    from agents.run import RunConfig

    run_config = RunConfig.load(run)
    venv = make_training_env(run_config, n_envs=N_ENVS)
    _check(name, "train", evaluation_rollout(load_model(run_config, run), venv, TRAIN_STEPS))
