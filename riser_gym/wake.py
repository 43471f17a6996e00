"""Vortex-induced vibration with lock-in: a van der Pol wake oscillator on every node
(Facchinetti, de Langre, Biolley 2004, J. Fluids Struct. 19, 123-140; docs/scenarios/viv.md).

On node ``i`` (1..N) a wake variable ``w_i`` (the paper's ``q``: twice the lift coefficient over
``C_L0``) obeys

    w'' + eps Omega_i (w^2 - 1) w' + Omega_i^2 w = (A / D) y_i'',   Omega_i = 2 pi St U_i / D

with ``y = -sin(theta) p + cos(theta) q`` the cross-flow displacement (``theta`` the current's
heading in the p-q plane) and ``y''`` the node's cross-flow acceleration (the paper's
acceleration coupling). The wake acts on the riser per unit length with

    cross-flow lift        1/4 rho_w U^2 D C_L0 w               (along e_y = (-sin theta, cos theta))
    in-line mean drag      1/2 rho_w C_D D U^2                  (along e_x = (cos theta, sin theta))
    fluid-added damping    -gamma Omega rho_w D^2 y'            (gamma = C_D / (4 pi St), cross-flow)

The added mass is not added: the riser's ``rho`` (500 kg/m) is read as including it (with
``C_M = 1`` it is ``rho_w pi D^2 / 4`` = 201 kg/m at D = 0.5 m), so the wake leaves the riser's
mass matrix, and with it the base model's natural frequencies, unchanged.

Three current profiles, each with one speed ``U``: ``uniform`` (``U`` at every depth),
``sheared`` (``U (a + (1 - a) s / l)``, fastest at the surface, like the base model's current)
and ``stepped`` (``U`` over the lowest ``step_fraction`` of the riser, still water above: the
set-up of Chaplin et al. 2005, J. Fluids Struct. 21, 3-24, with 45 % in current). Where the
water is still the wake is frozen (no coupling, no force).

:class:`WakeOscillator` is one episode's condition (what the simulator takes, through
:meth:`RiserSimulator.set_wake`); :class:`WakeCurrent` is the task's range of conditions
(``TaskConfig(viv={...})``), drawn per episode. :func:`cylinder_response` is the paper's single
elastically mounted cylinder, stepped with the same wake arithmetic as the riser's kernel (the
lock-in checks). :data:`LEVELS` are the task suite's levels.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numba as nb
import numpy as np

from riser_gym._kernel import wake_first_half, wake_second_half
from riser_gym.checks import check_number

__all__ = [
    "LEVELS",
    "LEVELS_V2",
    "PROFILES",
    "WakeCurrent",
    "WakeOscillator",
    "cylinder_response",
    "linear_lock_in_band",
    "tuned_amplitude",
]

PROFILES = ("uniform", "sheared", "stepped")
#: The largest current speed [m/s] accepted (a wake frequency beyond any riser's modes).
MAX_SPEED = 5.0


def _pair(name: str, value, low: float, high: float) -> tuple[float, float]:
    """A ``(low, high)`` range inside ``[low, high]``, its low end not above its high one."""
    try:
        a, b = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a (low, high) pair in [{low:g}, {high:g}], got {value!r}") from None
    check_number(f"{name}[0]", a, low, high)
    check_number(f"{name}[1]", b, low, high)
    if a > b:
        raise ValueError(f"{name} must be a (low, high) pair with low <= high, got {value!r}")
    return (a, b)


@dataclass(frozen=True)
class WakeOscillator:
    """One episode's current and wake-oscillator constants.

    Args:
        profile: ``"uniform"``, ``"sheared"`` or ``"stepped"`` (module docstring).
        speed: the current speed ``U`` [m/s] in [0, 5] (the surface speed when sheared).
        heading: ``theta`` [rad], the current's direction in the p-q plane (0 is +p).
        step_fraction: the stepped profile's fraction of the riser in current (from the seabed), [0, 1].
        shear_floor: the sheared profile's seabed speed as a fraction of ``U``, [0, 1].
        diameter: ``D`` [m], (0, 10].
        water_density: ``rho_w`` [kg/m^3], (0, 2000].
        drag_coefficient: ``C_D`` of the mean drag and of ``gamma = C_D / (4 pi St)``, [0, 5].
        lift_coefficient: ``C_L0``, the fixed cylinder's lift amplitude, [0, 5].
        strouhal: ``St``, (0, 1].
        coupling: ``A`` of the acceleration coupling, [0, 100].
        van_der_pol: ``eps`` of the wake's van der Pol damping, (0, 10].

    The defaults are the paper's ``A = 12, eps = 0.3, C_L0 = 0.3, St = 0.2``; ``C_D = 1.2`` is
    the base model's current (the paper's ``gamma = 0.8`` is ``C_D = 2.0``).
    """

    profile: str = "uniform"
    speed: float = 1.0
    heading: float = 0.0
    step_fraction: float = 0.45
    shear_floor: float = 0.2
    diameter: float = 0.5
    water_density: float = 1025.0
    drag_coefficient: float = 1.2
    lift_coefficient: float = 0.3
    strouhal: float = 0.2
    coupling: float = 12.0
    van_der_pol: float = 0.3

    _RANGES = {
        "speed": (0.0, MAX_SPEED, False),
        "heading": (-10.0, 10.0, False),
        "step_fraction": (0.0, 1.0, False),
        "shear_floor": (0.0, 1.0, False),
        "diameter": (0.0, 10.0, True),
        "water_density": (0.0, 2000.0, True),
        "drag_coefficient": (0.0, 5.0, False),
        "lift_coefficient": (0.0, 5.0, False),
        "strouhal": (0.0, 1.0, True),
        "coupling": (0.0, 100.0, False),
        "van_der_pol": (0.0, 10.0, True),
    }

    def __post_init__(self) -> None:
        if self.profile not in PROFILES:
            raise ValueError(f"WakeOscillator.profile must be one of {PROFILES}, got {self.profile!r}")
        for name, (low, high, low_open) in self._RANGES.items():
            value = check_number(f"WakeOscillator.{name}", getattr(self, name), low, high, low_open=low_open)
            object.__setattr__(self, name, value)

    @property
    def added_damping_factor(self) -> float:
        """``gamma = C_D / (4 pi St)`` of the fluid-added damping ``gamma Omega rho_w D^2``."""
        return self.drag_coefficient / (4.0 * math.pi * self.strouhal)

    def speed_profile(self, s: np.ndarray, l: float) -> np.ndarray:  # noqa: E741  (the paper's riser length l)
        """``U(s)`` [m/s] at the arc lengths ``s`` (0 at the seabed) of a riser of length ``l``."""
        s = np.asarray(s, dtype=float)
        if self.profile == "uniform":
            return np.full(s.shape, self.speed)
        if self.profile == "sheared":
            return self.speed * (self.shear_floor + (1.0 - self.shear_floor) * s / l)
        return np.where(s <= self.step_fraction * l, self.speed, 0.0)

    def wake_frequency(self, speed) -> np.ndarray:
        """``Omega = 2 pi St U / D`` [rad/s], the fixed cylinder's shedding frequency."""
        return 2.0 * math.pi * self.strouhal * np.asarray(speed, dtype=float) / self.diameter


