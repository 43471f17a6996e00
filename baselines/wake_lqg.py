"""LQG on the linearised coupled wake-structure model of the VIV scenario (``lqg_wake``).

**Model.** In the current's frame, turned by its heading ``theta`` (``e_x = (cos, sin)`` in-line,
``e_y = (-sin, cos)`` cross-flow), the riser's linear dynamics at rest split into an in-line and
a cross-flow axis, each the transverse axis of the base model: the scheme, the cost (a sum of
squares over ``p`` and ``q``), the limits and the sensors' noise are the same on ``p`` and ``q``,
so a turn of the plane leaves them unchanged. The wake acts on each differently:

- *in-line*: the mean drag, a static load. This axis is ``lqg_viv``'s (its drag column on the
  training split's current, :class:`baselines.aware.LQGVIVController`).
- *cross-flow*: the wake oscillators, the lift ``C_L0 w`` they put on the riser, the
  acceleration coupling that drives them and the fluid-added damping: the state grows by
  ``(w, w')`` on each node in current (:func:`riser_gym.linear.linearize_wake_axis`, the
  scheme's own map at rest). The wake's van der Pol damping ``eps Omega (w^2 - 1) w'`` is
  replaced by its average over the limit cycle (``|w|`` near 2, where it is zero by definition
  of the cycle: the equivalent linearisation of Krylov and Bogoliubov), not by its value at
  ``w = 0``, where the wake grows at ``eps Omega / 2``. The coupled model is still unstable
  where the wake's frequency is near a riser mode: coupled-mode flutter, the linear mechanism of
  lock-in (de Langre 2006). The Kalman filter uses this model, estimating the wake from the
  top-end samples with a process noise ``wake_noise`` on each ``w'`` per period (what the linear
  model misses of the cycle's amplitude limit). The LQR on the env's cost takes the wake as
  running on its own (its rows cut from the riser and the force): the cycle's amplitude is the
  van der Pol term's, which the force cannot change, so the LQR is the optimal response to the
  estimated lift. An LQR on the coupled model (``coupled_lqr``) stabilises the linear flutter by
  fighting that wake and saturates the thrusters (docs/baselines.md).
- *axial*: LQG's.

The design is made once, at the middle of the training split's speeds and step fractions
(:func:`baselines.aware.training_model`, as ``lqg_viv``). Each episode's heading is read from the
env's simulator (:func:`baselines.aware.plant_reader`): the measured samples are turned into the
current's frame, the command is turned back, clipped to the limits on ``p`` and ``q``, and the
applied command turned again drives the filter's prediction. The agents' observation does not
carry the heading, so the registry marks this design ``test_model``. The filter starts each
episode from the prior of the initial shape and of the vessel's mean force turned into the frame.
"""

from __future__ import annotations

import functools
import time
from pathlib import Path

import numpy as np

from baselines.aware import _viv_designs, plant_reader, training_model
from baselines.base import check_non_negative
from baselines.lqg import (
    LQGController,
    _designs,
    _disturbance_prior,
    _initial_shape_prior,
    check_stabilising,
    design_axis,
)
from riser_gym.linear import linearize_wake_axis
from riser_gym.measurements import ForceLimits
from riser_gym.params import RiserParams

__all__ = ["WAKE_NOISE", "LQGWakeController", "current_heading_reader"]

#: The filter's process noise on each wake rate ``w'`` per period [1/s] (``python -m
#: baselines.wake_lqg`` on the hard level's training seeds: results/tuning/).
WAKE_NOISE = 1.0
#: The wake noises :func:`search` scores, and its number of training episodes (seeds 0 ..).
SEARCHED_NOISES = (0.01, 0.1, 1.0, 3.0, 10.0)
SEARCH_EPISODES = 8
#: Prior variance of the initial wake rates (the env starts the wake with ``w' = 0``).
RATE_PRIOR = 1e-10


def design_current(viv):
    """The :class:`riser_gym.wake.WakeOscillator` of the design: the middle of ``viv``'s speeds
    and step fractions, heading 0."""
    return viv.at(0.5 * (viv.speed[0] + viv.speed[1]), 0.0, 0.5 * (viv.step_fraction[0] + viv.step_fraction[1]))


