"""riser-gym: boundary vibration control of a 3-D riser-vessel system as an RL benchmark."""

from riser_gym.disturbances import CurrentLoad, SineSeries, VesselDisturbance
from riser_gym.measurements import (
    ForceLimits,
    ObservationScales,
    action_to_force,
    force_to_action,
    measurements_to_observation,
    observation_to_measurements,
)
from riser_gym.params import RiserParams
from riser_gym.registration import ENV_IDS, RESIDUAL_ENV_IDS, register_envs, registered_kwargs
from riser_gym.scenarios import suite
from riser_gym.simulator import RiserSimulator, stable_dt

__version__ = "0.1.0"

register_envs()

__all__ = [
    "ENV_IDS",
    "RESIDUAL_ENV_IDS",
    "CurrentLoad",
    "ForceLimits",
    "ObservationScales",
    "RiserParams",
    "RiserSimulator",
    "SineSeries",
    "VesselDisturbance",
    "action_to_force",
    "force_to_action",
    "measurements_to_observation",
    "observation_to_measurements",
    "register_envs",
    "registered_kwargs",
    "stable_dt",
    "suite",
]
