"""Full-information references: each LQG design's law on the simulator's true state.

**A reference, not a deployable policy.** These controllers read the simulator's state
(:func:`true_state_reader`, through :func:`baselines.aware.plant_reader`, the hook the
``test_model`` designs read the heading and the tension with): every node's displacement and
velocity, and on the VIV tasks the wake oscillators' ``w`` and ``w'``, which no sensor of the
task measures. They are causal (the state of now, no future) and are scored by the same
evaluation as every policy; their cost ``J_full`` says what better estimation alone could buy a
design: ``J_design - J_full`` is the estimation part of its headroom, ``J_full - J_clair`` (the
clairvoyant bound, :mod:`results.bounds`) what knowing the future adds (docs/suite.md).

How: each period the design's Kalman filter runs its measurement update as usual, but on the
*true signals* (the exact, noise-free and fault-free top displacement and slope of the
simulator, instead of the observation); then its plant-state estimate (``x``, and the wake's
``w, w'`` in the coupled model) is overwritten by the true state. What the filter still
estimates are the design's disturbance states (the vessel's constant force, the static drag),
which are not states of the simulator but the design's model of the loads: they are learnt
from the one-period prediction residuals of the true state. The law (the LQR on the augmented
state, the actuator-aware one, the tension-scheduled one) is the design's own. The sensors-only
path of the observation is never read: a test feeds the references noise in place of the
observation and checks their actions do not change.

On the sensor-fault tasks the reference is :class:`LQGFullInformation` (faults act on the sensors
only, and the true signals have none).
"""

from __future__ import annotations

import numpy as np

from baselines.aware import LQGActuatorController, LQGHeaveController, plant_reader
from baselines.lqg import LQGController
from baselines.offshore import LQGOffshoreController
from baselines.vibration import LQGVibrationController
from baselines.wake_lqg import LQGWakeController
from riser_gym.linear import state_of

__all__ = [
    "LQGActuatorFullInformation",
    "LQGFullInformation",
    "LQGHeaveFullInformation",
    "LQGOffshoreFullInformation",
    "LQGVibrationFullInformation",
    "LQGWakeFullInformation",
    "REFERENCES",
    "true_state_reader",
]


def true_state_reader(env):
    """A function of no arguments returning ``(displacement, velocity, wake, h)`` now for the
    simulator of ``env`` (the envs :func:`baselines.aware.plant_reader` accepts): ``(n, 3, N + 1)``
    fields [m], [m/s], ``(n, 2, N + 1)`` wake ``w, w'`` (copies) and the element length ``h`` [m]
    ``(n,)``. Privileged: no sensor measures them."""

    def read(sim):
        wake = np.stack([sim.wake_variable, sim.wake_rate], axis=1)
        return sim.displacement.copy(), sim.velocity.copy(), wake.copy(), np.full(sim.num_envs, sim.h)

    return plant_reader(env, read)


def exact_signals(displacement: np.ndarray, h) -> dict[str, np.ndarray]:
    """The true top displacement and slope ``(n, 3)`` (the env's second-order one-sided slope)."""
    slope = (3.0 * displacement[:, :, -1] - 4.0 * displacement[:, :, -2] + displacement[:, :, -3]) / (2.0 * h)
    return {"displacement": displacement[:, :, -1].copy(), "slope": slope}


