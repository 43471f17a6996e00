"""The baseline registry is the one table of baseline names: the residual base laws, the
evaluator's policy names and the results manifest read it."""

from __future__ import annotations

import pytest

import baselines
from baselines.registry import BASELINE_NAMES, BASELINES, REFERENCE, baseline_class
from baselines.residual import BASE_LAWS, base_law_class


def test_every_baseline_builds_from_its_target():
    for name, baseline in BASELINES.items():
        assert baseline.name == name and baseline.label
        cls = baseline_class(name)
        assert hasattr(cls, "from_env") and hasattr(cls, "predict"), name
    assert REFERENCE in BASELINES
    with pytest.raises(ValueError, match="base must be one of"):
        baseline_class("nosuch")


def test_the_other_name_lists_are_the_registry():
    assert list(BASE_LAWS) == list(BASELINE_NAMES)
    assert all(base_law_class(n) is baseline_class(n) for n in BASELINE_NAMES)
    assert baselines.BASELINE_NAMES == BASELINE_NAMES  # the lazy package attribute
    from agents.factory import POLICY_NAMES

    assert list(POLICY_NAMES) == list(BASELINE_NAMES)
