"""The composed design of the ``offshore`` family (``lqg_offshore``): the scenario-aware designs'
augmentations in one filter and one law.

:mod:`baselines.aware` adds one scenario's model to LQG at a time. On the composite family
(:mod:`riser_gym.offshore`: VIV, heave, the actuator and sensor faults at once) this design adds
them together, each where it acts:

* **the plant model** is :class:`~baselines.aware.LQGVIVController`'s: the static load is the wake
  current's mean drag on the training split's profile, with its speeds' prior;
* **the law** is :class:`~baselines.aware.LQGActuatorController`'s on that plant: the LQR on
  ``xi = [x, a_prev, d, w]`` with the actuator's delay line and lag ``w``, the command limited to
  the saturation and rate limit before it is sent, and (where the env charges the vibration about
  the mean shape) the weighted output of :mod:`baselines.vibration`, ``y = Pi x - Pi x_s d_f``,
  in place of the displacement from rest (:func:`baselines.aware.actuator_axes_on`);
* **the filter** is :class:`~baselines.aware.LQGFaultsController`'s on that plant: the sensors'
  biases as random walks, dropped samples skipped, outliers gated, each env's covariance
  recursed (:func:`baselines.aware.fault_filters_on`), driven by the modelled applied force.

The heave's tension schedule (:class:`~baselines.aware.LQGHeaveController`) is not composed: the
design is at the pre-tension ``T0``. Scheduled, each grid tension would need its own actuator
LQR and fault filter (ten of each); on the v2 heave levels the schedule is measured against plain
LQG in ``results/studies/mechanism`` (docs/suite.md), which says what leaving it out costs.

With every scenario off it is LQG; each part alone is tested against its own design
(tests/baselines/test_offshore.py). ``lqg_offshore_train`` is the same design on the training
split's actuator, what a learned agent knows (:class:`LQGOffshoreTrainController`).
"""

from __future__ import annotations

import functools
from dataclasses import replace

import numpy as np

from baselines.aware import (
    LQGActuatorController,
    LQGFaultsController,
    _viv_designs,
    actuator_axes_on,
    fault_filters_on,
    training_model,
)
from baselines.base import env_config
from baselines.lqg import _designs, _disturbance_prior, _initial_shape_prior, check_stabilising
from baselines.vibration import vibration_designs, vibration_output
from riser_gym.linear import linearize
from riser_gym.measurements import ForceLimits
from riser_gym.params import RiserParams

__all__ = ["LQGOffshoreController", "offshore_designs"]


@functools.lru_cache(maxsize=8)
def offshore_designs(
    n_elements,
    control_dt,
    limits,
    weights,
    sensor_noise,
    design,
    randomization,
    current,
    about_mean_shape,
    actuator,
    drifts,
):
    """``(axes, actuator_axes, filters)``: the plant's axes (LQG's, with the wake current's drag
    where ``current`` is given, their LQR on the vibration where ``about_mean_shape``), the law's
    actuator-augmented LQR (``None`` without an actuator) and the fault-aware filters."""
    key = (n_elements, control_dt, limits, weights, sensor_noise, design, randomization)
    if about_mean_shape:
        axes = vibration_designs(*key, current)
    else:
        axes = _designs(*key) if current is None else _viv_designs(*key, current)
    params = RiserParams()
    models = linearize(params, n_elements, control_dt)
    actuator_axes = None
    if actuator is not None:
        output = (lambda a: vibration_output(a.F, a.n_x, a.n_d)) if about_mean_shape else None
        actuator_axes = check_stabilising(
            actuator_axes_on(axes, models, weights, design, actuator, output),
            "offshore design",
            f"{design}, {actuator} and the current {current}",
        )
    s = np.linspace(0.0, params.l, n_elements + 1)
    speeds = randomization.current_speed if current is None else current[1]
    priors_x = _initial_shape_prior(params, randomization, s)
    priors_d = _disturbance_prior(replace(randomization, current_speed=speeds), ForceLimits(*limits))
    filters = fault_filters_on(axes, priors_x, priors_d, control_dt, drifts)
    return axes, actuator_axes, filters


class LQGOffshoreController(LQGActuatorController, LQGFaultsController):
    """The composed design (module docstring): the actuator's law and the faults' filter on the VIV
    plant, one filter and one law.

    Args:
        viv: the ``WakeCurrent`` whose mean drag is the static load (``None``: the base current's).
        about_mean_shape: the LQR weighs the vibration about the mean shape (the v2 VIV cost).
        actuator, sensor_faults, gate: as :class:`~baselines.aware.LQGActuatorController` and
            :class:`~baselines.aware.LQGFaultsController`.
        Others: see :class:`baselines.lqg.LQGController`.

    ``from_env`` reads the training split's current (as ``lqg_viv``), the env's actuator (as
    ``lqg_actuator``: the deployed thrusters) and fault model (as ``lqg_faults``).
    """

    def __init__(self, viv=None, about_mean_shape: bool = False, **kwargs) -> None:
        super().__init__(**kwargs)
        self.viv = viv
        self.about_mean_shape = bool(about_mean_shape)
        current = None
        if viv is not None:
            current = (viv.profile, tuple(map(float, viv.speed)), tuple(map(float, viv.step_fraction)))
        drifts = None
        if self.sensor_faults is not None:
            drifts = (self.sensor_faults.displacement_bias_drift, self.sensor_faults.slope_bias_drift)
        self.axes, self.actuator_axes, self.filters = offshore_designs(
            *self.design_key, current, self.about_mean_shape, self.actuator, drifts
        )

    @classmethod
    def from_env(cls, env, **kwargs):
        config = env_config(env)
        kwargs.setdefault("viv", training_model(env, "viv"))
        kwargs.setdefault("about_mean_shape", config.displacement_reference == "mean_shape")
        return super().from_env(env, **kwargs)

    def __repr__(self) -> str:
        return (
            f"LQGOffshoreController({self.viv}, about_mean_shape={self.about_mean_shape}, {self.actuator}, "
            f"{self.sensor_faults}, {self.design})"
        )


class LQGOffshoreTrainController(LQGOffshoreController):
    """:class:`LQGOffshoreController` designed on the training split's actuator (its lag and delay;
    :func:`~baselines.aware.training_model`), scored on whatever split the env runs: the composed
    design under the same transfer as a learned agent, as ``lqg_actuator_train`` is the actuator
    design's. The rest it reads is the training split's already (the current) or the same on both
    splits (what the filter takes of the fault model: the drifts and whether outliers occur)."""

    @classmethod
    def from_env(cls, env, **kwargs):
        kwargs.setdefault("actuator", training_model(env, "actuator"))
        return super().from_env(env, **kwargs)

    def __repr__(self) -> str:
        return "LQGOffshoreTrainController" + super().__repr__().removeprefix("LQGOffshoreController")
