"""Record the regression episodes of tests/agents/test_regression.py with the code of this checkout.

Run once, with the code from before the agents-layer redesign (integration's commit 8c9fab1):

    PYTHONPATH=. python tests/agents/data/record_regression.py

It writes ``regression_8c9fab1.npz``: for a sample of committed models (one of each algorithm
and agent-side transform), the first steps of two seeded episodes through ``evaluate.py``'s
stack (``agents.factory.load_policy``) and, for the SB3 models, the first agent steps of their
training env stack (the settings of their ``config.json``), under their deterministic actions.
The test recomputes them with the current code and requires them bit for bit.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

MODELS = (
    "RiserVessel3D-v1_ppo_scratch_s0",  # PPO, ramped 1 s decisions, reward normalised
    "RiserVessel3D-v1_ppo_scratch_hold_s0",  # PPO, held 1 s decisions
    "RiserVessel3DRandom-v1_ppo_scratch_s0",  # PPO, observations normalised
    "RiserVessel3D-v1_sac_scratch_s0",  # SAC, held, ActionScale 0.15 and PreviousAction
    "RiserVessel3D-v1_td3_scratch_s0",  # TD3, held, ActionScale 0.15
    "RiserVessel3D-v1_ppo_residual_horizon_2M_s0",  # residual PPO on the adaptive law
    "RiserVessel3DRandom-v1_ppo_residual_recipe_2M_on_pd_s0",  # residual PPO on PD
    "RiserVessel3D-v1_sac_residual_recipe_s0",  # residual SAC
    "RiserVessel3D-v1_td3_residual_recipe_s0",  # residual TD3 with PreviousAction
    "RiserVessel3DRandom-v1_ppo_lstm_scratch_s0",  # RecurrentPPO, ramped
    "RiserVessel3D-v0_ppo_residual_smooth_on_pd_s0",  # an old config.json (fewer fields), smoothing; on -v1
    "RiserVessel3D-v1_apg_s0",  # APG from scratch
    "RiserVessel3DRandom-v1_apg_residual_on_pd_s0",  # APG residual on PD
)
MODEL_DIR = Path(__file__).resolve().parents[3] / "results" / "models"
EVAL_STEPS, TRAIN_STEPS, N_ENVS, SEED = 25, 6, 2, 20_000


def evaluation_rollout(policy, venv, steps: int = EVAL_STEPS) -> dict:
    """Observations the policy sees, its actions, the rewards and forces of ``steps`` steps."""
    venv.seed(SEED)
    obs = venv.reset()
    state, start = None, np.ones(venv.num_envs, dtype=bool)
    record = {"obs": [], "action": [], "reward": [], "force": []}
    for _ in range(steps):
        actions, state = policy.predict(obs, state=state, episode_start=start, deterministic=True)
        record["obs"].append(np.array(obs))
        record["action"].append(np.array(actions))
        obs, rewards, dones, infos = venv.step(actions)
        record["reward"].append(np.array(rewards))
        if "force" in infos[0]:
            record["force"].append(np.array([info["force"] for info in infos]))
        else:  # the training stack's infos carry no arrays (agents.engine.TRAINING_INFO_KEYS): the batch's
            record["force"].append(np.array(venv.unwrapped.batch_info["force"]))
        start = dones
    return {key: np.stack(value) for key, value in record.items()}


def main() -> None:
    sys.path.insert(0, str(Path(__file__).resolve().parents[3]))
    from agents.factory import agent_stack, algorithm_class, load_policy, make_vec_env, model_files, read_run_config

    arrays = {}
    for name in MODELS:
        run = MODEL_DIR / name
        config = read_run_config(run) if (run / "config.json").is_file() else None
        env = config["env"] if config else __import__("json").loads((run / "apg.json").read_text())["env"]
        env = env.replace("-v0", "-v1")  # the -v0 ids are no longer registered: scored on -v1
        policy, venv = load_policy(str(run), env, N_ENVS)
        for key, value in evaluation_rollout(policy, venv).items():
            arrays[f"{name}/eval/{key}"] = value
        if config is None or config["env"].endswith("-v0"):
            continue
        _, model_path, _ = model_files(run)
        venv = make_vec_env(
            config["env"],
            N_ENVS,
            config["env_kwargs"],
            normalize_reward=config.get("normalize_reward", False),
            action_repeat=config.get("action_repeat", 1),
            action_ramp=config.get("action_ramp", False),
            rate_penalty=config.get("rate_penalty", 1.0),
            monitor=True,
            gamma=config["hyperparameters"].get("gamma", 0.99),
            **agent_stack(config),
        )
        model = algorithm_class(config["algo"]).load(model_path, device="cpu")
        for key, value in evaluation_rollout(model, venv, TRAIN_STEPS).items():
            arrays[f"{name}/train/{key}"] = value
        print(name, "recorded")
    np.savez_compressed(Path(__file__).with_name("regression_8c9fab1.npz"), **arrays)


if __name__ == "__main__":
    main()
