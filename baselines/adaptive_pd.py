"""PD on top of the paper's adaptive law: the adaptive robust force plus per-axis PD.

    u = u_adaptive(14) - kp_p p(l) - kd_p p_t(l)          (v, w alike)

``u_adaptive`` is :class:`baselines.adaptive.AdaptiveRobustController`'s force, with its
``M_hat`` and ``D_hat`` laws (15)-(21) running unchanged; the PD term is
:class:`baselines.classical.PDController`'s. The controller is the composition of the two
(neither law is copied): the adaptive law brings the slope feedback through ``z`` and the
robust term, the PD term the position feedback the paper's law lacks (without it the vessel
keeps the static offset of the current and the mean vessel force). The default PD gains are
the result of :mod:`baselines.tune_pd` for this law, per task, as for PD.

The adaptive part already feeds back the top velocity with ``2 kappa`` (4e6 N s/m on p, q),
more than the env's score wants of a PD law (the tuned PD's ``kd`` is 2.74e6 on the nominal
task, 1.33e6 on the random one); a PD term can only add to it, so the tuned ``kd`` on p, q is
zero and the law scores a little above the tuned PD on the nominal task and well above it on
the noisy random task, while beating the adaptive law alone on both (docs/baselines.md).
"""

from __future__ import annotations

import numpy as np

from baselines.adaptive import AdaptiveGains, AdaptiveRobustController
from baselines.base import BoundaryPolicy, env_config
from baselines.classical import PDController, task_preset
from riser_gym.measurements import ForceLimits, ObservationScales

__all__ = ["ADAPTIVE_PD_GAINS", "AdaptivePDController"]

#: PD gains ``(kp, kd)`` [N/m, N s/m] per axis ``(p, q, r)`` added to the paper's adaptive law,
#: per task preset (:func:`baselines.classical.task_preset`), from ``python -m baselines.tune_pd``.
ADAPTIVE_PD_GAINS = {
    "nominal": ((6.49e5, 6.49e5, 2.05e5), (0.0, 0.0, 5.62e5)),
    "random": ((6.49e5, 6.49e5, 1.54e5), (0.0, 0.0, 0.0)),
}


class AdaptivePDController(BoundaryPolicy):
    """The paper's adaptive robust law (14)-(21) plus per-axis PD on the top displacement and velocity.

    Args:
        kp: PD position gains ``(kp_p, kp_q, kp_r)`` [N/m], one for all axes, or ``(n, 3)``
            (one row per env of a batch; used by the gain search). Default: the nominal preset
            of :data:`ADAPTIVE_PD_GAINS` (``from_env`` picks the env's preset).
        kd: PD velocity gains [N s/m], shaped like ``kp``; they add to the adaptive law's own
            velocity feedback ``2 kappa``.
        gains: :class:`AdaptiveGains` of the adaptive part (default: the paper's).
        scales, limits, control_dt: see :class:`baselines.base.BoundaryPolicy`.

    Readable states, one row per env of the current batch (those of the adaptive part):
    :attr:`mass_estimate` ``(n,)`` and :attr:`disturbance_bound_estimate` ``(n, 3)``. They reset
    where ``episode_start`` is true and when the batch size changes.
    """

    def __init__(
        self,
        kp=ADAPTIVE_PD_GAINS["nominal"][0],
        kd=ADAPTIVE_PD_GAINS["nominal"][1],
        gains: AdaptiveGains | None = None,
        scales: ObservationScales | None = None,
        limits: ForceLimits | None = None,
        control_dt: float = 0.1,
    ) -> None:
        super().__init__(scales=scales, limits=limits, control_dt=control_dt)
        common = {"scales": self.scales, "limits": self.limits, "control_dt": self.control_dt}
        self.adaptive = AdaptiveRobustController(gains, **common)
        self.pd = PDController(kp, kd, **common)

    @classmethod
    def from_env(cls, env, **kwargs):
        """As :meth:`BoundaryPolicy.from_env`, with the PD gains of the env's task preset."""
        kp, kd = ADAPTIVE_PD_GAINS[task_preset(env_config(env))]
        kwargs.setdefault("kp", kp)
        kwargs.setdefault("kd", kd)
        return super().from_env(env, **kwargs)

    @property
    def gains(self) -> AdaptiveGains:
        """The adaptive part's :class:`AdaptiveGains`."""
        return self.adaptive.gains

    @property
    def kp(self) -> np.ndarray:
        return self.pd.kp

    @property
    def kd(self) -> np.ndarray:
        return self.pd.kd

    @property
    def mass_estimate(self) -> np.ndarray:
        """``M_hat`` [kg] per env, ``(n,)``."""
        return self.adaptive.mass_estimate

    @property
    def disturbance_bound_estimate(self) -> np.ndarray:
        """``(D_hat_p, D_hat_q, D_hat_r)`` [N] per env, ``(n, 3)``."""
        return self.adaptive.disturbance_bound_estimate

    def reset(self, num_envs: int | None = None, env_mask=None) -> None:
        super().reset(num_envs=num_envs, env_mask=env_mask)
        self.adaptive.reset(num_envs=self._num_envs if env_mask is None else None, env_mask=env_mask)

    def _law(self, m: dict[str, np.ndarray], dt: float) -> np.ndarray:
        return self.adaptive.force(m, dt) + self.pd.force(m, dt)
