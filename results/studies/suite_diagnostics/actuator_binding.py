"""How often the thrusters' saturation and rate limit bind under each policy, on the actuator
scenario's test split (the suite's 20 test episodes), beside the episode cost and the size of
the commands (their rms over axes and periods as a fraction of the largest thrust; the delay
line's idle start counts as zero).

    python -m results.studies.suite_diagnostics.actuator_binding [--level hard]

A clipped stage passes no gradient: where the saturation binds, the force does not depend on
the command; where the rate limit binds, the set point moves by its bound whatever the command.
APG learns through the differentiable model of these stages (agents/apg.py), so the share of
axis-periods on which one of them binds is the share of its commands that get no gradient from
that period's force. Counted per axis and control period, from the env's own actuator (its
``limit_and_lag`` wrapped to count). The numbers are quoted in docs/suite.md.
"""

from __future__ import annotations

import argparse

import numpy as np

from riser_gym import protocol, scenarios

#: ``(label, policies)``: baselines by name, trained methods by their suite family's method
#: (``suite_<method>`` of ``results/experiments.yaml``, every seed of it).
POLICIES = (
    ("zero", ("zero",)),
    ("lqg", ("lqg",)),
    ("lqg_actuator", ("lqg_actuator",)),
    ("pd", ("pd",)),
    ("PPO from scratch, 4M", "ppo_scratch_4m"),
    ("SAC from scratch", "sac_scratch"),
    ("APG from scratch", "apg"),
    ("APG from scratch, 200-period windows", "apg_w200"),
    ("PPO from scratch, 4M, with memory", "ppo_scratch_history_4m"),
)


class BindingCounter:
    """Wraps the actuator's ``limit_and_lag`` and counts, per axis and period, where the
    saturation binds (``|c| > S``) and where, after it, the rate limit does."""

    def __init__(self, stage):
        self.stage = stage
        self.periods = self.saturated = self.rate_limited = self.either = 0
        self.square = 0.0  # sum of (command / largest thrust)^2

    def __call__(self, delayed, set_point, force, saturation, max_step, lag_gain, clip):
        saturated = np.abs(delayed) > saturation
        target = np.clip(delayed, -saturation, saturation)
        rate = np.abs(target - set_point) > max_step if max_step is not None else np.zeros_like(saturated)
        self.periods += saturated.size
        self.saturated += int(saturated.sum())
        self.rate_limited += int(rate.sum())
        self.either += int((saturated | rate).sum())
        self.square += float(np.sum(np.square(delayed / saturation)))
        return self.stage(delayed, set_point, force, saturation, max_step, lag_gain, clip)


def policy_names(env_id: str, policies) -> list[str]:
    """Baseline names as given; a suite family (``results/experiments.yaml``, ``suite_<method>``)
    as its committed runs on ``env_id``, every seed."""
    if isinstance(policies, tuple):
        return list(policies)
    from results.manifest import load

    return [str(d) for d in load().suite[f"suite_{policies}"].model_dirs(env_id)]


def main(argv=None) -> None:
    import riser_gym.envs.actuator as actuator
    from agents.evaluation import run_episodes
    from agents.factory import load_policy

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--level", default="hard", choices=sorted(scenarios.LEVELS))
    args = parser.parse_args(argv)
    env_id = scenarios.suite()["actuator"][args.level]
    stage = actuator.limit_and_lag
    columns = "runs | cost | rms command / thrust | saturation binds | rate limit binds | either"
    print(f"| {env_id}, test split | {columns} |")
    print("|---|---|---|---|---|---|---|")
    for label, policies in POLICIES:
        counter = BindingCounter(stage)
        actuator.limit_and_lag = counter
        costs = []
        try:
            for name in policy_names(env_id, policies):
                policy, venv = load_policy(name, env_id, protocol.TEST_EPISODES, {"split": "test"})
                result, _ = run_episodes(policy, venv, protocol.TEST_SEED)
                venv.close()
                costs.append(result["score"].mean())
        finally:
            actuator.limit_and_lag = stage
        shares = [count / counter.periods for count in (counter.saturated, counter.rate_limited, counter.either)]
        print(
            f"| {label} | {len(costs)} | {np.mean(costs):.1f} | {np.sqrt(counter.square / counter.periods):.3f} | "
            + " | ".join(f"{share:.0%}" for share in shares)
            + " |"
        )


if __name__ == "__main__":
    main()