@functools.lru_cache(maxsize=4)
def _wake_designs(
    n_elements, control_dt, limits, weights, sensor_noise, design, randomization, viv, wake_noise, coupled
):
    """The in-line, cross-flow and axial designs (module docstring), the per-axis prior means
    ``(p, q)`` of the riser's state and the vessel's mean force, to be turned into the frame, and
    the cross-flow :class:`riser_gym.linear.WakeAxisModel` (its state's layout).
    ``coupled``: the LQR on the coupled model too (the flutter-stabilising design)."""
    params = RiserParams()
    current = (viv.profile, tuple(map(float, viv.speed)), tuple(map(float, viv.step_fraction)))
    key = (n_elements, control_dt, limits, weights, sensor_noise, design, randomization)
    inline = _viv_designs(*key, current)[0]
    model = linearize_wake_axis(design_current(viv), params, n_elements, control_dt)
    m = len(model.nodes)
    riser, wake = model.riser_entries, model.wake_entries
    w, rate = wake[:m], wake[m:]
    s = np.linspace(0.0, params.l, n_elements + 1)
    prior_q = _initial_shape_prior(params, randomization, s)[1]
    mean = np.zeros(2 * model.n_nodes)
    cov = np.zeros((2 * model.n_nodes,) * 2)
    mean[riser] = prior_q[0]
    cov[np.ix_(riser, riser)] = prior_q[1]
    cov[w, w] = viv.initial_wake**2 / 3.0 + 1e-10
    cov[rate, rate] = RATE_PRIOR
    process = np.zeros_like(cov)
    process[rate, rate] = wake_noise**2
    # the LQR's model: the wake runs on its own (its amplitude is the cycle's, which the force
    # cannot change), decaying as the disturbance states do so that the Riccati equation is regular
    A_lqr = model.A.copy()
    A_lqr[wake] = 0.0
    block = model.A[np.ix_(wake, wake)]
    A_lqr[np.ix_(wake, wake)] = block * (design.disturbance_decay / max(1.0, np.abs(np.linalg.eigvals(block)).max()))
    b_lqr = model.b.copy()
    b_lqr[wake] = 0.0
    priors_d = _disturbance_prior(randomization, ForceLimits(*limits))
    cross = design_axis(
        model,
        limits[1],
        weights,
        design,
        design.effort_scale[1],
        sensor_noise,
        (mean, cov),
        priors_d[1],
        extra_process=process,
        lqr_dynamics=None if coupled else (A_lqr, b_lqr),
    )
    axial = _designs(*key)[2]
    axes = check_stabilising(
        (inline, cross, axial), "wake-structure LQG design", f"{design}, the current {viv} and wake_noise {wake_noise}"
    )
    lqg = _designs(*key)
    return axes, (lqg[0].prior_mean, lqg[1].prior_mean), model


def current_heading_reader(env):
    """A function of no arguments returning each env's current heading [rad] now, ``(num_envs,)``
    (0 where the env has no wake), for the envs :func:`baselines.aware.plant_reader` accepts."""
    return plant_reader(env, lambda sim: np.array([0.0 if w is None else w.heading for w in sim.wakes]))