@dataclass(frozen=True)
class WakeCurrent:
    """The task's VIV scenario: the range each episode's :class:`WakeOscillator` is drawn from.

    Args:
        profile: ``"uniform"``, ``"sheared"`` or ``"stepped"``.
        speed: ``(low, high)`` [m/s] in [0, 5], uniform draw per episode.
        heading: ``(low, high)`` [rad] in [-pi, pi], uniform draw per episode.
        step_fraction: ``(low, high)`` in [0, 1] (stepped profile), uniform draw.
        shear_floor: the sheared profile's seabed fraction, [0, 1].
        diameter, water_density, drag_coefficient, lift_coefficient, strouhal, coupling,
        van_der_pol: as :class:`WakeOscillator` (fixed).
        initial_wake: each node's ``w(0)`` is uniform in ``[-initial_wake, initial_wake]``
            (drawn from the env's generator), ``w'(0) = 0``; [0, 2].

    The draws come after the task's existing ones, in the order speed, heading, step fraction,
    the ``N + 1`` initial wake values.
    """

    profile: str = "uniform"
    speed: tuple[float, float] = (0.8, 1.2)
    heading: tuple[float, float] = (0.0, 0.0)
    step_fraction: tuple[float, float] = (WakeOscillator.step_fraction, WakeOscillator.step_fraction)
    # the fixed constants: WakeOscillator's defaults (written there once)
    shear_floor: float = WakeOscillator.shear_floor
    diameter: float = WakeOscillator.diameter
    water_density: float = WakeOscillator.water_density
    drag_coefficient: float = WakeOscillator.drag_coefficient
    lift_coefficient: float = WakeOscillator.lift_coefficient
    strouhal: float = WakeOscillator.strouhal
    coupling: float = WakeOscillator.coupling
    van_der_pol: float = WakeOscillator.van_der_pol
    initial_wake: float = 0.1

    def __post_init__(self) -> None:
        if self.profile not in PROFILES:
            raise ValueError(f"viv.profile must be one of {PROFILES}, got {self.profile!r}")
        object.__setattr__(self, "speed", _pair("viv.speed", self.speed, 0.0, MAX_SPEED))
        object.__setattr__(self, "heading", _pair("viv.heading", self.heading, -math.pi, math.pi))
        object.__setattr__(self, "step_fraction", _pair("viv.step_fraction", self.step_fraction, 0.0, 1.0))
        object.__setattr__(self, "initial_wake", check_number("viv.initial_wake", self.initial_wake, 0.0, 2.0))
        for name, (low, high, low_open) in WakeOscillator._RANGES.items():
            if name in ("speed", "heading", "step_fraction"):
                continue
            value = check_number(f"viv.{name}", getattr(self, name), low, high, low_open=low_open)
            object.__setattr__(self, name, value)

    def at(self, speed: float, heading: float, step_fraction: float) -> WakeOscillator:
        """The :class:`WakeOscillator` of one condition of this range, with its fixed constants."""
        constants = {
            f.name: getattr(self, f.name) for f in fields(WakeOscillator) if f.name in self.__dataclass_fields__
        }
        constants.update(speed=speed, heading=heading, step_fraction=step_fraction)
        return WakeOscillator(**constants)

    def draw(self, rng: np.random.Generator, n_nodes: int) -> tuple[WakeOscillator, np.ndarray]:
        """One episode's :class:`WakeOscillator` and its initial wake ``w(0)``, ``(n_nodes,)``."""
        speed = float(rng.uniform(*self.speed))
        heading = float(rng.uniform(*self.heading))
        step = float(rng.uniform(*self.step_fraction))
        wake = self.at(speed, heading, step)
        initial = rng.uniform(-self.initial_wake, self.initial_wake, n_nodes)
        return wake, initial