class _FullInformation:
    """The mixin: the filter's update on the true signals, its plant state replaced by the true one."""

    def __init__(self, true_state=None, **kwargs) -> None:
        if not callable(true_state):
            raise ValueError(f"{type(self).__name__} needs true_state, a function returning the true state (from_env)")
        super().__init__(**kwargs)
        self.true_state = true_state

    @classmethod
    def from_env(cls, env, **kwargs):
        kwargs.setdefault("true_state", true_state_reader(env))
        return super().from_env(env, **kwargs)

    def filter_update(self, m: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        displacement, velocity, wake, h = self.true_state()
        n = len(displacement)
        if np.shape(m["displacement"])[0] != n:
            raise ValueError(f"the true state has {n} envs, the measurements {np.shape(m['displacement'])[0]}")
        signals = self._framed(exact_signals(displacement, h[:, None]))
        posteriors = super().filter_update(signals)
        self._write_true_state(posteriors, displacement, velocity, wake)
        return posteriors

    def _framed(self, signals: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        return signals

    def _write_true_state(self, posteriors, displacement, velocity, wake) -> None:
        for i, a in enumerate(self.axes):  # in place: the posteriors are the filter's state
            posteriors[a.axis][:, : a.n_x] = state_of(displacement, velocity, i)


class LQGFullInformation(_FullInformation, LQGController):
    """``lqg_full``: LQG's LQR (with its disturbance filter) on the true state. A privileged
    reference, not a deployable policy (module docstring). ``true_state``: a function returning
    :func:`true_state_reader`'s tuple (``from_env`` reads the env's simulator)."""

    def __repr__(self) -> str:
        return f"LQGFullInformation({self.design})"


class LQGActuatorFullInformation(_FullInformation, LQGActuatorController):
    """``lqg_actuator_full``: the actuator-aware LQR on the true plant state (its own model of
    the thrusters' state, which its commands determine). A privileged reference (module docstring)."""

    def __repr__(self) -> str:
        return f"LQGActuatorFullInformation({self.actuator}, {self.design})"


class LQGHeaveFullInformation(_FullInformation, LQGHeaveController):
    """``lqg_heave_full``: the tension-scheduled LQR on the true state. A privileged reference
    (module docstring)."""

    def __repr__(self) -> str:
        return f"LQGHeaveFullInformation({self.design})"


class LQGWakeFullInformation(_FullInformation, LQGWakeController):
    """``lqg_wake_full``: the wake-aware LQR on the true riser state and the true wake variables
    (``w, w'`` on the nodes in current), in the current's frame. A privileged reference (module
    docstring)."""

    def _framed(self, signals):
        return {key: self._to_frame(value) for key, value in signals.items()}

    def _write_true_state(self, posteriors, displacement, velocity, wake) -> None:
        if self._priors is None:  # no wake model: LQG's
            return super()._write_true_state(posteriors, displacement, velocity, wake)
        c, s = self._turn[:, 0, None, None], self._turn[:, 1, None, None]
        fields = np.stack([displacement, velocity])  # (2, n, 3, N + 1)
        inline = c * fields[:, :, 0] + s * fields[:, :, 1]
        cross = -s * fields[:, :, 0] + c * fields[:, :, 1]
        inline_axis, cross_axis, axial_axis = self.axes
        n_x = inline_axis.n_x
        posteriors[inline_axis.axis][:, :n_x] = np.concatenate([inline[0][:, 1:], inline[1][:, 1:]], axis=1)
        model = self.wake_model
        z = posteriors[cross_axis.axis]
        z[:, model.riser_entries] = np.concatenate([cross[0][:, 1:], cross[1][:, 1:]], axis=1)
        z[:, model.wake_entries] = np.concatenate([wake[:, 0, model.nodes], wake[:, 1, model.nodes]], axis=1)
        posteriors[axial_axis.axis][:, : axial_axis.n_x] = state_of(displacement, velocity, 2)

    def __repr__(self) -> str:
        return f"LQGWakeFullInformation({self.viv}, {self.design})"


class LQGVibrationFullInformation(_FullInformation, LQGVibrationController):
    """``lqg_vibration_full``: the LQR on the vibration about the mean shape (the v2 VIV cost), with
    the current's drag as its static load, on the true riser state. A privileged reference (module
    docstring); the wake's variables are not in this design's model, so it does not read them."""

    def __repr__(self) -> str:
        return f"LQGVibrationFullInformation({self.viv}, {self.design})"


class LQGOffshoreFullInformation(_FullInformation, LQGOffshoreController):
    """``lqg_offshore_full``: the composed offshore design (the actuator's law on the VIV plant) on
    the true plant state; its fault-aware filter reads the true signals, which have no faults, and
    still estimates the loads' disturbance states and the sensors' biases (zero on true signals). A
    privileged reference (module docstring)."""

    def __repr__(self) -> str:
        return f"LQGOffshoreFullInformation({self.viv}, {self.actuator}, {self.design})"


#: The references by name, and the design each is the full-information form of.
REFERENCES: dict[str, type] = {
    "lqg_full": LQGFullInformation,
    "lqg_actuator_full": LQGActuatorFullInformation,
    "lqg_heave_full": LQGHeaveFullInformation,
    "lqg_wake_full": LQGWakeFullInformation,
    "lqg_vibration_full": LQGVibrationFullInformation,
    "lqg_offshore_full": LQGOffshoreFullInformation,
}
