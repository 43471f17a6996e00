"""The one validation helper for numbers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from riser_gym.checks import check_integer, check_number


def test_integers():
    assert check_integer("num_envs", np.int64(3), 1) == 3 and isinstance(check_integer("n", 3), int)
    for bad in (True, 2.0, "3", 0):
        with pytest.raises(ValueError, match=r"num_envs must be an integer >= 1, got"):
            check_integer("num_envs", bad, 1)


@pytest.mark.parametrize(
    "value, kwargs, message",
    [
        (math.nan, {}, "x must be a finite number, got nan"),
        (True, {"low": 0.0}, "x must be a finite number >= 0, got True"),
        (0.0, {"low": 0.0, "low_open": True}, "x must be a finite number > 0, got 0.0"),
        (1.0, {"low": 0.0, "high": 1.0, "high_open": True}, "x must be a finite number in [0, 1), got 1.0"),
        (2.0, {"high": 1.0}, "x must be a finite number <= 1, got 2.0"),
    ],
)
def test_numbers_name_the_parameter_and_the_range(value, kwargs, message):
    with pytest.raises(ValueError) as error:
        check_number("x", value, **kwargs)
    assert str(error.value) == message


def test_numbers_in_range_pass_as_floats():
    assert check_number("alpha", np.float32(0.5), 0.0, 1.0) == 0.5
    assert check_number("alpha", 1, 0.0, 1.0) == 1.0