# ---------------------------------------------------------------- the single cylinder
def linear_lock_in_band(
    mass_number: float,
    strouhal: float = WakeOscillator.strouhal,
    coupling: float = WakeOscillator.coupling,
    lift_coefficient=WakeOscillator.lift_coefficient,
):
    """The reduced-velocity band ``(U_r low, U_r high)`` of linear coupled-mode flutter (de Langre
    2006, J. Fluids Struct. 22, 783-791): without damping and nonlinearity the structure
    ``y'' + delta^2 y = M w`` and wake ``w'' + w = A y''`` (time in ``1 / Omega``) have complex
    frequencies where ``|1 - delta| < sqrt(A M)``, ``delta = 1 / (St U_r)``,
    ``M = C_L0 / (16 pi^2 St^2 mu)``."""
    forcing = lift_coefficient / (16.0 * math.pi**2 * strouhal**2 * mass_number)
    root = math.sqrt(coupling * forcing)
    high = 1.0 / (strouhal * (1.0 - root)) if root < 1.0 else math.inf
    return 1.0 / (strouhal * (1.0 + root)), high


def tuned_amplitude(
    mass_number: float,
    damping_ratio: float = 0.0,
    strouhal: float = WakeOscillator.strouhal,
    coupling: float = WakeOscillator.coupling,
    van_der_pol: float = WakeOscillator.van_der_pol,
    lift_coefficient: float = WakeOscillator.lift_coefficient,
    added_damping: float = 0.8,
) -> float:
    """Harmonic balance of the coupled oscillators at ``delta = 1`` (wake and structure tuned,
    ``U_r = 1 / St``): the amplitude ``y0 / D = (2 M / lam) sqrt(1 + A M / (eps lam))``, with
    ``lam = 2 xi + gamma / mu`` the structure's reduced damping (derived in docs/scenarios/viv.md)."""
    forcing = lift_coefficient / (16.0 * math.pi**2 * strouhal**2 * mass_number)
    lam = 2.0 * damping_ratio + added_damping / mass_number
    return 2.0 * forcing / lam * math.sqrt(1.0 + coupling * forcing / (van_der_pol * lam))


