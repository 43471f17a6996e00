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


def test_interquartile_mean_drops_the_outer_quarters():
    from agents.reporting import iqm

    assert iqm([1.0, 2.0, 3.0, 4.0, 100.0]) == pytest.approx(3.0)  # the outlier is dropped
    assert iqm([5.0, 1.0, 3.0, 7.0]) == pytest.approx(4.0)  # the middle two of four
    assert iqm([[1.0, 2.0], [3.0, 4.0]]) == pytest.approx(2.5)  # over all values of a matrix


def test_iqm_interval_is_a_reproducible_stratified_bootstrap():
    from agents.reporting import iqm, iqm_interval

    values = np.random.default_rng(0).normal(10.0, 1.0, 40)
    point, low, high = iqm_interval(values, reps=500)
    assert point == pytest.approx(iqm(values)) and low < point < high and high - low < 1.5
    state = np.random.get_state()[1].copy()  # noqa: NPY002
    assert iqm_interval(values, reps=500) == (point, low, high)  # seeded
    np.testing.assert_array_equal(np.random.get_state()[1], state)  # noqa: NPY002 (left as it was)
    # identical samples (the deterministic nominal task's baselines): no spread
    assert iqm_interval(np.full(20, 235.9), reps=200)[1:] == pytest.approx((235.9, 235.9))
    # a (runs, tasks) matrix: the IQM over all values, the interval within the values' range
    point, low, high = iqm_interval(np.array([[1.0, 5.0], [5.0, 1.0], [3.0, 3.0], [2.0, 4.0]]), reps=500)
    assert point == pytest.approx(3.0) and 1.0 <= low < point < high <= 5.0
