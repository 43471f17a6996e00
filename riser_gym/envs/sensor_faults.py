"""Sensor faults: dropouts, drifting biases and outliers on the six top-end sensors.

Without a model (``TaskConfig.sensor_faults=None``, the default) every sample is the exact top
value plus the white noise of ``displacement_noise`` / ``slope_noise``, as the project always
had. With :class:`SensorFaults` each of the six sampled signals (the laser sensors on ``p, q,
r`` and the three inclinometers; index ``k`` as in the observation, 0-2 displacement, 3-5
slope) has three independent faults, advanced once per control period ``dt``:

* **dropout**: a two-state Markov chain (valid, dropped) in continuous time with failure rate
  ``lambda_f`` and recovery rate ``lambda_r`` [1/s], sampled exactly at the periods: with
  ``pi = lambda_f / (lambda_f + lambda_r)`` (the stationary dropped fraction) and
  ``g = 1 - exp(-(lambda_f + lambda_r) dt)``, a valid sensor drops with probability ``pi g``,
  a dropped one recovers with probability ``(1 - pi) g``. A dropped sensor repeats its last
  valid sample (a DAQ's sample-and-hold: the controller gets a stale value, and the
  observation's validity mask says so);
* **bias drift**: ``b_k = b_{k-1} + sigma_b sqrt(dt) z_k`` (a random walk, ``Var b = sigma_b^2 t``),
  ``sigma_b`` the ``displacement_bias_drift`` [m/sqrt(s)] or ``slope_bias_drift``
  [rad/sqrt(s)];
* **outliers**: with probability ``outlier_probability`` per sample, a spike
  ``A z'_k`` is added, ``A`` the ``displacement_outlier_scale`` [m] or ``slope_outlier_scale``
  [rad].

A valid sample is ``exact + noise + b_k + spike_k``; a dropped one is the previous sample
(itself the last valid one). The rates of the observation stay the backward differences of
these samples (zero while a sensor is held, a jump when it recovers: what a controller that
differences its DAQ's samples computes). The observation gains six entries after the twelve
signals: 1.0 where the sample is valid, 0.0 where it is held.

Every episode starts calibrated and healthy: at a reset all sensors are valid, the biases zero,
and the reset sample is fault-free; no draw is made at a reset.

Randomness, per env and per period, from the env's generator, after the sensor noise's
``standard_normal(6)`` (so that the tasks without faults draw exactly what they drew before):
``u = rng.random(12)``, then ``z = rng.standard_normal(12)``; ``u[:6]`` decides the six dropout
transitions, ``u[6:]`` the six outliers (``u < outlier_probability``), ``z[:6]`` are the bias
steps and ``z[6:]`` the spikes' sizes. All twelve of each are drawn every period whatever the
parameters, so the stream does not depend on which faults are on.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from riser_gym.checks import check_number
from riser_gym.measurements import VALIDITY_MASK_SIZE

__all__ = ["LEVELS", "LEVELS_V2", "SENSOR_COUNT", "SensorFaultState", "SensorFaults"]

#: The sampled sensors: laser displacement sensors on p, q, r, then the three inclinometers.
SENSOR_COUNT = VALIDITY_MASK_SIZE
#: Allowed ranges of :class:`SensorFaults`' fields.
MAX_RATE = 1.0e3  # [1/s], of the failure and recovery rates
MAX_DRIFT = 1.0e3  # [m/sqrt(s)] and [rad/sqrt(s)]
MAX_OUTLIER_SCALE = 1.0e3  # [m] and [rad]


@dataclass(frozen=True)
class SensorFaults:
    """The fault processes of the six top-end sensors, independent per sensor (module docstring).

    Attributes:
        failure_rate: ``lambda_f`` [1/s], a valid sensor's rate of dropping out, in [0, 1e3].
        recovery_rate: ``lambda_r`` [1/s], a dropped sensor's rate of coming back, in (0, 1e3]
            (the mean outage lasts ``1 / lambda_r`` s).
        displacement_bias_drift: ``sigma_b`` [m/sqrt(s)] of the laser sensors' bias random walk,
            in [0, 1e3].
        slope_bias_drift: ``sigma_b`` [rad/sqrt(s)] of the inclinometers', in [0, 1e3].
        outlier_probability: the probability of a spike per sample, in [0, 1].
        displacement_outlier_scale: the standard deviation [m] of a laser sensor's spike, in
            [0, 1e3].
        slope_outlier_scale: the standard deviation [rad] of an inclinometer's spike, in [0, 1e3].
    """

    failure_rate: float = 0.0
    recovery_rate: float = 1.0
    displacement_bias_drift: float = 0.0
    slope_bias_drift: float = 0.0
    outlier_probability: float = 0.0
    displacement_outlier_scale: float = 0.0
    slope_outlier_scale: float = 0.0

    def __post_init__(self) -> None:
        highs = {
            "failure_rate": MAX_RATE,
            "displacement_bias_drift": MAX_DRIFT,
            "slope_bias_drift": MAX_DRIFT,
            "outlier_probability": 1.0,
            "displacement_outlier_scale": MAX_OUTLIER_SCALE,
            "slope_outlier_scale": MAX_OUTLIER_SCALE,
        }
        for name, high in highs.items():
            object.__setattr__(self, name, check_number(f"sensor_faults.{name}", getattr(self, name), 0.0, high))
        rate = check_number("sensor_faults.recovery_rate", self.recovery_rate, 0.0, MAX_RATE, low_open=True)
        object.__setattr__(self, "recovery_rate", rate)

    @property
    def dropout_fraction(self) -> float:
        """The chain's stationary probability of a dropped sensor, ``lambda_f / (lambda_f + lambda_r)``."""
        return self.failure_rate / (self.failure_rate + self.recovery_rate)

    def transition_probabilities(self, control_dt: float) -> tuple[float, float]:
        """``(P(valid -> dropped), P(dropped -> valid))`` over one period of ``control_dt`` s."""
        mixing = -math.expm1(-(self.failure_rate + self.recovery_rate) * control_dt)
        return self.dropout_fraction * mixing, (1.0 - self.dropout_fraction) * mixing


