"""Batched finite-difference simulator of the 3-D riser-vessel system.

The model (MODEL.md, corrected from the paper's (1)-(9)): with ``e = r' + (p'^2 + q'^2)/2``,

    rho p_tt = d/ds[T p' + EA e p'] - EI p'''' - c p_t + f_p(s, t)
    rho q_tt = d/ds[T q' + EA e q'] - EI q'''' - c q_t + f_q(s, t)
    rho r_tt = d/ds[EA e]                     - c r_t + f_r(s, t)

pinned at the seabed (``p = q = r = 0``, ``p'' = q'' = 0`` at ``s = 0``), moment-free at the
top (``p'' = q'' = 0`` at ``s = l``), where the vessel of mass M obeys

    M p_tt(l) = -[T p' + EA e p' - EI p''']_l - d_a p_t(l) + u + d_p(t)   (q, r alike)

Discretised by a discrete Lagrangian and velocity Verlet (see :mod:`riser_gym.reference`),
so that without damping and forcing a discrete energy is conserved to rounding-level drift.
The hot loop is the numba kernel :mod:`riser_gym._kernel`; ``backend="numpy"`` runs the
readable reference instead.

Two optional physical models, per env, both off by default (the base model, bit for bit):
the wake oscillators of vortex-induced vibration (:mod:`riser_gym.wake`, :meth:`RiserSimulator.set_wake`;
their state ``w, w'`` per node beside ``x, v``) and the heave-driven top tension
(:mod:`riser_gym.heave`, :meth:`RiserSimulator.set_heave`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from riser_gym import _layout as L
from riser_gym import reference
from riser_gym.checks import check_integer, check_number
from riser_gym.disturbances import (
    CurrentLoad,
    VesselDisturbance,
    resolve_distributed_load,
    resolve_vessel_disturbance,
)
from riser_gym.params import RiserParams

__all__ = ["RiserSimulator", "stable_dt"]

#: Fraction of the stability bound used when ``dt=None``.
DT_SAFETY = 0.9
#: ``dt=None`` picks a step that divides this [s], so common control periods are whole multiples.
DT_QUANTUM = 0.01
#: Batches at least this large use the multi-threaded kernel (where numba may use more than one
#: thread: ``numba.set_num_threads(1)`` selects the serial one, which is cached on disk).
PARALLEL_THRESHOLD = 8
#: A ``dt`` is refused above this fraction of the stability bound: exactly at the bound the
#: scheme is marginal and the nonlinear stiffening tips it over (the paper's case at
#: ``dt = stable_dt`` blows up at t = 6.4 s; at 0.99 of it, it runs 200 s).
MAX_DT_FRACTION = 0.95
#: The smallest stability bound [s] accepted: below it one control period takes millions of
#: steps (a plant like ``rho = 1e-300`` or ``T = 1e308`` is refused, not simulated for ever).
MIN_STABLE_DT = 1e-7


def stable_dt(params: RiserParams, n_elements: int) -> float:
    """The velocity-Verlet stability bound ``2 / omega_max`` [s] of the linearised scheme.

    ``omega_max^2`` is bounded (Gershgorin) by ``(4 T / h^2 + 16 EI / h^4) / rho`` for the
    transverse fields and ``4 EA / (rho h^2)`` for the axial one.
    """
    h = params.l / n_elements
    transverse = (4.0 * params.T / h**2 + 16.0 * params.EI / h**4) / params.rho
    axial = 4.0 * params.EA / (params.rho * h**2)
    return 2.0 / math.sqrt(max(transverse, axial))


def _checked_bound(params: RiserParams, n_elements: int) -> float:
    """:func:`stable_dt`, refusing plants whose bound is not a usable time step (a float
    overflow in it, ``T = 1e308``, gives a bound of 0)."""
    bound = stable_dt(params, n_elements)
    if not math.isfinite(bound) or bound < MIN_STABLE_DT:
        raise ValueError(
            f"the stability bound of {params} on n_elements={n_elements} is {bound:.3g} s, below "
            f"{MIN_STABLE_DT} s: T, EA, EI or rho is out of any physical range"
        )
    return bound


def _per_env(value, num_envs: int, name: str) -> list:
    if isinstance(value, (list, tuple)):
        if len(value) != num_envs:
            raise ValueError(f"{name} given per env must have length num_envs={num_envs}, got {len(value)}")
        return list(value)
    return [value] * num_envs


class RiserSimulator:
    """A batch of ``num_envs`` independent riser-vessel systems on one grid.

    Args:
        params: a :class:`RiserParams`, or one per env (all with the same ``l``).
        n_elements: number of elements N (nodes ``0..N``, ``h = l / N``), >= 4.
        dt: internal time step [s]; ``None`` picks ``DT_QUANTUM / k`` for the smallest whole
            ``k`` that keeps ``dt <= DT_SAFETY * stable_dt``. A ``dt`` above the stability
            bound of any env is refused.
        num_envs: batch size, >= 1.
        vessel_disturbance: ``"paper"``, ``"none"``, a :class:`VesselDisturbance`, or one per env.
        distributed_load: ``"current"``, ``"none"``, a :class:`CurrentLoad`, or one per env.
        backend: ``"numba"`` (fast kernel, the default), ``"numpy"`` (reference implementation)
            or ``"torch"`` (:mod:`riser_gym.torch_backend`: the same scheme in torch, float64, on
            ``device``; its functional API is differentiable).
        device: the torch device of ``backend="torch"`` (``"cpu"``, ``"cuda"``, ...).

    Every env keeps its own time, parameters and disturbances. After a step that leaves an
    env's state non-finite, ``finite[e]`` is false and that env is frozen until reset.
    """

    def __init__(
        self,
        params: RiserParams | Sequence[RiserParams] | None = None,
        n_elements: int = 100,
        dt: float | None = None,
        num_envs: int = 1,
        vessel_disturbance: str | VesselDisturbance | Sequence = "paper",
        distributed_load: str | CurrentLoad | Sequence = "current",
        backend: str = "numba",
        device: str = "cpu",
    ) -> None:
        check_integer("num_envs", num_envs, 1)
        check_integer("n_elements", n_elements, 4)
        if backend not in ("numba", "numpy", "torch"):
            raise ValueError(f"backend must be 'numba', 'numpy' or 'torch', got {backend!r}")
        self.device = device
        self.num_envs = int(num_envs)
        self.n_elements = int(n_elements)
        self.backend = backend
        params_list = _per_env(RiserParams() if params is None else params, self.num_envs, "params")
        for p in params_list:
            if not isinstance(p, RiserParams):
                raise ValueError(f"params must be RiserParams, got {type(p).__name__}")
        self.l = params_list[0].l
        for e, p in enumerate(params_list):
            if p.l != self.l:
                raise ValueError(f"params[{e}].l = {p.l} must equal params[0].l = {self.l}: all envs share one grid")
        self.h = self.l / self.n_elements
        self.s = np.linspace(0.0, self.l, self.n_elements + 1)
        bound = min(_checked_bound(p, self.n_elements) for p in params_list)
        if dt is None:
            dt = DT_QUANTUM / math.ceil(DT_QUANTUM / (DT_SAFETY * bound))
        else:
            check_number("dt [s]", dt, 0.0, low_open=True)
            if dt > MAX_DT_FRACTION * bound:
                raise ValueError(
                    f"dt={dt} s is above {MAX_DT_FRACTION} x the stability bound {bound:.6g} s for n_elements="
                    f"{self.n_elements}; use dt <= {MAX_DT_FRACTION * bound:.6g} (or dt=None)"
                )
        self.dt = float(dt)

        shape = (self.num_envs, 3, self.n_elements + 1)
        self._x = np.zeros(shape)
        self._v = np.zeros(shape)
        self._force = np.zeros(shape)
        self._steps = np.zeros(self.num_envs, dtype=np.int64)
        self._finite = np.ones(self.num_envs, dtype=np.bool_)
        self._rows = np.zeros((self.num_envs, L.ROW_SIZE))
        self._profile = np.zeros((self.num_envs, self.n_elements + 1))
        # the wake oscillators' state (w, w', the node's cross-flow acceleration) and coefficients
        self._wake = np.zeros((self.num_envs, 3, self.n_elements + 1))
        self._wake_coef = np.zeros((self.num_envs, L.WAKE_ROWS, self.n_elements + 1))
        self._wake_model: list = [None] * self.num_envs
        self._heave_model: list = [None] * self.num_envs
        self._params: list[RiserParams] = [params_list[0]] * self.num_envs
        self._vessel: list[VesselDisturbance] = [VesselDisturbance.none()] * self.num_envs
        self._load: list[CurrentLoad] = [CurrentLoad.none()] * self.num_envs
        vessel = _per_env(vessel_disturbance, self.num_envs, "vessel_disturbance")
        load = _per_env(distributed_load, self.num_envs, "distributed_load")
        for e in range(self.num_envs):
            self._params[e] = params_list[e]
            self._vessel[e] = resolve_vessel_disturbance(vessel[e])
            self._load[e] = resolve_distributed_load(load[e])
            self._pack(e)
        self.reset()

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        if "_wake" not in state:  # pickled before the optional models: both off, rows re-packed
            n = self.n_elements + 1
            self._wake = np.zeros((self.num_envs, 3, n))
            self._wake[:, L.WAKE_W] = 0.1
            self._wake_coef = np.zeros((self.num_envs, L.WAKE_ROWS, n))
            self._wake_model = [None] * self.num_envs
            self._heave_model = [None] * self.num_envs
            self._rows = np.zeros((self.num_envs, L.ROW_SIZE))
            for e in range(self.num_envs):
                self._pack(e)

    # ------------------------------------------------------------------ configuration
    def _pack(self, e: int) -> None:
        L.pack_row(self._params[e], self._vessel[e], self._load[e], self._rows[e])
        self._profile[e] = L.load_profile(self._load[e], self.s, self.l, self.h)
        wake = self._wake_model[e] if hasattr(self, "_wake_model") else None
        heave = self._heave_model[e] if hasattr(self, "_heave_model") else None
        L.pack_wake(wake, self._rows[e])
        L.pack_heave(heave, self._rows[e])
        if hasattr(self, "_wake_coef"):
            self._wake_coef[e] = L.wake_coefficients(wake, self.s, self.l, self.h)

    def _check_heave_stable(self, heave, params: RiserParams) -> None:
        if heave is None:
            return
        peak = heave.largest_tension(params.T)
        bound = _checked_bound(params.replace(T=max(peak, params.T)), self.n_elements)
        if self.dt > MAX_DT_FRACTION * bound:
            raise ValueError(
                f"the heave model's largest tension {peak:.4g} N makes dt={self.dt} s unstable: it must be <= "
                f"{MAX_DT_FRACTION} x the stability bound {bound:.6g} s (build the simulator with that tension "
                "in params, or lower the sea state, the tensioner stiffness or its cap)"
            )

    def _env_indices(self, env_ids) -> np.ndarray:
        if env_ids is None:
            return np.arange(self.num_envs)
        ids = np.asarray(env_ids)
        if ids.dtype == np.bool_:
            if ids.shape != (self.num_envs,):
                raise ValueError(f"env_ids as a mask must have shape ({self.num_envs},), got {ids.shape}")
            return np.flatnonzero(ids)
        ids = np.atleast_1d(ids)
        if ids.dtype.kind not in "iu" or ids.ndim != 1:
            raise ValueError(f"env_ids must be a boolean mask or 1-D integer indices, got {env_ids!r}")
        if ids.size and (ids.min() < 0 or ids.max() >= self.num_envs):
            raise ValueError(f"env_ids must be in [0, {self.num_envs - 1}], got {ids.tolist()}")
        return ids.astype(np.int64)

    def set_params(self, params: RiserParams | Sequence[RiserParams], env_ids=None) -> None:
        """Change the plant parameters of some envs (their state and time are kept)."""
        ids = self._env_indices(env_ids)
        values = _per_env(params, len(ids), "params")
        for p in values:
            if not isinstance(p, RiserParams):
                raise ValueError(f"params must be RiserParams, got {type(p).__name__}")
            if p.l != self.l:
                raise ValueError(f"params.l must equal the simulator's grid length {self.l}, got {p.l}")
            bound = _checked_bound(p, self.n_elements)
            if self.dt > MAX_DT_FRACTION * bound:
                raise ValueError(
                    f"params make dt={self.dt} s unstable: it must be <= {MAX_DT_FRACTION} x the stability "
                    f"bound {bound:.6g} s"
                )
        for e, p in zip(ids, values, strict=True):
            self._check_heave_stable(self._heave_model[e], p)
        for e, p in zip(ids, values, strict=True):
            self._params[e] = p
            self._pack(e)
        self._refresh(ids)

    def set_disturbances(self, vessel_disturbance=None, distributed_load=None, env_ids=None) -> None:
        """Change the vessel disturbance and/or the distributed load of some envs."""
        ids = self._env_indices(env_ids)
        vessel = None if vessel_disturbance is None else _per_env(vessel_disturbance, len(ids), "vessel_disturbance")
        load = None if distributed_load is None else _per_env(distributed_load, len(ids), "distributed_load")
        for k, e in enumerate(ids):
            if vessel is not None:
                self._vessel[e] = resolve_vessel_disturbance(vessel[k])
            if load is not None:
                self._load[e] = resolve_distributed_load(load[k])
            self._pack(e)
        self._refresh(ids)

    def set_wake(self, wake, env_ids=None) -> None:
        """Switch the wake oscillators of some envs on (a :class:`riser_gym.wake.WakeOscillator`, or
        one per env) or off (``None``). With the wake on, the wake's current acts beside the
        ``distributed_load`` (set that to ``"none"`` for the wake's current alone). The wake state
        is kept: :meth:`reset` sets it (``wake=`` there, default ``w = 0.1``, ``w' = 0``)."""
        from riser_gym.wake import WakeOscillator

        ids = self._env_indices(env_ids)
        values = _per_env(wake, len(ids), "wake")
        for value in values:
            if value is not None and not isinstance(value, WakeOscillator):
                raise ValueError(f"wake must be a WakeOscillator or None, got {type(value).__name__}")
            if value is not None:
                fastest = float(np.max(value.wake_frequency(value.speed_profile(self.s, self.l))))
                if fastest * self.dt > 0.5:
                    raise ValueError(
                        f"the wake frequency {fastest:.4g} rad/s is too fast for dt={self.dt} s "
                        "(Omega dt must be <= 0.5)"
                    )
        for e, value in zip(ids, values, strict=True):
            self._wake_model[e] = value
            self._pack(e)
        self._refresh(ids)

    def set_heave(self, heave, env_ids=None) -> None:
        """Switch the heave-driven tension of some envs on (a :class:`riser_gym.heave.TensionerHeave`,
        or one per env; its time is the env's, so install it at a reset) or off (``None``)."""
        from riser_gym.heave import TensionerHeave

        ids = self._env_indices(env_ids)
        values = _per_env(heave, len(ids), "heave")
        for e, value in zip(ids, values, strict=True):
            if value is not None and not isinstance(value, TensionerHeave):
                raise ValueError(f"heave must be a TensionerHeave or None, got {type(value).__name__}")
            self._check_heave_stable(value, self._params[e])
        for e, value in zip(ids, values, strict=True):
            self._heave_model[e] = value
            self._pack(e)
        self._refresh(ids)

    @property
    def wakes(self) -> tuple:
        """Each env's :class:`riser_gym.wake.WakeOscillator` (``None``: off)."""
        return tuple(self._wake_model)

    @property
    def heaves(self) -> tuple:
        """Each env's :class:`riser_gym.heave.TensionerHeave` (``None``: off)."""
        return tuple(self._heave_model)

    @property
    def wake_variable(self) -> np.ndarray:
        """``(num_envs, N + 1)``: the wake variables ``w`` (a read-only view; 0.1 where the wake is off)."""
        view = self._wake[:, L.WAKE_W].view()
        view.flags.writeable = False
        return view

    @property
    def wake_rate(self) -> np.ndarray:
        """``(num_envs, N + 1)``: ``dw/dt`` [1/s] (a read-only view)."""
        view = self._wake[:, L.WAKE_RATE].view()
        view.flags.writeable = False
        return view

    def tension(self) -> np.ndarray:
        """The top (pre-)tension now [N], ``(num_envs,)``: ``T`` where the heave model is off."""
        return reference.tension(self.t, self._rows)

    @property
    def params(self) -> tuple[RiserParams, ...]:
        return tuple(self._params)

    @property
    def vessel_disturbances(self) -> tuple[VesselDisturbance, ...]:
        return tuple(self._vessel)

    @property
    def distributed_loads(self) -> tuple[CurrentLoad, ...]:
        return tuple(self._load)

    # ------------------------------------------------------------------ state
    def paper_initial_displacement(self) -> np.ndarray:
        """The paper's initial shape ``p = q = r = 10 s / l`` [m], ``(3, N + 1)``."""
        return np.tile(10.0 * self.s / self.l, (3, 1))

    def _state_array(self, value, n: int, name: str) -> np.ndarray:
        arr = np.asarray(value, dtype=float)
        expected = (3, self.n_elements + 1)
        if arr.shape == expected:
            arr = np.broadcast_to(arr, (n,) + expected)
        if arr.shape != (n,) + expected:
            raise ValueError(f"{name} must have shape {expected} or {(n,) + expected} (rows p, q, r), got {arr.shape}")
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{name} must be finite")
        if np.any(arr[:, :, 0] != 0.0):
            raise ValueError(f"{name}[..., 0] must be 0: the riser is pinned at the seabed (s = 0)")
        return arr

    def reset(self, displacement=None, velocity=None, env_ids=None, wake=None, wake_rate=None) -> None:
        """Reset time to 0 and set the state of some (default: all) envs.

        Args:
            displacement: ``(3, N + 1)`` or ``(n, 3, N + 1)`` [m], rows p, q, r; ``None``
                gives the paper's initial condition ``10 s / l``.
            velocity: same shapes [m/s]; ``None`` is rest.
            env_ids: ``None`` (all), a boolean mask of shape ``(num_envs,)``, or indices.
            wake: the initial wake variables ``w`` ``(N + 1,)`` or ``(n, N + 1)``; ``None`` is
                ``w = 0.1`` on every node. Kept where the wake is off.
            wake_rate: the initial ``w'``, the same shapes; ``None`` is 0 (the env's draw).
        """
        ids = self._env_indices(env_ids)
        if displacement is None:
            displacement = self.paper_initial_displacement()
        x = self._state_array(displacement, len(ids), "displacement")
        v = self._state_array(
            np.zeros((3, self.n_elements + 1)) if velocity is None else velocity, len(ids), "velocity"
        )
        initial_wake = np.broadcast_to(
            np.asarray(0.1 if wake is None else wake, dtype=float), (len(ids), self.n_elements + 1)
        )
        initial_rate = np.broadcast_to(
            np.asarray(0.0 if wake_rate is None else wake_rate, dtype=float), (len(ids), self.n_elements + 1)
        )
        if not np.all(np.isfinite(initial_wake)):
            raise ValueError("wake must be finite")
        if not np.all(np.isfinite(initial_rate)):
            raise ValueError("wake_rate must be finite")
        self._x[ids] = x
        self._v[ids] = v
        self._wake[ids, L.WAKE_W] = initial_wake
        self._wake[ids, L.WAKE_RATE] = initial_rate
        self._steps[ids] = 0
        self._finite[ids] = True
        self._refresh(ids)

    def _refresh(self, ids: np.ndarray) -> None:
        """Recompute the cached nodal forces of ``ids`` after a change of state or parameters."""
        if len(ids) == 0:
            return
        t = self._steps[ids] * self.dt
        rows, coef, wake = self._rows[ids], self._wake_coef[ids], self._wake[ids]
        self._force[ids] = reference.total_forces(self._x[ids], t, rows, self._profile[ids], self.h, wake, coef)
        # the cross-flow acceleration the wake's first kick reads (no control is known here)
        self._wake[ids, L.WAKE_ACCEL] = reference.cross_flow_acceleration(
            self._v[ids], self._force[ids], np.zeros((len(ids), 3)), rows, coef, self.h
        )

    # ------------------------------------------------------------------ stepping
    def _check_force(self, force) -> np.ndarray:
        arr = np.asarray(force, dtype=float)
        if arr.shape == (3,):
            arr = np.broadcast_to(arr, (self.num_envs, 3))
        if arr.shape != (self.num_envs, 3):
            raise ValueError(f"force must have shape (3,) or ({self.num_envs}, 3), got {arr.shape}")
        if not np.all(np.isfinite(arr)):
            raise ValueError("force must be finite (got NaN or inf)")
        return np.ascontiguousarray(arr)

    def steps_for(self, duration: float) -> int:
        """Number of internal steps in ``duration`` seconds (a whole multiple of ``dt``)."""
        if not math.isfinite(duration) or duration < 0:
            raise ValueError(f"duration must be a non-negative whole multiple of dt={self.dt} s, got {duration}")
        n = round(duration / self.dt)
        if abs(n * self.dt - duration) > 1e-9 * max(1.0, duration) or (duration > 0 and n == 0):
            raise ValueError(f"duration must be a non-negative whole multiple of dt={self.dt} s, got {duration}")
        return int(n)

    def advance(self, force, duration: float) -> None:
        """Hold ``force`` [N] on the vessel, ``(3,)`` or ``(num_envs, 3)``, for ``duration`` s."""
        control = self._check_force(force)
        self._advance_steps(control, self.steps_for(duration))

    def _advance_steps(self, control: np.ndarray, n_steps: int) -> bool:
        """:meth:`advance` of a checked ``(num_envs, 3)`` force; returns whether the batch ran on
        numba's threads (so that a caller's per-env work after it can follow the same split)."""
        if n_steps == 0:
            return False
        if self.backend == "numpy":
            ids = np.flatnonzero(self._finite)
            x, v, f, steps = self._x[ids], self._v[ids], self._force[ids], self._steps[ids]
            wake = self._wake[ids]
            with np.errstate(all="ignore"):
                reference.advance(
                    x,
                    v,
                    f,
                    steps,
                    self._rows[ids],
                    self._profile[ids],
                    control[ids],
                    n_steps,
                    self.dt,
                    self.h,
                    wake,
                    self._wake_coef[ids],
                )
            self._x[ids], self._v[ids], self._force[ids], self._steps[ids] = x, v, f, steps
            self._wake[ids] = wake
            self._finite[ids] = np.isfinite(x).all(axis=(1, 2)) & np.isfinite(v).all(axis=(1, 2))
            self._finite[ids] &= np.isfinite(wake[:, :2]).all(axis=(1, 2))
            return False
        if self.backend == "torch":
            self._advance_torch(control, n_steps)
            return False
        from riser_gym import _kernel

        parallel = self.num_envs >= PARALLEL_THRESHOLD and _kernel.nb.get_num_threads() > 1
        kernel = _kernel.advance_parallel if parallel else _kernel.advance_serial
        kernel(
            self._x,
            self._v,
            self._force,
            self._wake,
            self._steps,
            self._finite,
            self._rows,
            self._profile,
            self._wake_coef,
            control,
            n_steps,
            self.dt,
            self.h,
            False,
        )
        return parallel

    def _advance_torch(self, control: np.ndarray, n_steps: int) -> None:
        import torch

        from riser_gym import torch_backend

        ids = np.flatnonzero(self._finite)
        state = torch_backend.state_of(self, self.device)
        with torch.no_grad():
            x, v, f, steps, wake = torch_backend.advance(
                state["x"][ids],
                state["v"][ids],
                state["force"][ids],
                state["steps"][ids],
                state["rows"][ids],
                state["profile"][ids],
                torch.as_tensor(control[ids], dtype=torch.float64, device=self.device),
                n_steps,
                self.dt,
                self.h,
                wake=state["wake"][ids],
                wake_coef=state["wake_coef"][ids],
            )
        self._x[ids], self._v[ids], self._force[ids] = x.cpu().numpy(), v.cpu().numpy(), f.cpu().numpy()
        self._wake[ids] = wake.cpu().numpy()
        self._steps[ids] = steps.cpu().numpy().round().astype(np.int64)
        self._finite[ids] = np.isfinite(self._x[ids]).all(axis=(1, 2)) & np.isfinite(self._v[ids]).all(axis=(1, 2))
        self._finite[ids] &= np.isfinite(self._wake[ids, :2]).all(axis=(1, 2))

    # ------------------------------------------------------------------ observables
    @property
    def t(self) -> np.ndarray:
        """Simulated time of each env [s], ``(num_envs,)``."""
        return self._steps * self.dt

    @property
    def displacement(self) -> np.ndarray:
        """``(num_envs, 3, N + 1)``: p, q, r at every node [m] (a read-only view)."""
        view = self._x.view()
        view.flags.writeable = False
        return view

    @property
    def velocity(self) -> np.ndarray:
        """``(num_envs, 3, N + 1)``: velocities at every node [m/s] (a read-only view)."""
        view = self._v.view()
        view.flags.writeable = False
        return view

    @property
    def finite(self) -> np.ndarray:
        """``(num_envs,)`` bool: false where the state became non-finite (frozen until reset)."""
        return self._finite.copy()

    @property
    def top_displacement(self) -> np.ndarray:
        """``(p, q, r)(l)`` [m], ``(num_envs, 3)``: the vessel's position."""
        return self._x[:, :, -1].copy()

    @property
    def top_velocity(self) -> np.ndarray:
        """``(p_t, q_t, r_t)(l)`` [m/s], ``(num_envs, 3)``."""
        return self._v[:, :, -1].copy()

    def _top_derivative(self, field: np.ndarray) -> np.ndarray:
        # second-order one-sided difference at s = l
        return (3.0 * field[:, :, -1] - 4.0 * field[:, :, -2] + field[:, :, -3]) / (2.0 * self.h)

    @property
    def top_slope(self) -> np.ndarray:
        """``(p', q', r')(l)``, ``(num_envs, 3)`` (second-order one-sided differences)."""
        return self._top_derivative(self._x)

    @property
    def top_slope_rate(self) -> np.ndarray:
        """``(p_t', q_t', r_t')(l)`` [1/s], ``(num_envs, 3)``."""
        return self._top_derivative(self._v)

    def energy(self) -> np.ndarray:
        """Total mechanical energy E of MODEL.md [J], ``(num_envs,)``, with the tension of now
        where the heave model varies it."""
        return reference.energy(self._x, self._v, self._rows, self.h, self.t)

    def external_forces(self) -> np.ndarray:
        """Current loads (the wake's lift and drag included) and vessel disturbance on every node
        now [N], ``(num_envs, 3, N + 1)``."""
        return reference.external_forces(self.t, self._rows, self._profile, self._wake, self._wake_coef)

    def power(self, force) -> np.ndarray:
        """``dE/dt`` [W] of MODEL.md now, given the control ``force`` on the vessel: power of
        the loads and the control minus the damping's dissipation (the wake's added damping
        included), plus ``1/2 dT/dt int (p'^2 + q'^2) ds`` where the heave model varies the
        tension, ``(num_envs,)``."""
        control = self._check_force(force)
        _, damping = reference.lumped(self._rows, self.n_elements, self.h)
        supplied = np.sum(self.external_forces() * self._v, axis=(1, 2))
        supplied += np.sum(control * self._v[:, :, -1], axis=1)
        cross = -self._rows[:, L.WAKE_SIN, None] * self._v[:, 0] + self._rows[:, L.WAKE_COS, None] * self._v[:, 1]
        dissipated = np.sum(damping * np.sum(self._v**2, axis=1), axis=1)
        dissipated += np.sum(self._wake_coef[:, L.WAKE_DAMPING] * cross**2, axis=1)
        slopes = np.diff(self._x[:, :2], axis=-1) / self.h
        stretch_rate = 0.5 * self.h * np.sum(slopes**2, axis=(1, 2)) * reference.tension_rate(self.t, self._rows)
        return supplied - dissipated + stretch_rate
