"""The LQG figures quoted in docs/baselines.md and results/studies/lqg_ceiling.md, recomputed.

    python -m results.studies.lqg_ceiling.lqg_facts

From the committed held-out episodes (``results/RiserVessel3DRandom-v1/episodes.csv``, seeds
20000-20019): LQG against PD, paired per seed; the estimated-rate adaptive law against zero
control per seed. Recomputed here: the nominal task's LQ ceiling (``lq_optimal_cost``), the
linear model's error against the nonlinear simulator (1 cm offset, 100 s, unforced), and, on
the held-out seeds where ``adaptive_kf`` loses to zero control, the heave share of the
displacement cost and the rate cost of both.
"""

from __future__ import annotations

import csv

import numpy as np

from agents.reporting import interval
from results.manifest import RESULTS


def held_out_scores() -> dict[str, dict[int, float]]:
    scores: dict[str, dict[int, float]] = {}
    with open(RESULTS / "RiserVessel3DRandom-v1" / "episodes.csv") as handle:
        for row in csv.DictReader(handle):
            scores.setdefault(row["policy"], {})[int(row["seed"])] = float(row["score"])
    return scores


def heave_shares(policies, seeds):
    """Per policy: ``(heave displacement cost, rate cost)`` per seed over one random-task episode."""
    from agents.factory import POLICY_NAMES
    from riser_gym.envs.sb3 import make_sb3_vec_env

    out = {}
    for name in policies:
        venv = make_sb3_vec_env("RiserVessel3DRandom-v1", num_envs=len(seeds), max_episode_steps=None)
        venv._seeds = list(seeds)  # per-env seeds, read at the next reset (as baselines.tune_pd)
        observation = venv.reset()
        policy = POLICY_NAMES[name].from_env(venv)
        config = venv.config
        weights = np.full(config.n_elements + 1, 1.0 / config.n_elements)
        weights[[0, -1]] *= 0.5
        heave, rate = np.zeros(len(seeds)), np.zeros(len(seeds))
        start = np.ones(len(seeds), dtype=bool)
        for _ in range(1000):
            action, _ = policy.predict(observation, episode_start=start)
            start[:] = False
            observation, _, _, infos = venv.step(action)
            r = venv.task.sim.displacement[:, 2]
            heave += config.displacement_weight * (r**2) @ weights
            rate += [info["rate_cost"] for info in infos]
        out[name] = (heave, rate)
    return out


def main() -> None:
    from baselines.lqg import LQGController, lq_optimal_cost
    from riser_gym import RiserSimulator
    from riser_gym.linear import linearize, state_of

    scores = held_out_scores()
    seeds = sorted(scores["zero"])
    lqg, pd = np.array([scores["lqg"][s] for s in seeds]), np.array([scores["pd"][s] for s in seeds])
    mean, half = interval(lqg / pd - 1.0)
    print(
        f"random task, held-out seeds {seeds[0]}-{seeds[-1]}: LQG vs PD {100 * mean:+.1f}% "
        f"± {100 * half:.1f}% (paired), better on {(lqg < pd).sum()} of {len(seeds)}"
    )
    zero = np.array([scores["zero"][s] for s in seeds])
    for name in ("adaptive", "adaptive_kf"):
        law = np.array([scores[name][s] for s in seeds])
        print(f"{name} beats zero control on {(law < zero).sum()} of {len(seeds)} held-out seeds")
    kf = np.array([scores["adaptive_kf"][s] for s in seeds])
    losing = [s for s, a, z in zip(seeds, kf, zero, strict=True) if a >= z]
    print(f"adaptive_kf loses on seeds {losing}")

    controller = LQGController()
    ceiling = lq_optimal_cost(controller.axes, np.tile(np.linspace(0.0, 10.0, 101), (3, 1)))
    print(f"nominal task LQ ceiling (1000 steps, linear, no loads, no limits): {ceiling:.2f}")

    models = linearize()
    sim = RiserSimulator(vessel_disturbance="none", distributed_load="none")
    sim.reset(displacement=np.tile(0.01 * sim.s / sim.l, (3, 1)))
    states = [state_of(sim.displacement, sim.velocity, a)[0] for a in range(3)]
    error = reference = 0.0
    for _ in range(1000):
        sim.advance(np.zeros(3), 0.1)
        states = [m.A @ z for m, z in zip(models, states, strict=True)]
        for a in range(3):
            true = state_of(sim.displacement, sim.velocity, a)[0]
            error += float(np.sum((states[a] - true) ** 2))
            reference += float(np.sum(true**2))
    print(f"linear model vs simulator, 1 cm offset, 100 s: relative L2 {np.sqrt(error / reference):.2g}")

    if losing:
        shares = heave_shares(("zero", "adaptive_kf"), losing)
        for k, s in enumerate(losing):
            heave_zero, (heave_kf, rate_kf) = shares["zero"][0][k], (v[k] for v in shares["adaptive_kf"])
            print(
                f"seed {s}: heave displacement cost zero {heave_zero:.1f}, adaptive_kf {heave_kf:.1f}; "
                f"adaptive_kf rate cost {rate_kf:.1f}"
            )


if __name__ == "__main__":
    main()