class LQGWakeController(LQGController):
    """LQG on the linearised coupled wake-structure model, in the current's frame (module docstring).

    Args:
        viv: the :class:`riser_gym.wake.WakeCurrent` of the design (``from_env``: the training
            split's); ``None`` is LQG.
        heading: a function of no arguments returning the heading [rad] of each env of the batch
            now, ``(n,)``; ``None`` is heading 0. ``from_env`` reads it from the env's simulator.
        wake_noise: the filter's process noise on each wake rate per period, ``>= 0``.
        coupled_lqr: design the LQR on the coupled model as well, so that it stabilises the
            linear flutter (not the default: it saturates the actuator fighting a wake whose
            amplitude the van der Pol term holds; docs/baselines.md).
        Others: see :class:`baselines.lqg.LQGController`.
    """

    def __init__(
        self, viv=None, heading=None, wake_noise: float = WAKE_NOISE, coupled_lqr: bool = False, **kwargs
    ) -> None:
        if heading is not None and not callable(heading):
            raise ValueError(f"LQGWakeController.heading must be a function returning the headings, got {heading!r}")
        self.wake_noise = check_non_negative("LQGWakeController", "wake_noise", wake_noise)
        super().__init__(**kwargs)
        self.viv = viv
        self.heading = heading
        self.coupled_lqr = bool(coupled_lqr)
        self._turn = np.zeros((0, 2))
        self._priors = None
        if viv is not None:
            self.axes, self._priors, self.wake_model = _wake_designs(
                *self.design_key, viv, self.wake_noise, self.coupled_lqr
            )

    @classmethod
    def from_env(cls, env, **kwargs):
        """As LQG's, with the training split's current and the env's headings."""
        kwargs.setdefault("viv", training_model(env, "viv"))
        kwargs.setdefault("heading", current_heading_reader(env))
        return super().from_env(env, **kwargs)

    # ------------------------------------------------------------------ the current's frame
    def _to_frame(self, v: np.ndarray) -> np.ndarray:
        """``(n, 3)`` p, q, r components into in-line, cross-flow, r."""
        c, s = self._turn[:, 0], self._turn[:, 1]
        return np.stack([c * v[:, 0] + s * v[:, 1], -s * v[:, 0] + c * v[:, 1], v[:, 2]], axis=1)

    def _from_frame(self, v: np.ndarray) -> np.ndarray:
        c, s = self._turn[:, 0], self._turn[:, 1]
        return np.stack([c * v[:, 0] - s * v[:, 1], s * v[:, 0] + c * v[:, 1], v[:, 2]], axis=1)

    def _start_in_frame(self, fresh: np.ndarray) -> None:
        """The filters of the envs starting an episode: the p and q priors turned into the frame."""
        c, s = self._turn[fresh, 0, None], self._turn[fresh, 1, None]
        p, q = self._priors
        n_x = len(self.wake_model.riser_entries)  # the riser's [y, y'], then the vessel force d_v
        inline = self._state[f"z_{self.axes[0].axis}"]
        inline[fresh, : n_x + 1] = c * p[: n_x + 1] + s * q[: n_x + 1]
        cross = self._state[f"z_{self.axes[1].axis}"]
        riser = np.append(self.wake_model.riser_entries, self.axes[1].n_x)
        cross[np.ix_(fresh, riser)] = -s * p[: n_x + 1] + c * q[: n_x + 1]

    def _law(self, m: dict[str, np.ndarray], dt: float) -> np.ndarray:
        self.check_dt(dt)
        n = np.shape(m["displacement"])[0]  # the batch's state is sized by BoundaryPolicy.force
        theta = np.zeros(n) if self.heading is None else np.asarray(self.heading(), dtype=float)
        if theta.shape != (n,):
            raise ValueError(f"LQGWakeController.heading() must return shape ({n},), got {theta.shape}")
        if not np.all(np.isfinite(theta)):
            raise ValueError("LQGWakeController.heading() must return finite headings")
        self._turn = np.stack([np.cos(theta), np.sin(theta)], axis=1)
        fresh = self._state["step"] == 0
        if self._priors is not None and fresh.any():
            self._start_in_frame(fresh)
        framed = {key: self._to_frame(m[key]) for key in ("displacement", "slope")}
        command = self._from_frame(self._command(self.filter_update(framed)))
        action = np.clip(command, -1.0, 1.0)
        self.filter_predict(self._to_frame(action))
        return action * self.limits.vector()

    @property
    def estimate(self) -> np.ndarray:
        """The filter's estimate of the riser's state ``(n, 3, 2N)`` on p, q, r (turned back from the frame)."""
        if self._priors is None:
            return super().estimate
        riser = self.wake_model.riser_entries
        x = self._posterior[self.axes[0].axis][:, : len(riser)]
        y = self._posterior[self.axes[1].axis][:, riser]
        c, s = self._turn[:, 0, None], self._turn[:, 1, None]
        r = self._posterior[self.axes[2].axis][:, : len(riser)]
        return np.stack([c * x - s * y, s * x + c * y, r], axis=1)

    def __repr__(self) -> str:
        return f"LQGWakeController({self.viv}, wake_noise={self.wake_noise}, {self.design})"


