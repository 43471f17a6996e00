"""The torch backend: the numba kernel's numbers, gradients that agree with finite differences,
the scheme's energy conservation, and the GPU path where there is one."""

from __future__ import annotations

import copy

import gymnasium as gym
import numpy as np
import pytest

torch = pytest.importorskip("torch")

from riser_gym import (  # noqa: E402
    RiserParams,
    RiserSimulator,
    torch_backend,  # noqa: E402
)
from riser_gym import _layout as L  # noqa: E402
from tests.limits import assert_programs_agree  # noqa: E402


def _nominal(num_envs: int) -> RiserSimulator:
    sim = RiserSimulator(num_envs=num_envs)
    sim.reset(displacement=sim.paper_initial_displacement())
    return sim


def _random(num_envs: int) -> RiserSimulator:
    vec = gym.make_vec("RiserVessel3DRandom-v1", num_envs=num_envs)
    vec.reset(seed=3)  # random plants, disturbances, currents and initial shapes
    return vec.unwrapped.task.sim


@pytest.mark.cross_backend
@pytest.mark.parametrize(("make", "scenario"), [(_nominal, "nominal"), (_random, "random")], ids=["nominal", "random"])
def test_torch_equals_numba_over_10_s(make, scenario):
    """Torch's and numba's states part by no more than the two programs' rounding over 1000 steps
    (tests/limits.py's measured drift); the clock, integer steps times dt, is exact."""
    numba_sim = make(16)
    torch_sim = copy.deepcopy(numba_sim)
    torch_sim.backend = "torch"
    rng = np.random.default_rng(0)
    for _ in range(100):  # 10 s in control periods of 0.1 s, a new force each
        force = rng.uniform(-1, 1, (16, 3)) * np.array([1e6, 1e6, 2e5])
        numba_sim.advance(force, 0.1)
        torch_sim.advance(force, 0.1)
    assert np.abs(numba_sim.displacement).max() > 1.0  # the riser moved
    n_steps = numba_sim.steps_for(10.0)
    assert_programs_agree(torch_sim.displacement, numba_sim.displacement, n_steps, "displacement", scenario)
    assert_programs_agree(torch_sim.velocity, numba_sim.velocity, n_steps, "velocity", scenario)
    np.testing.assert_array_equal(torch_sim.t, numba_sim.t)


def _loss(state: dict, control, x0, rows, steps: int = 150) -> torch.Tensor:
    x, v, _, _ = torch_backend.advance(
        x0,
        state["v"],
        torch_backend.total_forces(x0, state["steps"] * state["dt"], rows, state["profile"], state["h"]),
        state["steps"],
        rows,
        state["profile"],
        control,
        steps,
        state["dt"],
        state["h"],
    )
    return (x[:, :, -1] ** 2).sum() + 1e-3 * (v**2).sum()


def test_gradients_agree_with_central_finite_differences():
    sim = _nominal(2)
    state = torch_backend.state_of(sim)
    control = torch.tensor([[2e5, -1e5, 3e4], [-1e5, 2e5, 1e4]], dtype=torch.float64, requires_grad=True)
    x0 = state["x"].clone().requires_grad_(True)
    rows = state["rows"].clone().requires_grad_(True)
    loss = _loss(state, control, x0, rows)
    loss.backward()

    def central(change) -> float:
        with torch.no_grad():
            plus, minus = change(+1), change(-1)
            return float((_loss(state, *plus) - _loss(state, *minus)) / 2)

    c, x, r = control.detach(), x0.detach(), rows.detach()
    step_u = 1e3
    du = torch.zeros_like(c)
    du[0, 0] = step_u
    fd_force = central(lambda sign: (c + sign * du, x, r)) / step_u
    step_x = 1e-3
    dx = torch.zeros_like(x)
    dx[0, 0, 1:] = step_x * torch.linspace(0, 1, x.shape[-1] - 1, dtype=x.dtype)  # a top offset s / l
    fd_offset = central(lambda sign: (c, x + sign * dx, r)) / step_x
    step_ei = 1e-4 * float(r[0, L.EI])
    dr = torch.zeros_like(r)
    dr[0, L.EI] = step_ei
    fd_ei = central(lambda sign: (c, x, r + sign * dr)) / step_ei
    analytic = [float(control.grad[0, 0]), float((x0.grad * dx).sum() / step_x), float(rows.grad[0, L.EI])]
    for name, got, want in zip(("force", "initial offset", "EI"), analytic, [fd_force, fd_offset, fd_ei], strict=True):
        assert want != 0.0, name
        assert got == pytest.approx(want, rel=1e-5), name


def test_energy_is_conserved_without_damping_or_forcing():
    params = RiserParams(c=0.0, d_a=0.0)
    sim = RiserSimulator(num_envs=1, params=params, vessel_disturbance="none", distributed_load="none", backend="torch")
    sim.reset(displacement=sim.paper_initial_displacement())
    start = float(sim.energy()[0])
    for _ in range(20):  # 20 s
        sim.advance(np.zeros(3), 1.0)
    drift = abs(float(sim.energy()[0]) - start) / start
    assert drift < 1e-5, drift


@pytest.mark.cross_backend
def test_the_gpu_path():
    """CUDA's program is held to the drift measured between the CPU programs: it was not among
    them (no CUDA device where DRIFT was measured), its ``sin`` and summation orders are other
    roundings of the same kind, within the margin."""
    if not torch.cuda.is_available():
        pytest.skip("no CUDA device on this machine: the cuda path is not exercised here")
    sim, gpu = _nominal(4), _nominal(4)
    gpu.backend, gpu.device = "torch", "cuda"
    for _ in range(10):
        sim.advance(np.full(3, 1e5), 0.1)
        gpu.advance(np.full(3, 1e5), 0.1)
    assert_programs_agree(gpu.displacement, sim.displacement, sim.steps_for(1.0), "displacement", "nominal")


def test_bad_backend_is_refused_and_the_env_package_does_not_import_torch():
    import subprocess
    import sys

    with pytest.raises(ValueError, match="backend must be 'numba', 'numpy' or 'torch'"):
        RiserSimulator(backend="jax")
    code = (
        "import sys, riser_gym, gymnasium as gym; gym.make('RiserVessel3D-v1').reset(); print('torch' in sys.modules)"
    )
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True).stdout.strip() == "False"
