"""Stable-Baselines3 agents for the riser tasks: configs, residual RL, env factories, evaluation."""

from agents.config import ALGORITHMS, default_hyperparameters
from agents.factory import POLICY_NAMES, load_policy, make_model, make_vec_env

__all__ = [
    "ALGORITHMS",
    "POLICY_NAMES",
    "default_hyperparameters",
    "load_policy",
    "make_model",
    "make_vec_env",
]
