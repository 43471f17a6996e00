"""Classical baselines: per-axis PD on the vessel, and zero control.

PD feeds back the measured top displacement and velocity on each axis,

    u = -kp_p p(l) - kd_p p_t(l),   v = -kp_q q(l) - kd_q q_t(l),   w = -kp_r r(l) - kd_r r_t(l),

the classical mooring/dynamic-positioning law. The default gains are the result of the
documented search in :mod:`baselines.tune_pd` on the nominal task (see its docstring).
"""

from __future__ import annotations

import numpy as np

from baselines.base import BoundaryPolicy
from riser_gym.measurements import ForceLimits, ObservationScales

__all__ = ["TUNED_KD", "TUNED_KP", "PDController", "ZeroController"]

#: Position gains ``(kp_p, kp_q, kp_r)`` [N/m] from :mod:`baselines.tune_pd`.
TUNED_KP = (3.65e6, 3.16e6, 6.49e5)
#: Velocity gains ``(kd_p, kd_q, kd_r)`` [N s/m] from :mod:`baselines.tune_pd`.
TUNED_KD = (7.5e6, 7.5e6, 3.16e6)


def _gains(name: str, value) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as error:
        raise ValueError(f"PDController.{name} must be real numbers, got {value!r}") from error
    if arr.ndim == 0:
        arr = np.full(3, float(arr))
    if arr.shape[-1:] != (3,) or arr.ndim > 2:
        raise ValueError(f"PDController.{name} must be a number, (3,) or (n, 3), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr < 0):
        raise ValueError(f"PDController.{name} must be non-negative and finite, got {value!r}")
    return arr


class PDController(BoundaryPolicy):
    """Per-axis PD on the top displacement and velocity (stateless).

    Args:
        kp: position gains ``(kp_p, kp_q, kp_r)`` [N/m], or one for all axes, or ``(n, 3)``:
            one row per env of a batch of ``n`` (used by the gain search).
        kd: velocity gains ``(kd_p, kd_q, kd_r)`` [N s/m], shaped like ``kp``.
        scales, limits, control_dt: see :class:`baselines.base.BoundaryPolicy`.
    """

    def __init__(
        self,
        kp=TUNED_KP,
        kd=TUNED_KD,
        scales: ObservationScales | None = None,
        limits: ForceLimits | None = None,
        control_dt: float = 0.1,
    ) -> None:
        super().__init__(scales=scales, limits=limits, control_dt=control_dt)
        self.kp = _gains("kp", kp)
        self.kd = _gains("kd", kd)

    def _law(self, m: dict[str, np.ndarray], dt: float) -> np.ndarray:
        return -self.kp * m["displacement"] - self.kd * m["velocity"]


class ZeroController(BoundaryPolicy):
    """No control: ``u = v = w = 0``."""

    def _law(self, m: dict[str, np.ndarray], dt: float) -> np.ndarray:
        return np.zeros_like(m["displacement"])
