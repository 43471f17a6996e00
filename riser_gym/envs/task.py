"""The riser-vessel control task on a batch: action -> force, state -> observation, reward, end.

One code path for every front end: the single env (:mod:`riser_gym.envs.riser_env`) runs a
batch of one, the native vector env (:mod:`riser_gym.envs.vector`) and the SB3 adapter
(:mod:`riser_gym.envs.sb3`) run a batch of ``num_envs``; all of them step one
:class:`~riser_gym.simulator.RiserSimulator` once per control period and differ only in
their autoreset rule. Randomness comes from one ``np.random.Generator`` per env, passed in
by the front end (its seeded ``np_random``), so a batched env and single envs seeded alike
draw the same numbers.

Per control period ``control_dt`` the force ``F = a * limits`` (action ``a`` clipped to
``[-1, 1]^3``) is held on the vessel, and the cost is

    cost = w_x * (1/l) int_0^l (p^2 + q^2 + r^2) ds  +  w_u * |a|^2  +  w_du * |a - a_prev|^2

at the end of the period (trapezoidal rule over the nodes; the first step of an episode has
no previous command and no rate term); ``reward = -cost``.

A physical end (a node beyond ``displacement_limit``, or a non-finite state) ends the episode
but not its bill: the terminating step's displacement cost is the limit's,
``w_x * displacement_limit^2``, and its ``termination_cost`` charges that again for every step
left to the episode's time limit (:attr:`TaskConfig.horizon`). A crash then costs at least as
much as sitting at the limit until the time limit, so crashing never pays and crashing sooner
costs more; the episode's total cost stays comparable with full-length episodes.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import MISSING, dataclass, field

import numpy as np

from riser_gym.checks import check_boolean, check_integer, check_number
from riser_gym.disturbances import CurrentLoad, resolve_distributed_load, resolve_vessel_disturbance
from riser_gym.envs import _boundary
from riser_gym.envs.actuator import Actuator, ActuatorModel
from riser_gym.envs.randomization import DomainRandomization
from riser_gym.envs.sensor_faults import SENSOR_COUNT, SensorFaults, SensorFaultState
from riser_gym.heave import HeaveTension
from riser_gym.measurements import OBSERVATION_SIZE, ForceLimits, ObservationScales
from riser_gym.params import RiserParams
from riser_gym.registration import MAX_EPISODE_STEPS
from riser_gym.simulator import RiserSimulator
from riser_gym.wake import WakeCurrent

__all__ = ["DEFAULT_EPISODE_STEPS", "INFO_KEYS", "TERMINATION_CODES", "TERMINATION_REASONS", "TaskConfig", "RiserTask"]

#: The horizon a crash is charged to by default: the registered time limit (100 s at 0.1 s).
DEFAULT_EPISODE_STEPS = MAX_EPISODE_STEPS

#: Keys of every step's and reset's ``info`` (the same at reset, with zero costs and force):
#: the four cost parts (``termination_cost`` is zero except on a terminating step);
#: ``mean_square_displacement`` [m^2] and ``max_displacement`` [m] (the
#: largest ``|p|, |q|, |r|`` over the nodes) of the whole riser; the exact, noise-free
#: ``top_displacement`` [m] and ``top_slope`` ``(3,)`` (for analysis: the agent observes only
#: the sampled, noisy ones); ``time`` [s]; the applied ``force`` ``(3,)`` [N]; and
#: ``termination_code`` (an integer, :data:`TERMINATION_CODES`: every info value is numeric,
#: so that vectorised clients that batch every info value, such as torchrl, can).
INFO_KEYS = (
    "displacement_cost",
    "effort_cost",
    "rate_cost",
    "termination_cost",
    "mean_square_displacement",
    "max_displacement",
    "top_displacement",
    "top_slope",
    "time",
    "force",
    "termination_code",
)
#: The cost parts of ``info``: summed over the periods of a repeated action (the SB3 adapter's
#: ``action_repeat``, :class:`riser_gym.wrappers.ActionRepeat`), the other entries are the last
#: period's.
COST_KEYS = ("displacement_cost", "effort_cost", "rate_cost", "termination_cost")
#: Why an episode terminated (the names of the codes).
NOT_TERMINATED, NON_FINITE, DISPLACEMENT_LIMIT = "", "non_finite_state", "displacement_limit"
#: ``info["termination_code"]`` of each reason: 0 running (or truncated), 1 the displacement
#: limit, 2 a non-finite state; :data:`TERMINATION_REASONS` maps a code back to its name.
TERMINATION_CODES = {NOT_TERMINATED: 0, DISPLACEMENT_LIMIT: 1, NON_FINITE: 2}
TERMINATION_REASONS = {code: reason for reason, code in TERMINATION_CODES.items()}
#: Observations are clipped to ``[-OBSERVATION_BOUND, OBSERVATION_BOUND]``, the finite bounds
#: of the space; inside the displacement limit the scaled signals of a controlled riser stay
#: far below it (order one on the paper's case).
OBSERVATION_BOUND = 100.0
#: What the displacement cost measures the riser from (:class:`TaskConfig`'s ``displacement_reference``).
DISPLACEMENT_REFERENCES = ("rest", "mean_shape")
#: The scalar entries of a step's ``info``, in the order :func:`._boundary.end_period` writes them.
_PARTS = (*COST_KEYS, "mean_square_displacement", "max_displacement", "time")


#: The allowed ranges of :class:`TaskConfig`'s numbers, far beyond any sensible task and small
#: enough that no cost, array size or step count can overflow: the largest cost of an episode,
#: ``displacement_weight * displacement_limit**2 * horizon_steps``, stays below 1e24.
MAX_CONTROL_DT = 10.0  # [s]
MAX_ELEMENTS = 10_000
MAX_OBSERVATION_WINDOW = 10_000
MAX_EPISODE_LENGTH = 10**9  # [steps], also of horizon_steps
MAX_DISPLACEMENT_LIMIT = 1.0e4  # [m], ten riser lengths
MAX_WEIGHT = 1.0e6  # of each cost weight
MAX_NOISE = 1.0e3  # [m] and [rad], of each sensor noise's standard deviation
MAX_FORCE_LIMIT = 1.0e12  # [N]


def _number(name: str, value, *, low: float = 0.0, high: float, strict: bool = True, integer: bool = False):
    if integer:
        return check_integer(name, value, math.floor(low) + 1 if strict else math.ceil(low), int(high))
    return check_number(name, value, low, high, low_open=strict)


@dataclass(frozen=True)
class TaskConfig:
    """Everything that defines the task; built from the env's JSON-safe keyword arguments.

    Args:
        control_dt: control period [s]; a whole multiple of the simulator's step.
        n_elements: finite elements along the riser.
        domain_randomization: draw the plant of every episode (:class:`DomainRandomization`).
        displacement_noise: standard deviation [m] of the Gaussian noise of the laser sensors
            on the sampled top displacement ``p, q, r`` (0: off; the random task has 1e-3).
        slope_noise: standard deviation [rad] of the inclinometers' noise on the sampled top
            slopes (0: off; the random task has 1e-5, about 0.0006 degrees). The rates,
            backward differences of the noisy samples, carry the noise amplified by
            ``sqrt(2) / control_dt`` (14 for 0.1 s): 1 mm gives 1.4 cm/s on the velocities.
        observation_window: the observation is the mean of the last ``observation_window``
            control periods' signals (an integer >= 1; 1, the default: the last period's, the
            paper's sensors): the mean of the samples, and the mean of the one-period rates,
            which is the backward difference over the window. The sensors' side of an agent that
            decides every ``k`` periods (``action_repeat = k``): a boxcar filter before its
            sampling, without which the transverse top slopes' 0.8-1.2 Hz oscillations on the
            random task reach a 1 s agent aliased to slow phantom signals (results/studies/decision_interval.md).
            Fewer periods where an episode has not run that long. The score is unchanged.
        vessel_disturbance: ``"paper"`` or ``"none"``; the centre of the random draw.
        distributed_load: ``"current"`` or ``"none"``; the centre of the random draw.
        displacement_weight: ``w_x`` [1/m^2] on the mean-square displacement.
        effort_weight: ``w_u`` on ``|action|^2``.
        rate_weight: ``w_du`` on ``|action - previous action|^2`` (none on an episode's first
            step, which has no previous command). The defaults make the paper's adaptive law
            beat zero control and charge the sgn law's chattering (docs/environments.md).
        displacement_reference: what the displacement cost measures the riser from: ``"rest"``
            (the default; the v1 tasks) the straight riser at rest, ``x``; ``"mean_shape"`` (the
            v2 VIV tasks) the vibration about the episode's mean shape, ``x - x(l) s / l -
            x_bow``: the riser's displacement off its chord (the straight line from the seabed
            pin to the top, a rigid rotation that bends nothing) less the static bow of the
            episode's mean drag off that chord (:func:`riser_gym.envs.costs.static_bow`, known at
            reset from the drawn current). A riser at rest in its static shape under the mean
            drag, whatever constant force holds its top, costs zero; only vibration (the bending
            the stress ranges of DNV-RP-F204's fatigue come from) is charged.
        displacement_limit: an episode terminates when any node is further than this [m] from
            rest in any direction; the terminating step, and every step left to the time limit,
            costs ``displacement_weight * displacement_limit^2`` (module docstring).
        force_limits: ``(u, v, w)`` [N], the force of a unit action per axis.
        max_episode_steps: truncate after this many steps (``None``: never; the single env
            leaves this to Gymnasium's ``TimeLimit``).
        scenario: a task-suite scenario (:mod:`riser_gym.scenarios`: ``"viv"``, ``"actuator"``,
            ``"sensor_faults"``, ``"heave"``; in suite version 2 also ``"offshore"``, all four at
            once) or ``None`` (the base task). With a scenario, its ``level``, ``split`` and
            ``suite_version`` choose the model's settings from the scenario's table, which sets
            the scenario's own fields (passing those too is refused).
        level: ``"easy"``, ``"medium"`` or ``"hard"`` (with a scenario only).
        split: ``"train"`` (the default) or ``"test"``: the scenario's training conditions or its
            disjoint held-out ones (with a scenario only).
        suite_version: the suite's version whose level tables the scenario reads
            (:data:`riser_gym.scenarios.VERSIONS`: 1, the default, each scenario module's
            ``LEVELS``; 2, its ``LEVELS_V2``, which also has the composite ``"offshore"``).
        registered_id: the riser task id these kwargs were registered under (``gym.make``
            passes it; ``None``: built without an id). A kwarg that the id's registration fixes
            (its scenario, level and registered kwargs) given another value is refused
            (:func:`riser_gym.registration.check_registered_kwargs`): a variant is another task.
        horizon_steps: the episode length [steps] a crash is charged to: a crash at step ``k``
            also costs the limit cost for each of the ``horizon_steps - k`` steps left.
            ``None``: :data:`DEFAULT_EPISODE_STEPS`, the registered time limit. It is a task
            parameter, not read from the time limit, so that every front end charges alike (the
            single env cannot see the ``TimeLimit`` that ``gym.make`` wraps around it): with
            another ``max_episode_steps``, pass the same ``horizon_steps``.
        actuator: ``None`` (the ideal instantaneous force) or the thrusters' saturation, rate
            limit, lag and delay (:class:`riser_gym.envs.actuator.ActuatorModel`, or a dict of
            its fields); the cost stays on the command, ``info["force"]`` is the applied force.
        sensor_faults: ``None`` (healthy sensors) or the dropouts, bias drift and outliers of
            the six sensors (:class:`riser_gym.envs.sensor_faults.SensorFaults`, or a dict of its
            fields); the observation then has 18 entries, the last six the sensors' validity.
        viv: the vortex-induced-vibration scenario, a dict of :class:`riser_gym.wake.WakeCurrent`'s
            fields (``None``: off): each episode draws its current and the wake oscillators'
            initial state; the wake's current replaces ``distributed_load``.
        heave: the heave-driven tension scenario, a dict of :class:`riser_gym.heave.HeaveTension`'s
            fields (``None``: off): each episode draws its sea state. Both draw after the
            randomisation's draws (docs/scenarios/viv.md, heave.md).

    Every number has a finite range (a ``ValueError`` names the parameter and the range):
    ``control_dt`` in (0, 10] s, ``n_elements`` in [4, 10000], ``observation_window`` in
    [1, 10000], ``max_episode_steps`` and ``horizon_steps`` in [1, 1e9], ``displacement_limit``
    in (0, 1e4] m, each weight in [0, 1e6], each noise in [0, 1e3], each force limit in
    (0, 1e12] N; so no cost, size or step count can overflow.
    """

    control_dt: float = 0.1
    n_elements: int = 100
    domain_randomization: bool = False
    displacement_noise: float = 0.0
    slope_noise: float = 0.0
    observation_window: int = 1
    vessel_disturbance: str = "paper"
    distributed_load: str = "current"
    displacement_weight: float = 0.01
    effort_weight: float = 0.1
    rate_weight: float = 100.0
    displacement_limit: float = 50.0
    force_limits: tuple[float, float, float] = (ForceLimits.u, ForceLimits.v, ForceLimits.w)
    max_episode_steps: int | None = None
    horizon_steps: int | None = None
    randomization: DomainRandomization = field(default_factory=DomainRandomization)
    scales: ObservationScales = field(default_factory=ObservationScales)
    actuator: ActuatorModel | None = None
    sensor_faults: SensorFaults | None = None
    viv: WakeCurrent | None = None
    heave: HeaveTension | None = None
    displacement_reference: str = "rest"
    scenario: str | None = None
    level: str | None = None
    split: str = "train"
    suite_version: int = 1
    registered_id: str | None = None

    def __post_init__(self) -> None:
        if self.registered_id is not None:
            from riser_gym.registration import check_registered_kwargs

            given = {name: getattr(self, name) for name in self.__dataclass_fields__}
            check_registered_kwargs(self.registered_id, given)
        self._resolve_scenario()
        object.__setattr__(self, "control_dt", _number("control_dt", self.control_dt, high=MAX_CONTROL_DT))
        n_elements = _number("n_elements", self.n_elements, low=4, high=MAX_ELEMENTS, strict=False, integer=True)
        object.__setattr__(self, "n_elements", n_elements)
        object.__setattr__(
            self, "domain_randomization", check_boolean("domain_randomization", self.domain_randomization)
        )
        for name in ("displacement_noise", "slope_noise"):
            object.__setattr__(self, name, _number(name, getattr(self, name), high=MAX_NOISE, strict=False))
        window = check_integer("observation_window", self.observation_window, 1, MAX_OBSERVATION_WINDOW)
        object.__setattr__(self, "observation_window", window)
        for name in ("displacement_weight", "effort_weight", "rate_weight"):
            object.__setattr__(self, name, _number(name, getattr(self, name), high=MAX_WEIGHT, strict=False))
        limit = _number("displacement_limit", self.displacement_limit, high=MAX_DISPLACEMENT_LIMIT)
        object.__setattr__(self, "displacement_limit", limit)
        for name, value in (
            ("vessel_disturbance", self.vessel_disturbance),
            ("distributed_load", self.distributed_load),
        ):
            if not isinstance(value, str):
                raise ValueError(f"{name} must be given by name (a str), got {value!r}")
        if self.displacement_reference not in DISPLACEMENT_REFERENCES:
            raise ValueError(
                f"displacement_reference must be one of {list(DISPLACEMENT_REFERENCES)}, "
                f"got {self.displacement_reference!r}"
            )
        resolve_vessel_disturbance(self.vessel_disturbance)
        resolve_distributed_load(self.distributed_load)
        limits = tuple(self.force_limits) if isinstance(self.force_limits, (list, tuple)) else ()
        if len(limits) != 3:
            raise ValueError(f"force_limits must be three numbers (u, v, w) [N], got {self.force_limits!r}")
        object.__setattr__(
            self, "force_limits", tuple(_number("force_limits", f, high=MAX_FORCE_LIMIT) for f in limits)
        )
        for name, kind, optional in (
            ("randomization", DomainRandomization, False),
            ("scales", ObservationScales, False),
            ("actuator", ActuatorModel, True),
            ("sensor_faults", SensorFaults, True),
            ("viv", WakeCurrent, True),
            ("heave", HeaveTension, True),
        ):
            value = getattr(self, name)
            if optional and value is None:
                continue
            if isinstance(value, dict):  # JSON-safe kwargs: a dict of the dataclass's fields
                unknown = set(value) - set(kind.__dataclass_fields__)
                if unknown:
                    fields = list(kind.__dataclass_fields__)
                    raise ValueError(f"{name} has no fields {sorted(unknown)}; {kind.__name__} has {fields}")
                value = kind(**value)
            if not isinstance(value, kind):
                raise ValueError(f"{name} must be {kind.__name__} or a dict of its fields, got {value!r}")
            object.__setattr__(self, name, value)
        for name in ("max_episode_steps", "horizon_steps"):
            if getattr(self, name) is not None:
                steps = _number(name, getattr(self, name), low=1, high=MAX_EPISODE_LENGTH, strict=False, integer=True)
                object.__setattr__(self, name, steps)
        if self.actuator is not None:
            self.actuator.delay_periods(self.control_dt)
        if self.displacement_reference == "mean_shape" and self.viv is None:
            raise ValueError(
                "displacement_reference='mean_shape' needs the viv scenario: its drawn current's mean drag is the "
                "mean shape's load"
            )

    def _resolve_scenario(self) -> None:
        """Install the scenario's settings for its level and split (:mod:`riser_gym.scenarios`)."""
        from riser_gym import scenarios

        if self.scenario is None:
            if self.level is not None or self.split != "train" or self.suite_version != 1:
                raise ValueError(
                    f"level, split and suite_version need a scenario, got level={self.level!r}, "
                    f"split={self.split!r}, suite_version={self.suite_version!r}"
                )
            return
        if self.level is None:
            raise ValueError(f"scenario {self.scenario!r} needs a level, one of {list(scenarios.LEVELS)}")
        settings = scenarios.scenario_kwargs(self.scenario, self.level, self.split, self.suite_version)
        defaults = {
            name: f.default_factory() if f.default is MISSING else f.default
            for name, f in self.__dataclass_fields__.items()
        }
        for name, value in settings.items():
            if getattr(self, name) != defaults[name]:
                raise ValueError(
                    f"{name} is set by scenario {self.scenario!r} (level {self.level!r}, split {self.split!r}, "
                    f"suite v{self.suite_version}); "
                    "pass either the scenario or the field"
                )
            object.__setattr__(self, name, value)

    @property
    def random_draws(self) -> tuple[str, ...]:
        """The task's random draws, by their kwargs: the plant (``domain_randomization``), the
        sensor noise, each scenario that draws per episode or per step (``viv``, ``heave``,
        ``sensor_faults``; the actuator draws nothing). Empty: every episode is the same for a
        deterministic policy, whatever its seed (tested against the env's generators)."""
        drawn = {
            "domain_randomization": self.domain_randomization,
            "displacement_noise": self.displacement_noise > 0,
            "slope_noise": self.slope_noise > 0,
            "viv": self.viv is not None,
            "heave": self.heave is not None,
            "sensor_faults": self.sensor_faults is not None,
        }
        return tuple(name for name, draws in drawn.items() if draws)

    @property
    def horizon(self) -> int:
        """The episode length [steps] a crash is charged to (``horizon_steps``)."""
        return self.horizon_steps or DEFAULT_EPISODE_STEPS

    @property
    def limits(self) -> ForceLimits:
        return ForceLimits(*self.force_limits)


class RiserTask:
    """A batch of ``num_envs`` riser-vessel control tasks on one batched simulator.

    The front end owns the random generators and the autoreset rule; this class owns the
    physics, the sensors, the reward and the episode end.
    """

    def __init__(self, num_envs: int, config: TaskConfig) -> None:
        self.config = config
        self.num_envs = num_envs
        self.nominal_params = RiserParams()
        self.nominal_vessel = resolve_vessel_disturbance(config.vessel_disturbance)
        self.nominal_load = resolve_distributed_load(config.distributed_load)
        # Born with the stiffest plant of the ranges, so that the time step the simulator picks
        # is stable for every draw; each reset then installs its episode's plant.
        born = (
            config.randomization.stiffest(self.nominal_params) if config.domain_randomization else self.nominal_params
        )
        if config.heave is not None:  # and with the largest tension the heave can give it
            born = born.replace(T=config.heave.largest_tension(born.T))
        self.sim = RiserSimulator(
            born,
            n_elements=config.n_elements,
            num_envs=num_envs,
            vessel_disturbance=self.nominal_vessel,
            distributed_load=self.nominal_load,
        )
        try:
            self.sim.steps_for(config.control_dt)
        except ValueError:
            raise ValueError(
                f"control_dt={config.control_dt} s must be a whole multiple of the simulator step "
                f"{self.sim.dt} s (n_elements={config.n_elements})"
            ) from None
        self._period_steps = self.sim.steps_for(config.control_dt)
        self.sim.set_params(self.nominal_params)
        self.force_limits = config.limits.vector()
        scales = config.scales.vector()
        self._inverse_scales = 1.0 / scales
        self._noise_std = np.repeat([config.displacement_noise, config.slope_noise], 3)
        # trapezoidal weights of (1/l) int ds over the nodes
        self._node_weights = np.full(config.n_elements + 1, 1.0 / config.n_elements)
        self._node_weights[[0, -1]] *= 0.5
        self._cost_weights = np.array([config.displacement_weight, config.effort_weight, config.rate_weight])
        self._new_displacement_reference()
        self._limit_cost = config.displacement_weight * config.displacement_limit**2
        self._all = np.ones(num_envs, dtype=bool)
        self._no_noise = np.zeros((num_envs, 6))
        # per-env state of the sensors and the rate cost
        self._sample = np.zeros((num_envs, 6))
        self._new_sample_ring()
        self._previous_action = np.zeros((num_envs, 3))
        self._has_previous_action = np.zeros(num_envs, dtype=bool)
        self.elapsed_steps = np.zeros(num_envs, dtype=np.int64)
        self._new_scenario_state()

    def _new_scenario_state(self) -> None:
        """The per-env state of the actuator and sensor-fault models (``None`` where off)."""
        config, n, dt = self.config, self.num_envs, self.config.control_dt
        self._actuator = None if config.actuator is None else Actuator(config.actuator, n, self.force_limits, dt)
        self._faults = None if config.sensor_faults is None else SensorFaultState(config.sensor_faults, n, dt)
        self._all_valid = np.ones((n, SENSOR_COUNT), dtype=bool)
        self.observation_size = OBSERVATION_SIZE + (SENSOR_COUNT if self._faults is not None else 0)

    def _new_displacement_reference(self) -> None:
        """The chord ``(N + 1,)`` and the per-env reference shapes ``(num_envs, 3, N + 1)`` the
        displacement cost is measured from (zeros: from rest; :class:`TaskConfig`'s
        ``displacement_reference``); a ``"mean_shape"`` task sets each env's bow at its reset."""
        nodes = self.config.n_elements + 1
        about_mean = self.config.displacement_reference == "mean_shape"
        self._chord = np.linspace(0.0, 1.0, nodes) if about_mean else np.zeros(nodes)
        self._reference = np.zeros((self.num_envs, 3, nodes))

    def mean_shape(self, ids=None) -> np.ndarray:
        """``(k, 3, N + 1)``: the static bow [m] each env's displacement cost is measured from (off
        the chord; zero for a task charging from rest), for envs ``ids`` (all where ``None``)."""
        ids = np.arange(self.num_envs) if ids is None else np.asarray(ids, dtype=np.int64)
        return self._reference[ids].copy()

    def _set_mean_shape(self, ids: np.ndarray) -> None:
        """The static bow of each env's drawn wake current's mean drag (:func:`.costs.static_bow`,
        on its drawn plant's tension and bending stiffness), along the current's heading."""
        from riser_gym import _layout as L
        from riser_gym.envs.costs import static_bow

        for e in ids:
            wake, params = self.sim.wakes[e], self.sim.params[e]
            self._reference[e] = 0.0
            if wake is None:
                continue
            bow = static_bow(self.sim._wake_coef[e, L.WAKE_DRAG], params.T, params.EI, self.sim.h)
            self._reference[e, 0] = math.cos(wake.heading) * bow
            self._reference[e, 1] = math.sin(wake.heading) * bow

    def _new_sample_ring(self) -> None:
        """The last ``observation_window + 1`` samples of each env (a ring; used where the window
        is > 1)."""
        self._samples = np.zeros((self.config.observation_window + 1, self.num_envs, 6))
        self._slot = np.zeros(self.num_envs, dtype=np.int64)  # where the next sample goes
        self._stored = np.zeros(self.num_envs, dtype=np.int64)  # samples since the episode's start

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        if "_samples" not in state:  # pickled before observation_window existed (no window)
            self._new_sample_ring()
        if "_period_steps" not in state:  # pickled before the step cached it
            self._period_steps = self.sim.steps_for(self.config.control_dt)
        if "_all_valid" not in state:  # pickled before the actuator and sensor-fault models
            self._new_scenario_state()
        if "_chord" not in state:  # pickled before the displacement reference (a task charging from rest)
            self._new_displacement_reference()

    def _noise(self, envs, rngs: Sequence[np.random.Generator]) -> np.ndarray:
        """Sensor noise ``(num_envs, 6)`` [m, 1] on the sampled displacement and slope of ``envs``."""
        if not (self.config.displacement_noise or self.config.slope_noise):
            return self._no_noise
        noise = np.zeros((self.num_envs, 6))
        for e in envs:
            noise[e] = self._noise_std * rngs[e].standard_normal(6)
        return noise

    def _observe_and_score(self, active: np.ndarray, noise: np.ndarray, action: np.ndarray, valid=None):
        """Sensors and costs of the ``active`` envs (the fused loop of :mod:`._boundary`); a sensor
        not ``valid`` repeats its previous sample (all valid where ``None``)."""
        arguments = self._sensor_arguments(active, noise, action, valid)
        _boundary.observe_and_score(*arguments)
        return self._finish_observation(active, arguments)

    def _sensor_arguments(self, active: np.ndarray, noise: np.ndarray, action: np.ndarray, valid) -> tuple:
        """The arguments of :func:`._boundary.observe_and_score`, its outputs (``observation``,
        ``costs``, ``max_abs``, ``top``) freshly allocated last."""
        n = self.num_envs
        return (
            self.sim._x,
            active,
            noise,
            self._all_valid if valid is None else valid,
            self._sample,
            1.0 / self.config.control_dt,
            1.0 / (2.0 * self.sim.h),
            self._inverse_scales,
            OBSERVATION_BOUND,
            self._node_weights,
            self._chord,
            self._reference,
            action,
            self._previous_action,
            self._has_previous_action,
            self._cost_weights,
            np.zeros((n, self.observation_size), dtype=np.float32),
            np.zeros((n, 4)),
            np.zeros(n),
            np.empty((n, 6)),
        )

    def _finish_observation(self, active: np.ndarray, arguments: tuple):
        """``(observation, costs, max_abs, top)`` of :meth:`_sensor_arguments`' outputs, the
        observation window's mean and the sensors' validity applied."""
        observation, costs, max_abs, top = arguments[-4:]
        if self.config.observation_window > 1:
            self._window_mean(active, observation)
        if self._faults is not None:  # the validity mask after the twelve signals
            observation[:, OBSERVATION_SIZE:] = arguments[3]
        return observation, costs, max_abs, top

    def _window_mean(self, active: np.ndarray, observation: np.ndarray) -> None:
        """Store the ``active`` envs' newest sample and replace their observation by the window's
        mean (module docstring of :class:`TaskConfig`, ``observation_window``); the first
        observation of an episode keeps its rates (set by :meth:`reset`)."""
        m, ids = self.config.observation_window, np.flatnonzero(active)
        size = m + 1
        sample = self._sample[ids]  # the kernel's newest (noisy) sample
        self._samples[self._slot[ids], ids] = sample
        self._slot[ids] = (self._slot[ids] + 1) % size
        self._stored[ids] = np.minimum(self._stored[ids] + 1, size)
        newest = self._slot[ids] - 1
        count = np.minimum(self._stored[ids], m)  # samples in the mean
        total = np.zeros_like(sample)
        for back in range(m):
            total += np.where((back < count)[:, None], self._samples[(newest - back) % size, ids], 0.0)
        periods = self._stored[ids] - 1  # one-period rates in the window (at most m)
        oldest = self._samples[(newest - periods) % size, ids]
        rates = (sample - oldest) / (np.maximum(periods, 1) * self.config.control_dt)[:, None]
        bound = OBSERVATION_BOUND
        observation[ids, :6] = np.clip(np.nan_to_num(total / count[:, None] * self._inverse_scales[:6]), -bound, bound)
        moved = ids[periods > 0]
        scaled = np.clip(np.nan_to_num(rates * self._inverse_scales[6:]), -bound, bound)
        observation[moved, 6:OBSERVATION_SIZE] = scaled[periods > 0]

    # ------------------------------------------------------------------ episode
    def reset(self, ids, rngs: Sequence[np.random.Generator], options: dict | None = None):
        """Start new episodes in envs ``ids`` (indices); ``rngs[e]`` is env e's generator.

        Options (all optional): ``displacement`` and ``velocity``, ``(3, N + 1)`` initial
        fields [m], [m/s] that replace the task's initial state (after the random draw, so the
        draws stay aligned). With an initial velocity the first observation's rates are its
        exact top values; at rest they are zero (no sample precedes the first).

        Returns:
            ``(observation (k, 12) float32 (18 with sensor faults), info dict of (k, ...) arrays)`` for the ``k`` ids.
        """
        ids = np.asarray(ids, dtype=np.int64)
        if options is not None and not isinstance(options, dict):
            raise ValueError(f"options must be a dict or None, got {type(options).__name__}")
        options = dict(options or {})
        unknown = set(options) - {"displacement", "velocity"}
        if unknown:
            raise ValueError(f"reset options must be among 'displacement', 'velocity'; got {sorted(unknown)}")
        # check the given fields before the draw, so that a refused reset changes nothing
        for name in ("displacement", "velocity"):
            if options.get(name) is not None:
                self.sim._state_array(options[name], len(ids), name)
        displacement = None
        if self.config.domain_randomization:
            draws = [
                self.config.randomization.draw(
                    rngs[e], self.nominal_params, self.nominal_vessel, self.nominal_load, self.sim.s
                )
                for e in ids
            ]
            self.sim.set_params([d.params for d in draws], ids)
            self.sim.set_disturbances([d.vessel_disturbance for d in draws], [d.distributed_load for d in draws], ids)
            displacement = np.stack([d.displacement for d in draws])
        wake = None
        if self.config.viv is not None:  # the wake's current replaces the distributed load
            wakes = [self.config.viv.draw(rngs[e], self.sim.n_elements + 1) for e in ids]
            self.sim.set_disturbances(distributed_load=CurrentLoad.none(), env_ids=ids)
            self.sim.set_wake([w for w, _ in wakes], ids)
            wake = np.stack([initial for _, initial in wakes])
        if self.config.heave is not None:
            self.sim.set_heave([self.config.heave.draw(rngs[e]) for e in ids], ids)
        if options.get("displacement") is not None:
            displacement = options["displacement"]
        self.sim.reset(displacement=displacement, velocity=options.get("velocity"), env_ids=ids, wake=wake)
        if self.config.displacement_reference == "mean_shape":
            self._set_mean_shape(ids)
        active = np.zeros(self.num_envs, dtype=bool)
        active[ids] = True
        self._stored[ids] = 0  # the reset sample is the first of the episode
        if self._actuator is not None:
            self._actuator.reset(ids)
        if self._faults is not None:  # healthy, calibrated sensors; the reset sample is fault-free
            self._faults.reset(ids)
        observation, costs, max_abs, top = self._observe_and_score(
            active, self._noise(ids, rngs), np.zeros((self.num_envs, 3))
        )
        observation = observation[ids]
        if options.get("velocity") is None:
            observation[:, 6:OBSERVATION_SIZE] = 0.0
        else:
            rates = np.concatenate([self.sim.top_velocity[ids], self.sim.top_slope_rate[ids]], axis=1)
            scaled = rates * self._inverse_scales[6:]
            observation[:, 6:OBSERVATION_SIZE] = np.clip(scaled, -OBSERVATION_BOUND, OBSERVATION_BOUND)
        self._previous_action[ids] = 0.0
        self._has_previous_action[ids] = False
        self.elapsed_steps[ids] = 0
        k = len(ids)
        info = {
            "displacement_cost": np.zeros(k),
            "effort_cost": np.zeros(k),
            "rate_cost": np.zeros(k),
            "termination_cost": np.zeros(k),
            "mean_square_displacement": costs[ids, 3],
            "max_displacement": max_abs[ids],
            "top_displacement": top[ids, :3],
            "top_slope": top[ids, 3:],
            "time": np.zeros(k),
            "force": np.zeros((k, 3)),
            "termination_code": np.zeros(k, dtype=np.int64),
        }
        return observation, info

    def _action_array(self, action) -> np.ndarray:
        """The ``(num_envs, 3)`` float array of ``action``, refusing wrong shapes and complex values
        (a complex action would otherwise be cut to its real part, silently)."""
        arr = np.asarray(action)
        if arr.dtype.kind == "c":
            raise ValueError(f"action must be real, got a complex {arr.dtype} array")
        arr = np.asarray(arr, dtype=float)
        if arr.shape != (self.num_envs, 3):
            if self.num_envs == 1 and arr.shape == (3,):
                arr = arr[None]
            else:
                expected = "(3,)" if self.num_envs == 1 else f"({self.num_envs}, 3)"
                raise ValueError(f"action must have shape {expected}, got {arr.shape}")
        return arr

    def check_action(self, action) -> np.ndarray:
        """The ``(num_envs, 3)`` float action, refusing wrong shapes, complex and non-finite values
        (a complex action would otherwise be cut to its real part, silently)."""
        arr = self._action_array(action)
        if not np.isfinite(arr).all():
            raise ValueError(f"action must be finite, got {action!r}")
        return arr

    def command(self, action) -> tuple[np.ndarray, np.ndarray]:
        """``(clipped, force)``: the action, checked as by :meth:`check_action`, clipped to
        ``[-1, 1]``, and the force [N] it commands, both ``(num_envs, 3)`` (one numba pass)."""
        arr = self._action_array(action)
        clipped, force = np.empty(arr.shape), np.empty(arr.shape)
        if not _boundary.command(arr, self.force_limits, clipped, force):
            self.check_action(action)  # raises: an entry is not finite
        return clipped, force

    def step(self, action, rngs: Sequence[np.random.Generator], skip=None):
        """Advance every env one control period under ``action`` (``(num_envs, 3)``).

        ``skip`` (bool mask) marks envs the caller will reset right after: they are advanced
        with the batch (the simulator steps all envs), but draw no noise and leave their
        sensor and cost state alone, so their generators stay aligned with a single env's;
        their rows of the returned arrays are meaningless.

        Returns:
            ``(observation, reward, terminated, truncated, info)`` arrays over the batch.
        """
        observation, reward, terminated, truncated, parts, top, force, code = self._period(action, rngs, skip)
        info = dict(zip(_PARTS, parts, strict=True))
        info.update(top_displacement=top[:, :3], top_slope=top[:, 3:], force=force, termination_code=code)
        return observation, reward, terminated, truncated, info

    def step_one(self, action, rng: np.random.Generator):
        """:meth:`step` of a batch of one (the single env) in plain values: ``(observation (12,) or (18,),
        reward float, terminated bool, truncated bool, info)``, ``info`` of Python floats and
        ``int`` (``(3,)`` arrays for the top displacement, slope and force), in :data:`INFO_KEYS`'
        order. The same numbers as a batch's row: only the packing differs."""
        observation, reward, terminated, truncated, parts, top, force, code = self._period(action, (rng,), None)
        *costs, time = parts[:, 0].tolist()
        info = dict(zip(_PARTS[:-1], costs, strict=True))
        info.update(top_displacement=top[0, :3], top_slope=top[0, 3:], time=time, force=force[0])
        info["termination_code"] = int(code[0])
        return observation[0], float(reward[0]), bool(terminated[0]), bool(truncated[0]), info

    def _period(self, action, rngs: Sequence[np.random.Generator], skip):
        """One control period of :meth:`step`: ``(observation, reward, terminated, truncated,
        parts, top, force, termination_code)``, ``parts`` the ``(len(_PARTS), num_envs)`` scalar
        entries of ``info`` (:func:`._boundary.end_period`), ``top`` the exact top displacement
        and slope ``(num_envs, 6)``."""
        config, n = self.config, self.num_envs
        action, force = self.command(action)
        if self._actuator is not None:  # the thrusters between command and force (the cost stays on the command)
            force = self._actuator.apply(force)
        # a finite (num_envs, 3) force: advance()'s checks hold
        threaded = self.sim._advance_steps(force, self._period_steps)
        active = self._all if skip is None else ~skip
        envs = range(n) if skip is None else np.flatnonzero(active)
        noise = self._noise(envs, rngs)
        valid = None
        if self._faults is not None:  # drawn after the noise, so that the fault-free tasks draw as before
            noise = self._faults.advance(envs, rngs, noise)
            valid = self._faults.valid
        arguments = self._sensor_arguments(active, noise, action, valid)
        reward, parts = np.empty(n), np.empty((len(_PARTS), n))
        terminated, truncated = np.empty(n, dtype=bool), np.empty(n, dtype=bool)
        code = np.empty(n, dtype=np.int64)
        # on the threads that advanced the batch, each env where its field is in cache
        end_period = _boundary.end_period_parallel if threaded else _boundary.end_period
        end_period(
            *arguments,
            self.sim._finite,
            self.elapsed_steps,
            self.sim._steps,
            self.sim.dt,
            config.displacement_limit,
            self._limit_cost,
            config.horizon,
            config.max_episode_steps or 0,
            TERMINATION_CODES[DISPLACEMENT_LIMIT],
            TERMINATION_CODES[NON_FINITE],
            reward,
            terminated,
            truncated,
            code,
            parts,
        )
        observation, _, _, top = self._finish_observation(active, arguments)
        return observation, reward, terminated, truncated, parts, top, force, code