@nb.njit(cache=True)
def _cylinder_loop(y, yd, w, wd, accel, omega_s, omega_f, damping, forcing, coupling, eps, dt, n_steps, record):
    """Velocity Verlet of ``y'' = -omega_s^2 y - damping y' + forcing w`` (per unit mass, ``y`` in
    diameters) with the riser kernel's wake arithmetic (:func:`riser_gym._kernel.wake_first_half`
    and ``wake_second_half``); returns ``y`` every ``record`` steps."""
    half = 0.5 * dt
    out = np.empty(n_steps // record)
    force = -omega_s * omega_s * y + forcing * w
    implicit = 1.0 / (1.0 + half * damping)
    for k in range(n_steps):
        yd += half * (force - damping * yd)
        wd = wake_first_half(w, wd, omega_f, coupling, accel, eps, half)
        y += dt * yd
        w += dt * wd
        force = -omega_s * omega_s * y + forcing * w
        yd = (yd + half * force) * implicit
        accel = force - damping * yd
        wd = wake_second_half(w, wd, omega_f, coupling, accel, eps, half)
        if (k + 1) % record == 0:
            out[(k + 1) // record - 1] = y
    return out


def cylinder_response(
    reduced_velocity: float,
    mass_number: float,
    damping_ratio: float = 0.0,
    strouhal: float = WakeOscillator.strouhal,
    coupling: float = WakeOscillator.coupling,
    van_der_pol: float = WakeOscillator.van_der_pol,
    lift_coefficient: float = WakeOscillator.lift_coefficient,
    added_damping: float = 0.8,
    periods: int = 400,
    steps_per_period: int = 200,
    initial_wake: float = 0.1,
) -> tuple[float, float]:
    """The steady response of the paper's elastically mounted cylinder at ``U_r = U / (f_s D)``.

    The structure (per unit length, ``m = mu rho_w D^2`` with the added mass, ``y`` in diameters)
    ``y'' + (2 xi omega_s + gamma Omega_f / mu) y' + omega_s^2 y = (Omega_f^2 C_L0 / (16 pi^2 St^2 mu)) w``
    and the wake of the module docstring, time in units of ``1 / omega_s`` (``omega_s = 1``,
    ``Omega_f = St U_r``), from ``y = y' = 0``, ``w = initial_wake``, ``w' = 0``.

    Returns:
        ``(amplitude y0 / D, response frequency / structure frequency)`` over the last quarter of
        ``periods`` structure periods (amplitude: the largest ``|y|``; frequency: from the
        mean interval between upward zero crossings).
    """
    omega_f = strouhal * reduced_velocity  # Omega_f / omega_s = St U_r
    forcing = omega_f**2 * lift_coefficient / (16.0 * math.pi**2 * strouhal**2 * mass_number)
    damping = 2.0 * damping_ratio + added_damping * omega_f / mass_number
    dt = 2.0 * math.pi / max(1.0, omega_f) / steps_per_period
    n_steps = int(round(periods * 2.0 * math.pi / dt))
    record = 4
    accel = forcing * initial_wake
    y = _cylinder_loop(
        0.0, 0.0, initial_wake, 0.0, accel, 1.0, omega_f, damping, forcing, coupling, van_der_pol, dt, n_steps, record
    )
    tail = y[3 * len(y) // 4 :]
    amplitude = float(np.max(np.abs(tail)))
    up = np.flatnonzero((tail[:-1] < 0.0) & (tail[1:] >= 0.0))
    if len(up) < 3:
        return amplitude, 0.0
    # linear interpolation of the crossing times
    times = up + tail[up] / (tail[up] - tail[up + 1])
    period = np.mean(np.diff(times)) * record * dt
    return amplitude, float(2.0 * math.pi / period)


#: The task suite's VIV levels: ``TaskConfig`` kwargs (JSON-safe) for training and for a
#: disjoint test split (faster currents, deeper steps), added on top of the random task's.
#: Mode ``n`` of the riser is near ``2.43 n`` rad/s and ``Omega = 2.51 U`` rad/s at D = 0.5 m:
#: easy locks modes 1-2 in a slow uniform current, medium a sheared current over modes 1-3
#: (several lock-in cells along the depth), hard a fast stepped current (the Chaplin set-up, the
#: lower half or more in current) on modes 2-4, with the mean drag's offset on top.
LEVELS = {
    "easy": {
        "train": {"viv": {"profile": "uniform", "speed": [0.6, 0.9], "heading": [-math.pi, math.pi]}},
        "test": {"viv": {"profile": "uniform", "speed": [0.9, 1.0], "heading": [-math.pi, math.pi]}},
    },
    "medium": {
        "train": {"viv": {"profile": "sheared", "speed": [1.0, 1.5], "heading": [-math.pi, math.pi]}},
        "test": {"viv": {"profile": "sheared", "speed": [1.5, 1.7], "heading": [-math.pi, math.pi]}},
    },
    "hard": {
        "train": {
            "viv": {
                "profile": "stepped",
                "speed": [2.0, 2.8],
                "heading": [-math.pi, math.pi],
                "step_fraction": [0.5, 0.8],
            }
        },
        "test": {
            "viv": {
                "profile": "stepped",
                "speed": [2.8, 3.2],
                "heading": [-math.pi, math.pi],
                "step_fraction": [0.6, 0.9],
            }
        },
    },
}


#: Version 2 of the VIV levels (issue 34; :mod:`riser_gym.scenarios`): charged on the vibration
#: about the mean shape (``displacement_reference="mean_shape"``: the bending displacement off the
#: chord, less the mean drag's static bow; :mod:`riser_gym.envs.costs`), so that the mean drag's
#: uncontrollable bow is not the score, in currents that lock the riser's second transverse mode
#: (2.45 rad/s on the nominal plant, ``Omega = 2.51 U`` rad/s: ``U`` near 0.97 m/s), the riser
#: mode with the largest participation at the top (its top displacement over its largest, 0.016;
#: the third's 0.008, the fourth's 0.006: ``python -m results.studies.mechanism.participation``).
#: Easy: a sheared current whose upper part locks the mode; medium: the stepped current, the
#: lower half or more locked; hard: a uniform current at the mode's lock-in speed, the whole
#: riser locked. The test splits take the speeds above the training ones (and deeper steps).
LEVELS_V2 = {
    "easy": {
        "train": {
            "viv": {"profile": "sheared", "speed": [1.1, 1.3], "heading": [-math.pi, math.pi]},
            "displacement_reference": "mean_shape",
        },
        "test": {
            "viv": {"profile": "sheared", "speed": [1.3, 1.4], "heading": [-math.pi, math.pi]},
            "displacement_reference": "mean_shape",
        },
    },
    "medium": {
        "train": {
            "viv": {
                "profile": "stepped",
                "speed": [0.9, 1.0],
                "heading": [-math.pi, math.pi],
                "step_fraction": [0.5, 0.8],
            },
            "displacement_reference": "mean_shape",
        },
        "test": {
            "viv": {
                "profile": "stepped",
                "speed": [1.0, 1.05],
                "heading": [-math.pi, math.pi],
                "step_fraction": [0.6, 0.9],
            },
            "displacement_reference": "mean_shape",
        },
    },
    "hard": {
        "train": {
            "viv": {"profile": "uniform", "speed": [0.9, 1.0], "heading": [-math.pi, math.pi]},
            "displacement_reference": "mean_shape",
        },
        "test": {
            "viv": {"profile": "uniform", "speed": [1.0, 1.05], "heading": [-math.pi, math.pi]},
            "displacement_reference": "mean_shape",
        },
    },
}
