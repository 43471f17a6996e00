"""The v2 heave levels sit in the first Mathieu tongue of the vessel-swing mode, where the
uncontrolled riser is parametrically unstable: the growth rate measured on the simulator against
the Mathieu chart's."""

from __future__ import annotations

import math

import numpy as np
import pytest

from riser_gym import modes, scenarios
from riser_gym.heave import HeaveTension, TensionerHeave
from riser_gym.params import RiserParams
from riser_gym.simulator import RiserSimulator


def _envelope_rate(y: np.ndarray, dt: float) -> float:
    """The exponential rate [1/s] of the envelope of ``y``: the log ratio of the largest ``|y|`` of
    its second half over its first, over half its duration."""
    half = len(y) // 2
    return math.log(np.abs(y[half:]).max() / np.abs(y[:half]).max()) / (half * dt)


def test_the_uncontrolled_swing_mode_grows_at_the_mathieu_charts_rate():
    """Mode 1 (the vessel swinging on the tensioned riser, ``omega_1^2`` proportional to ``T``) under
    ``T = T0 (1 + delta sin(2 omega_1 t))`` is Mathieu's equation at the centre of its first tongue
    (excitation ``2 omega_n / k``, ``k = 1``), ``a = 1``, ``q = delta / 2``: the amplitude grows by
    ``exp(delta omega_1 t / 4)`` on top of the mode's own decay. The decay is measured on a twin
    without heave, so the pumping ``rate(heave) - rate(none)`` is compared with ``delta omega_1 / 4``;
    the tolerance is the first-order chart's own truncation, the next term of the tongue's
    expansion, relative ``q^2 / 2 = delta^2 / 8`` (2 % at ``delta = 0.4``)."""
    params, n, delta, stiffness = RiserParams(), 20, 0.4, 5.0e7
    omega = modes.transverse_frequencies(params, 1)[0]
    amplitude = delta * params.T / stiffness
    sim = RiserSimulator(
        params.replace(T=params.T * (1 + delta)),
        n_elements=n,
        num_envs=2,
        vessel_disturbance="none",
        distributed_load="none",
    )
    sim.set_params(params)
    heave = TensionerHeave(
        (amplitude,), (2.0 * omega,), (0.0,), tensioner_stiffness=stiffness, stroke=50.0, tension_capacity=3.0
    )
    sim.set_heave([heave, None])
    shape = modes.transverse_mode_shape(params, omega, sim.s)
    x = np.zeros((3, n + 1))
    x[0] = 0.1 * shape / shape[-1]
    sim.reset(displacement=x)
    dt = 50 * sim.dt
    periods = 12
    top = []
    for _ in range(int(periods * 2.0 * math.pi / omega / dt)):
        sim.advance(np.zeros((2, 3)), dt)
        top.append(sim.top_displacement[:, 0].copy())
    top = np.array(top)
    pumping = _envelope_rate(top[:, 0], dt) - _envelope_rate(top[:, 1], dt)
    predicted = delta * omega / 4.0
    assert pumping == pytest.approx(predicted, rel=delta**2 / 8)
    assert _envelope_rate(top[:, 0], dt) > 0.0 > _envelope_rate(top[:, 1], dt)  # unstable; stable without


def test_the_v2_hard_level_is_inside_the_tongue_and_its_pumping_beats_the_damping():
    """The hard level's swell peaks near ``2 omega_1`` and its tension swing ``delta = k_t a / T0``
    (``a = sqrt(2) Hs / 4``, the heave's amplitude for one sine of its variance) gives a pumping
    ``delta omega_1 / 4`` above the mode's damping ``d_a / (2 M_eff)`` on both splits."""
    params = RiserParams()
    omega = modes.transverse_frequencies(params, 1)[0]
    damping = params.d_a / (2.0 * (params.M + params.rho * params.l / 3.0))
    for split in scenarios.SPLITS:
        heave = HeaveTension(**scenarios.scenario_kwargs("heave", "hard", split, 2)["heave"])
        low, high = (2.0 * math.pi / p for p in reversed(heave.peak_period))
        assert low < 2.0 * omega < high
        delta = heave.tensioner_stiffness * math.sqrt(2.0) * heave.significant_height[0] / 4.0 / params.T
        assert delta * omega / 4.0 > 1.5 * damping
        assert math.sqrt(2.0) * heave.significant_height[1] / 4.0 < heave.stroke  # inside the stroke


def test_no_draw_of_any_v2_level_can_slacken_the_riser():
    """The heave's largest trough (its amplitudes' Cauchy-Schwarz bound) on the random task's
    softest plant leaves the riser in tension on every level and split: a slack riser is a failure
    of the tensioner that no top force prevents (the first v2 hard level slackened 11 of 20 test
    episodes; riser_gym/heave.py). The bound is the heave's own: a drawn episode stays under it."""
    from riser_gym.envs.randomization import DomainRandomization

    softest = RiserParams().T * DomainRandomization().tension_scale[0]
    for level in scenarios.LEVELS:
        for split in scenarios.SPLITS:
            heave = HeaveTension(**scenarios.scenario_kwargs("heave", level, split, 2)["heave"])
            assert heave.smallest_tension(softest) > 0.0, (level, split)
    rng = np.random.default_rng(0)
    heave = HeaveTension(**scenarios.scenario_kwargs("heave", "hard", "test", 2)["heave"])
    t = np.linspace(0.0, 100.0, 2001)
    for _ in range(20):
        drawn = heave.draw(rng)
        assert np.abs(drawn.heave(t)).max() <= heave.largest_heave * (1 + 1e-12)
    too_rough = HeaveTension(**{**heave.__dict__, "significant_height": (10.0, 11.0), "tensioner_stiffness": 7.5e7})
    assert too_rough.smallest_tension(softest) == 0.0  # the first v2 hard level could