class SensorFaultState:
    """:class:`SensorFaults` on a batch of ``num_envs`` envs: each sensor's validity and bias."""

    def __init__(self, faults: SensorFaults, num_envs: int, control_dt: float) -> None:
        self.faults = faults
        self.p_fail, self.p_recover = faults.transition_probabilities(control_dt)
        kinds = np.repeat([0, 1], 3)  # displacement sensors, then inclinometers
        drifts = np.array([faults.displacement_bias_drift, faults.slope_bias_drift])
        self.bias_step = drifts[kinds] * math.sqrt(control_dt)
        self.outlier_scale = np.array([faults.displacement_outlier_scale, faults.slope_outlier_scale])[kinds]
        self.valid = np.ones((num_envs, SENSOR_COUNT), dtype=bool)
        self.bias = np.zeros((num_envs, SENSOR_COUNT))

    def reset(self, ids) -> None:
        """Healthy, calibrated sensors in envs ``ids``."""
        self.valid[ids] = True
        self.bias[ids] = 0.0

    def advance(self, envs, rngs: Sequence[np.random.Generator], noise: np.ndarray) -> np.ndarray:
        """One period of ``envs``' faults: updates :attr:`valid` and :attr:`bias`, returns the
        sensors' error ``(num_envs, 6)`` (``noise`` plus bias and spikes; a new array)."""
        error = noise.copy()
        for e in envs:
            rng = rngs[e]
            u = rng.random(2 * SENSOR_COUNT)
            z = rng.standard_normal(2 * SENSOR_COUNT)
            fault, spike = u[:SENSOR_COUNT], u[SENSOR_COUNT:]
            self.valid[e] = np.where(self.valid[e], fault >= self.p_fail, fault < self.p_recover)
            self.bias[e] += self.bias_step * z[:SENSOR_COUNT]
            outlier = spike < self.faults.outlier_probability
            error[e] += self.bias[e] + np.where(outlier, self.outlier_scale * z[SENSOR_COUNT:], 0.0)
        return error


#: The sensor-fault levels of the task suite: JSON-safe ``TaskConfig`` kwargs for a training split
#: and a disjoint test split, on top of the random task's kwargs. A level is its fault rate; the
#: test split has the training split's stationary dropped fraction but outages twice as long and
#: half as frequent, and outliers twice as frequent: other fault statistics than training saw
#: (docs/scenarios/sensor_faults.md).
LEVELS = {
    "easy": {
        "train": {
            "sensor_faults": {
                "failure_rate": 0.01,
                "recovery_rate": 1.0,
                "displacement_bias_drift": 0.001,
                "slope_bias_drift": 1e-06,
                "outlier_probability": 0.0002,
                "displacement_outlier_scale": 0.05,
                "slope_outlier_scale": 5e-05,
            }
        },
        "test": {
            "sensor_faults": {
                "failure_rate": 0.005,
                "recovery_rate": 0.5,
                "displacement_bias_drift": 0.001,
                "slope_bias_drift": 1e-06,
                "outlier_probability": 0.0004,
                "displacement_outlier_scale": 0.05,
                "slope_outlier_scale": 5e-05,
            }
        },
    },
    "medium": {
        "train": {
            "sensor_faults": {
                "failure_rate": 0.03,
                "recovery_rate": 0.5,
                "displacement_bias_drift": 0.003,
                "slope_bias_drift": 3e-06,
                "outlier_probability": 0.001,
                "displacement_outlier_scale": 0.2,
                "slope_outlier_scale": 0.0002,
            }
        },
        "test": {
            "sensor_faults": {
                "failure_rate": 0.015,
                "recovery_rate": 0.25,
                "displacement_bias_drift": 0.003,
                "slope_bias_drift": 3e-06,
                "outlier_probability": 0.002,
                "displacement_outlier_scale": 0.2,
                "slope_outlier_scale": 0.0002,
            }
        },
    },
    "hard": {
        "train": {
            "sensor_faults": {
                "failure_rate": 0.1,
                "recovery_rate": 0.3,
                "displacement_bias_drift": 0.01,
                "slope_bias_drift": 1e-05,
                "outlier_probability": 0.005,
                "displacement_outlier_scale": 1.0,
                "slope_outlier_scale": 0.001,
            }
        },
        "test": {
            "sensor_faults": {
                "failure_rate": 0.05,
                "recovery_rate": 0.15,
                "displacement_bias_drift": 0.01,
                "slope_bias_drift": 1e-05,
                "outlier_probability": 0.01,
                "displacement_outlier_scale": 1.0,
                "slope_outlier_scale": 0.001,
            }
        },
    },
}


#: Version 2 of the levels (issue 34; :mod:`riser_gym.scenarios`): version 1's, unchanged; the
#: suite's criterion on the hard level (the mechanism off lowers the best design's cost by at least
#: 20 %) is measured by ``python -m results.studies.mechanism.criterion`` (docs/suite.md).
LEVELS_V2 = LEVELS
