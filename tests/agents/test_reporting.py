"""The one reporting module: intervals and their texts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from agents.reporting import format_percent, format_stat, interval, summarize, t_quantile_975


def test_summarize_is_the_student_t_interval_with_exact_zero_for_identical_samples():
    stat = summarize([1.0, 2.0, 3.0])
    assert stat["mean"] == 2.0 and stat["n"] == 3
    assert stat["ci95"] == pytest.approx(4.303 * 1.0 / math.sqrt(3))
    assert summarize([235.9] * 20)["ci95"] == 0.0  # not a rounding residue such as 1.4e-14
    assert math.isnan(summarize([5.0])["ci95"])
    assert interval(np.array([1.0, 2.0, 3.0])) == (stat["mean"], stat["ci95"])
    assert t_quantile_975(1) == 12.706 and t_quantile_975(1000) == pytest.approx(1.96, abs=0.01)
    assert math.isnan(t_quantile_975(0))


def test_texts():
    assert format_stat({"mean": 235.9, "ci95": 0.0}) == "236 ± 0"
    assert format_stat({"mean": 54.31, "ci95": 5.82}) == "54.3 ± 5.8"
    assert format_stat({"mean": 54.31, "ci95": math.nan}) == "54.3"
    assert format_percent(-0.4987, 0.018) == "-49.9% ± 1.8%"
    assert format_percent(0.25) == "+25.0%" and format_percent(math.nan) == ""