def search(env_id: str = "RiserVIVHard-v1", seeds=tuple(range(SEARCH_EPISODES)), noises=SEARCHED_NOISES) -> list[str]:
    """The mean cost on the training ``seeds`` of ``env_id`` of ``lqg_viv``, of this design at
    each wake noise of ``noises`` and of the coupled LQR (at :data:`WAKE_NOISE`); log lines."""
    from baselines.aware import LQGVIVController
    from baselines.tune_lqg import episode_scores
    from riser_gym.protocol import check_training_seed

    seeds = [check_training_seed("seeds", int(s)) for s in seeds]
    runs = [("lqg_viv", LQGVIVController.from_env)]
    runs += [(f"wake_noise {w:g}", functools.partial(LQGWakeController.from_env, wake_noise=w)) for w in noises]
    runs += [("coupled LQR", functools.partial(LQGWakeController.from_env, coupled_lqr=True))]
    lines = [f"env {env_id}, training seeds {seeds}"]
    for name, make in runs:
        start = time.perf_counter()
        costs = episode_scores(make, env_id, seeds)
        listed = ", ".join(f"{c:.2f}" for c in costs)
        lines.append(f"{name}: {np.mean(costs):.4f} ({listed}; {time.perf_counter() - start:.0f} s)")
        print(lines[-1], flush=True)
    return lines


def tracking(speed: float = 2.4, heading: float = 0.7, periods: int = 600, seed: int = 1) -> list[str]:
    """How well the filter follows the wake: VIV hard's design on the nominal plant in a steady
    stepped current (``speed`` [m/s], ``heading`` [rad], the design's step fraction), over the
    second half of ``periods``: the correlation of the estimated and the true ``w`` node by node,
    their amplitude ratio, and the same for ``w`` projected on ``sin(k pi s / l)``, k = 1..8."""
    import gymnasium as gym

    viv = training_model(gym.make("RiserVIVHard-v1"), "viv")
    steady = [viv.step_fraction[0] / 2 + viv.step_fraction[1] / 2] * 2
    env = gym.make("RiserVessel3D-v1", viv={**viv.__dict__, "speed": [speed] * 2, "heading": [heading] * 2,
                                            "step_fraction": steady})  # fmt: skip
    controller = LQGWakeController.from_env(env, viv=viv)
    cross = controller.axes[1]
    model = controller.wake_model
    nodes, w = model.nodes, model.wake_entries[: len(model.nodes)]
    obs, _ = env.reset(seed=seed)
    estimated, true = [], []
    for k in range(periods):
        action, _ = controller.predict(obs)
        obs, *_ = env.step(action)
        if k >= periods // 2:
            estimated.append(controller._posterior[cross.axis][0, w].copy())
            true.append(env.unwrapped.task.sim.wake_variable[0, nodes].copy())
    est, tru = np.array(estimated), np.array(true)
    per_node = [np.corrcoef(est[:, i], tru[:, i])[0, 1] for i in range(len(nodes))]
    lines = [
        f"speed {speed} m/s, heading {heading} rad, seed {seed}, periods {periods // 2}-{periods}: "
        f"per node, median correlation {np.median(per_node):.2f}, amplitude ratio "
        f"{np.median(est.std(0)) / np.median(tru.std(0)):.1f} (true std {np.median(tru.std(0)):.2f})"
    ]
    s = nodes / controller.n_elements
    for k in range(1, 9):
        e, t = est @ np.sin(k * np.pi * s), tru @ np.sin(k * np.pi * s)
        r = np.corrcoef(e, t)[0, 1]
        lines.append(f"  on sin({k} pi s / l): correlation {r:.2f}, amplitude ratio {e.std() / t.std():.1f}")
    return lines


def main(argv=None) -> None:
    """``python -m baselines.wake_lqg``: :func:`search`, its log written to ``--out``; with
    ``--tracking``, :func:`tracking` instead (printed)."""
    import argparse

    parser = argparse.ArgumentParser(description=search.__doc__)
    parser.add_argument("--env", default="RiserVIVHard-v1")
    parser.add_argument("--episodes", type=int, default=SEARCH_EPISODES, help="training seeds 0 .. episodes-1")
    parser.add_argument("--noise", type=float, nargs="+", default=list(SEARCHED_NOISES))
    parser.add_argument("--out", default=None, help="log file (default results/tuning/lqg_wake_<env>.log)")
    parser.add_argument("--tracking", action="store_true", help=tracking.__doc__.split(":")[0])
    args = parser.parse_args(argv)
    if args.tracking:
        print("\n".join(tracking()))
        return
    lines = search(args.env, range(args.episodes), args.noise)
    out = Path(args.out or f"results/tuning/lqg_wake_{args.env}.log")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(lines) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
