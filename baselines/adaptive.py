"""The paper's adaptive robust boundary law (14)-(21) and the sgn comparison law (58)-(61).

With ``z_p = p_t(l) + k l p'(l)`` (likewise ``z_q``, ``z_r``), MODEL.md "The reference
controllers":

    u = -M_hat k l p_t'(l) - tanh(z_p) D_hat_p - 2 kappa_p p_t(l)          (v, w alike)
    dM_hat/dt   = Proj( k l [p_t'(l) z_p + q_t'(l) z_q + r_t'(l) z_r] ) - mu_1 M_hat
    dD_hat_p/dt = z_p tanh(z_p) - mu_2 D_hat_p                   (q: mu_3, r: mu_4)
    Proj(x) = 0 if (M_hat >= M_max and x > 0) or (M_hat <= M_min and x < 0), else x

The comparison law of [37] uses ``sgn(z)`` and the true disturbance bounds ``D_p, D_q, D_r``
in place of ``tanh(z)`` and ``D_hat``, and keeps only the ``M_hat`` law.

Discrete time: the force of a call uses the estimates at the start of the call; the
estimates then take one explicit-Euler step of length ``dt`` (the control period in
``predict``, the simulator step in the paper study) and ``M_hat`` is clipped to
``[M_min, M_max]``, so the projection's invariant holds in discrete time too (Euler can
step past a bound by ``dt`` times the rate; the clip undoes exactly that).

The paper prints the adaptation laws with unit gains (no ``Gamma``), as does MODEL.md; with
SI signals the rates are tiny next to the estimated quantities (``dM_hat/dt`` is of order
``1e-4 kg/s`` against ``M = 9.6e6 kg``), so over a 100 s run the estimates hardly move from
their initial values and the law acts, in effect, as the velocity damper
``-2 kappa p_t(l)``. The optional ``gamma_mass`` and ``gamma_disturbance`` (default 1, the
paper's law) scale the two rates for anyone who wants to study adaptation.

Initial estimates and projection bounds (the paper gives none): ``M_hat(0) = 0``,
``D_hat(0) = 0``, ``[M_min, M_max] = [0, 2 M]`` with ``M = 9.6e6 kg``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from baselines.base import BoundaryPolicy, check_non_negative, check_positive
from riser_gym.measurements import ForceLimits, ObservationScales
from riser_gym.params import RiserParams

__all__ = [
    "PAPER_DISTURBANCE_BOUNDS",
    "AdaptiveGains",
    "AdaptiveRobustController",
    "SgnAdaptiveController",
    "project",
]

_PAPER = RiserParams()

#: ``(D_p, D_q, D_r)`` [N]: bounds of Section IV's vessel disturbances,
#: ``1e5 (1 + 0.2 + 0.1 + 0.1)`` and ``1e4 (3 + 0.2)``.
PAPER_DISTURBANCE_BOUNDS = (1.4e5, 1.4e5, 3.2e4)


def project(rate, estimate, lower: float, upper: float) -> np.ndarray:
    """The paper's projection (21): ``rate``, zeroed where it would push ``estimate`` past a bound.

    ``Proj(x) = 0`` if ``estimate >= upper`` and ``x > 0``, or ``estimate <= lower`` and
    ``x < 0``; else ``x``. Element-wise over arrays of equal shape.
    """
    rate = np.asarray(rate, dtype=float)
    estimate = np.asarray(estimate, dtype=float)
    blocked = ((estimate >= upper) & (rate > 0.0)) | ((estimate <= lower) & (rate < 0.0))
    return np.where(blocked, 0.0, rate)


@dataclass(frozen=True)
class AdaptiveGains:
    """Design parameters of the adaptive laws; defaults are the paper's Section IV values.

    Attributes:
        k: the ``k`` of ``z = x_t(l) + k l x'(l)`` [1/s].
        kappa_p, kappa_q, kappa_r: velocity gains; the law feeds back ``2 kappa`` [N s/m].
        mu_1: leakage of ``M_hat`` [1/s].
        mu_2, mu_3, mu_4: leakage of ``D_hat_p, D_hat_q, D_hat_r`` [1/s].
        riser_length: ``l`` [m].
        mass_initial: ``M_hat(0)`` [kg].
        mass_min, mass_max: projection bounds ``[M_min, M_max]`` of ``M_hat`` [kg].
        disturbance_initial: ``D_hat(0)`` [N], one value for all three axes.
        gamma_mass, gamma_disturbance: adaptation gains on the ``M_hat`` and ``D_hat`` rates
            (1 in the paper).
    """

    k: float = 1e-4
    kappa_p: float = 2e6
    kappa_q: float = 2e6
    kappa_r: float = 5e5
    mu_1: float = 1e-4
    mu_2: float = 1e-4
    mu_3: float = 1e-4
    mu_4: float = 1e-4
    riser_length: float = _PAPER.l
    mass_initial: float = 0.0
    mass_min: float = 0.0
    mass_max: float = 2.0 * _PAPER.M
    disturbance_initial: float = 0.0
    gamma_mass: float = 1.0
    gamma_disturbance: float = 1.0

    _POSITIVE = ("k", "kappa_p", "kappa_q", "kappa_r", "mu_1", "mu_2", "mu_3", "mu_4", "riser_length")
    _NON_NEGATIVE = ("mass_initial", "mass_min", "mass_max", "disturbance_initial")
    _GAINS = ("gamma_mass", "gamma_disturbance")

    def __post_init__(self) -> None:
        for name in self._POSITIVE + self._GAINS:
            object.__setattr__(self, name, check_positive("AdaptiveGains", name, getattr(self, name)))
        for name in self._NON_NEGATIVE:
            object.__setattr__(self, name, check_non_negative("AdaptiveGains", name, getattr(self, name)))
        if self.mass_max <= self.mass_min:
            raise ValueError(f"AdaptiveGains.mass_max must be > mass_min, got [{self.mass_min}, {self.mass_max}]")
        if not self.mass_min <= self.mass_initial <= self.mass_max:
            raise ValueError(
                f"AdaptiveGains.mass_initial must lie in [mass_min, mass_max] = "
                f"[{self.mass_min}, {self.mass_max}], got {self.mass_initial}"
            )

    @property
    def kl(self) -> float:
        """``k l`` [m/s]: the weight of the top slope in ``z``."""
        return self.k * self.riser_length

    @property
    def kappa(self) -> np.ndarray:
        """``(kappa_p, kappa_q, kappa_r)``."""
        return np.array([self.kappa_p, self.kappa_q, self.kappa_r])

    @property
    def mu_disturbance(self) -> np.ndarray:
        """``(mu_2, mu_3, mu_4)``: leakage of ``D_hat_p, D_hat_q, D_hat_r``."""
        return np.array([self.mu_2, self.mu_3, self.mu_4])


class AdaptiveRobustController(BoundaryPolicy):
    """The paper's adaptive robust law (14)-(21): tanh robust term, projected ``M_hat``.

    Args:
        gains: :class:`AdaptiveGains` (defaults: the paper's Section IV).
        scales, limits, control_dt: see :class:`baselines.base.BoundaryPolicy`.

    Readable states, one row per env of the current batch: :attr:`mass_estimate` ``(n,)``
    and :attr:`disturbance_bound_estimate` ``(n, 3)``.
    """

    def __init__(
        self,
        gains: AdaptiveGains | None = None,
        scales: ObservationScales | None = None,
        limits: ForceLimits | None = None,
        control_dt: float = 0.1,
    ) -> None:
        super().__init__(scales=scales, limits=limits, control_dt=control_dt)
        self.gains = AdaptiveGains() if gains is None else gains
        if not isinstance(self.gains, AdaptiveGains):
            raise ValueError(f"gains must be AdaptiveGains, got {type(self.gains).__name__}")

    def _initial_state(self, n: int) -> dict[str, np.ndarray]:
        return {
            "mass_estimate": np.full(n, self.gains.mass_initial),
            "disturbance_bound_estimate": np.full((n, 3), self.gains.disturbance_initial),
        }

    @property
    def mass_estimate(self) -> np.ndarray:
        """``M_hat`` [kg] per env, ``(n,)``."""
        return self._state.get("mass_estimate", np.zeros(0)).copy()

    @property
    def disturbance_bound_estimate(self) -> np.ndarray:
        """``(D_hat_p, D_hat_q, D_hat_r)`` [N] per env, ``(n, 3)``."""
        return self._state.get("disturbance_bound_estimate", np.zeros((0, 3))).copy()

    def _robust_term(self, z: np.ndarray) -> np.ndarray:
        """``tanh(z) D_hat`` [N], ``(n, 3)``."""
        return np.tanh(z) * self._state["disturbance_bound_estimate"]

    def _advance_disturbance_bound(self, z: np.ndarray, dt: float) -> None:
        g = self.gains
        d_hat = self._state["disturbance_bound_estimate"]
        rate = g.gamma_disturbance * z * np.tanh(z) - g.mu_disturbance * d_hat
        d_hat += dt * rate

    def _law(self, m: dict[str, np.ndarray], dt: float) -> np.ndarray:
        g = self.gains
        z = m["velocity"] + g.kl * m["slope"]
        m_hat = self._state["mass_estimate"]
        force = -m_hat[:, None] * g.kl * m["slope_rate"] - self._robust_term(z) - 2.0 * g.kappa * m["velocity"]
        mass_rate = project(g.gamma_mass * g.kl * np.sum(m["slope_rate"] * z, axis=1), m_hat, g.mass_min, g.mass_max)
        m_hat += dt * (mass_rate - g.mu_1 * m_hat)
        np.clip(m_hat, g.mass_min, g.mass_max, out=m_hat)
        self._advance_disturbance_bound(z, dt)
        return force


class SgnAdaptiveController(AdaptiveRobustController):
    """The comparison law (58)-(61) of [37]: ``sgn(z)`` times the true bounds, projected ``M_hat``.

    Args:
        gains: :class:`AdaptiveGains` (its ``mu_2..mu_4``, ``disturbance_initial`` and
            ``gamma_disturbance`` are unused).
        disturbance_bounds: ``(D_p, D_q, D_r)`` [N], default :data:`PAPER_DISTURBANCE_BOUNDS`.
        scales, limits, control_dt: see :class:`baselines.base.BoundaryPolicy`.

    :attr:`disturbance_bound_estimate` reads the fixed bounds.
    """

    def __init__(
        self,
        gains: AdaptiveGains | None = None,
        disturbance_bounds=PAPER_DISTURBANCE_BOUNDS,
        scales: ObservationScales | None = None,
        limits: ForceLimits | None = None,
        control_dt: float = 0.1,
    ) -> None:
        super().__init__(gains=gains, scales=scales, limits=limits, control_dt=control_dt)
        bounds = tuple(disturbance_bounds)
        if len(bounds) != 3:
            raise ValueError(f"disturbance_bounds must have 3 entries (D_p, D_q, D_r), got {bounds!r}")
        self.disturbance_bounds = np.array(
            [check_non_negative("SgnAdaptiveController", f"disturbance_bounds[{i}]", b) for i, b in enumerate(bounds)]
        )

    def _initial_state(self, n: int) -> dict[str, np.ndarray]:
        return {"mass_estimate": np.full(n, self.gains.mass_initial)}

    @property
    def disturbance_bound_estimate(self) -> np.ndarray:
        """The fixed ``(D_p, D_q, D_r)`` [N], one row per env, ``(n, 3)``."""
        return np.tile(self.disturbance_bounds, (self._num_envs, 1))

    def _robust_term(self, z: np.ndarray) -> np.ndarray:
        return np.sign(z) * self.disturbance_bounds

    def _advance_disturbance_bound(self, z: np.ndarray, dt: float) -> None:
        pass
