"""Tests of the Gymnasium environments: checkers, determinism, batching, reward, bad input."""

from __future__ import annotations

import json
import pickle
import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode

import riser_gym
from riser_gym.envs import DomainRandomization, RiserVesselEnv, RiserVesselVectorEnv
from riser_gym.envs.task import INFO_KEYS, OBSERVATION_BOUND, TERMINATION_CODES, TERMINATION_REASONS
from riser_gym.envs.vector import VECTOR_INFO_KEYS
from riser_gym.measurements import (
    ForceLimits,
    ObservationScales,
    action_to_force,
    measurements_to_observation,
    observation_to_measurements,
)
from riser_gym.params import RiserParams
from tests.limits import EVALUATION_RTOL, HANG_GUARD_S, assert_observations_agree

ENV_IDS = sorted(riser_gym.ENV_IDS)
PARTS = ("displacement_cost", "effort_cost", "rate_cost", "termination_cost")


def _actions(seed: int, n: int, shape=(3,)) -> np.ndarray:
    """Seeded actions, partly outside [-1, 1] so that the clipping is exercised."""
    return np.random.default_rng(seed).uniform(-1.3, 1.3, (n, *shape)).astype(np.float32)


# ---------------------------------------------------------------------- registration
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_every_id_makes_single_and_vector_envs(env_id):
    for name in (env_id, f"riser_gym:{env_id}"):
        env = gym.make(name)
        assert isinstance(env.unwrapped, RiserVesselEnv)
        assert env.spec.max_episode_steps == 1000
        json.dumps(env.spec.kwargs)  # JSON-safe: names and numbers only
        env.close()
    vec = gym.make_vec(env_id, num_envs=3)
    assert isinstance(vec, RiserVesselVectorEnv)
    assert vec.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    assert vec.config.max_episode_steps == 1000
    assert vec.observation_space.shape == (3, 12) and vec.action_space.shape == (3, 3)
    vec.close()


def test_registration_in_a_fresh_process_and_lazy_imports():
    code = (
        "import sys, gymnasium as gym\n"
        "env = gym.make('riser_gym:RiserVessel3DRandom-v1')\n"
        "env.reset(seed=0); env.step(env.action_space.sample())\n"
        "heavy = [m for m in ('matplotlib', 'stable_baselines3', 'torch') if m in sys.modules]\n"
        "assert not heavy, heavy\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=HANG_GUARD_S)


# ---------------------------------------------------------------------- checkers
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_gymnasium_check_env(env_id):
    env = gym.make(env_id, render_mode="rgb_array")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped)  # the raw env, as the checker asks; no warning is left
    env.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_sb3_check_env(env_id):
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env = gym.make(env_id)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sb3_check_env(env.unwrapped, warn=True)
    env.close()


# ---------------------------------------------------------------------- determinism
def _rollout(env, seed: int, actions: np.ndarray):
    obs, info = env.reset(seed=seed)
    out = [obs]
    for action in actions:
        obs, reward, terminated, truncated, info = env.step(action)
        out.append(np.concatenate([obs, [reward, terminated, truncated]]))
    return np.array(out[1:]), out[0]


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_same_seed_same_rollout(env_id):
    actions = _actions(0, 20)
    a, first_a = _rollout(gym.make(env_id), 3, actions)
    b, first_b = _rollout(gym.make(env_id), 3, actions)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(first_a, first_b)
    c, first_c = _rollout(gym.make(env_id), 4, actions)
    if env_id == "RiserVessel3DRandom-v1":
        assert not np.array_equal(first_a, first_c)  # another seed, another plant
    else:
        np.testing.assert_array_equal(a, c)  # the nominal task has no randomness


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_pickle_round_trip(env_id):
    env = gym.make(env_id, render_mode="rgb_array")
    env.reset(seed=1)
    for action in _actions(1, 5):
        env.step(action)
    env.render()  # the renderer is dropped from the pickle and rebuilt
    clone = pickle.loads(pickle.dumps(env))
    for action in _actions(2, 5):
        step_a, step_b = env.step(action), clone.step(action)
        np.testing.assert_array_equal(step_a[0], step_b[0])
        assert step_a[1:4] == step_b[1:4]
    assert clone.render().shape == env.render().shape


def test_a_task_pickled_before_observation_window_existed_still_loads_and_steps():
    """Checkpoints of earlier versions (agents/checkpoints.py's env.pkl) hold tasks without the
    sample ring of observation_window; they load without a window and step as a current pickle does."""
    env = gym.make("RiserVessel3DRandom-v1")
    env.reset(seed=4)
    for action in _actions(1, 3):
        env.step(action)
    current = pickle.loads(pickle.dumps(env))
    for name in ("_samples", "_slot", "_stored"):  # what an earlier version's task lacked
        delattr(env.unwrapped.task, name)
    old = pickle.loads(pickle.dumps(env))
    assert old.unwrapped.task._samples.shape == (2, 1, 6)  # window 1 + 1
    for action in _actions(2, 5):
        step_a, step_b = old.step(action), current.step(action)
        np.testing.assert_array_equal(step_a[0], step_b[0])
        assert step_a[1:4] == step_b[1:4]


# ---------------------------------------------------------------------- batching
def _assert_info_equal(info_a: dict, info_b: dict, keys=INFO_KEYS):
    for key in keys:
        a, b = np.asarray(info_a[key]), np.asarray(info_b[key])
        if a.dtype == object or b.dtype == object:
            assert list(a) == list(b), key
        else:
            np.testing.assert_array_equal(a, b, err_msg=key)


MODES = [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP, AutoresetMode.DISABLED]


@pytest.mark.parametrize("mode", MODES, ids=lambda m: m.value)
@pytest.mark.parametrize(
    ("env_id", "num_envs"),
    [(i, 3) for i in ENV_IDS] + [pytest.param("RiserVessel3DRandom-v1", 9, marks=pytest.mark.cross_backend)],
)
def test_vector_env_matches_sync_vector_env_across_autoresets(env_id, num_envs, mode):
    # a low displacement limit makes some random episodes (of top offsets up to 10 m) terminate,
    # the time limit truncates the rest; 9 envs run the simulator's multi-threaded kernel, another
    # compiled function than the single envs' serial one, but the same arithmetic in the same
    # order (no fast-math, no FMA contraction): bit for bit on any CPU, so checked on two
    random_task = env_id == "RiserVessel3DRandom-v1"
    kwargs = dict(max_episode_steps=4, displacement_limit=9.0 if random_task else 50.0)
    native = gym.make_vec(env_id, num_envs=num_envs, autoreset_mode=mode, **kwargs)  # a kwarg: a custom env
    sync = gym.make_vec(
        env_id, num_envs=num_envs, vectorization_mode="sync", vector_kwargs={"autoreset_mode": mode}, **kwargs
    )
    assert isinstance(native, RiserVesselVectorEnv) and isinstance(sync, gym.vector.SyncVectorEnv)
    assert native.autoreset_mode == mode == native.metadata["autoreset_mode"] == sync.metadata["autoreset_mode"]
    keys = list(VECTOR_INFO_KEYS) + ["_" + k for k in VECTOR_INFO_KEYS]
    obs_n, info_n = native.reset(seed=11)
    obs_s, info_s = sync.reset(seed=11)
    np.testing.assert_array_equal(obs_n, obs_s)
    _assert_info_equal(info_n, info_s, keys)
    assert all(np.asarray(info_n[k]).dtype != object for k in info_n)  # every info value numeric or bool
    ends = np.zeros(2, dtype=int)
    finals = 0
    for actions in _actions(5, 14, (num_envs, 3)):
        out_n, out_s = native.step(actions), sync.step(actions)
        for a, b in zip(out_n[:4], out_s[:4], strict=True):
            np.testing.assert_array_equal(a, b)
        _assert_info_equal(out_n[4], out_s[4], keys)
        if mode == AutoresetMode.SAME_STEP and "final_obs" in out_s[4]:
            finals += 1
            mask = out_s[4]["_final_obs"]
            np.testing.assert_array_equal(out_n[4]["_final_obs"], mask)
            np.testing.assert_array_equal(out_n[4]["final_obs"][mask], np.stack(out_s[4]["final_obs"][mask]))
            final_n, final_s = out_n[4]["final_info"], out_s[4]["final_info"]
            for key in VECTOR_INFO_KEYS:
                np.testing.assert_array_equal(final_n["_" + key], final_s["_" + key])
                np.testing.assert_array_equal(np.asarray(final_n[key])[mask], np.asarray(final_s[key])[mask])
        if mode == AutoresetMode.DISABLED and (out_n[2] | out_n[3]).any():
            ended = out_n[2] | out_n[3]
            with pytest.raises(ValueError, match="reset them first"):
                native.step(actions)
            obs_n, _ = native.reset(options={"reset_mask": ended})
            obs_s, _ = sync.reset(options={"reset_mask": ended.copy()})
            np.testing.assert_array_equal(obs_n, obs_s)
        ends += [out_n[2].sum(), out_n[3].sum()]
    assert ends[1] > 0  # truncations happened (and were reset)
    if random_task:
        assert ends[0] > 0  # and terminations too
    if mode == AutoresetMode.SAME_STEP:
        assert finals > 0


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(env_id="RiserVessel3D-v1", displacement_noise=1e-3, slope_noise=1e-5, displacement_limit=10.01),
        dict(env_id="RiserVessel3DRandom-v1", displacement_limit=9.0),
        dict(env_id="RiserVessel3DRandom-v1", displacement_limit=9.0, observation_window=3),
    ],
    ids=["nominal-noise", "random", "random-window"],
)
def test_the_single_env_step_is_the_batched_step_bit_for_bit(kwargs):
    """The single env packs a batch of one into plain values (RiserTask.step_one); the vector env
    steps the batch (RiserTask.step). Over episodes that crash, are truncated and restart, with
    sensor noise and random plants, every number is the same, and the single env's are plain."""
    kwargs = dict(kwargs)
    env_id, n = kwargs.pop("env_id"), 3
    singles = [gym.make(env_id, max_episode_steps=9, **kwargs) for _ in range(n)]
    batch = gym.make_vec(env_id, num_envs=n, autoreset_mode=AutoresetMode.SAME_STEP, max_episode_steps=9, **kwargs)
    obs_b, info_b = batch.reset(seed=30)
    for e, single in enumerate(singles):
        obs, info = single.reset(seed=30 + e)
        np.testing.assert_array_equal(obs, obs_b[e])
        _assert_info_equal(info, {key: value[e] for key, value in info_b.items()})
    ends = np.zeros(2, dtype=int)
    for actions in _actions(8, 40, (n, 3)):
        obs_b, reward_b, terminated_b, truncated_b, info_b = batch.step(actions)
        for e, single in enumerate(singles):
            obs, reward, terminated, truncated, info = single.step(actions[e])
            assert type(reward) is float and type(terminated) is bool and type(truncated) is bool
            assert type(info["termination_code"]) is int and type(info["time"]) is float
            assert info["force"].shape == info["top_displacement"].shape == info["top_slope"].shape == (3,)
            ended = terminated or truncated
            step_obs, step_info = (info_b["final_obs"][e], info_b["final_info"]) if ended else (obs_b[e], info_b)
            np.testing.assert_array_equal(obs, step_obs)
            assert (reward, terminated, truncated) == (reward_b[e], terminated_b[e], truncated_b[e])
            _assert_info_equal(info, {key: step_info[key][e] for key in INFO_KEYS})
            if ended:  # the batch restarted the env in the same step
                obs, info = single.reset()
                np.testing.assert_array_equal(obs, obs_b[e])
                _assert_info_equal(info, {key: info_b[key][e] for key in INFO_KEYS})
            ends += [terminated, truncated]
    assert ends.min() > 0  # both ends happened, and the episodes after them matched too


def test_vector_env_get_set_attr_and_call():
    vec = gym.make_vec("RiserVessel3D-v1", num_envs=2)
    assert vec.get_attr("render_mode") == (None, None)
    assert vec.call("render") == (None, None)
    vec.set_attr("render_mode", ["rgb_array", "rgb_array"])
    assert vec.render_mode == "rgb_array"
    with pytest.raises(ValueError, match="whole batch"):
        vec.set_attr("render_mode", [None, "rgb_array"])
    with pytest.raises(ValueError, match="autoreset_mode must be"):
        gym.make_vec("RiserVessel3D-v1", num_envs=2, autoreset_mode="sometimes")


def test_vector_env_partial_reset_matches_sync_vector_env():
    native = gym.make_vec("RiserVessel3DRandom-v1", num_envs=3)
    sync = gym.make_vec("RiserVessel3DRandom-v1", num_envs=3, vectorization_mode="sync")
    obs, _ = native.reset(seed=0)
    np.testing.assert_array_equal(obs, sync.reset(seed=0)[0])
    for actions in _actions(0, 3, (3, 3)):
        moved, *_ = native.step(actions)
        sync.step(actions)
    mask = np.array([False, True, False])
    again, info = native.reset(seed=0, options={"reset_mask": mask})
    again_sync, info_sync = sync.reset(seed=0, options={"reset_mask": mask.copy()})
    np.testing.assert_array_equal(again, again_sync)
    np.testing.assert_array_equal(again[1], obs[1])  # env 1 restarted with seed 0 + 1
    np.testing.assert_array_equal(again[[0, 2]], moved[[0, 2]])  # the others keep their observation
    np.testing.assert_array_equal(info["_time"], info_sync["_time"])
    assert native.task.elapsed_steps.tolist() == [3, 0, 3]
    for actions in _actions(1, 3, (3, 3)):
        for a, b in zip(native.step(actions)[:4], sync.step(actions)[:4], strict=True):
            np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_sb3_adapter_matches_dummy_vec_env(env_id):
    from stable_baselines3.common.vec_env import DummyVecEnv

    from riser_gym.envs.sb3 import make_sb3_vec_env

    kwargs = dict(max_episode_steps=4, displacement_limit=9.0 if env_id == "RiserVessel3DRandom-v1" else 50.0)
    adapter = make_sb3_vec_env(env_id, num_envs=3, **kwargs)
    dummy = DummyVecEnv([lambda: gym.make(env_id, **kwargs) for _ in range(3)])
    adapter.seed(21)
    dummy.seed(21)
    np.testing.assert_array_equal(adapter.reset(), dummy.reset())
    dones = 0
    for actions in _actions(6, 14, (3, 3)):
        obs_a, rew_a, done_a, infos_a = adapter.step(actions)
        obs_d, rew_d, done_d, infos_d = dummy.step(actions)
        np.testing.assert_array_equal(obs_a, obs_d)
        np.testing.assert_array_equal(rew_a, rew_d)
        np.testing.assert_array_equal(done_a, done_d)
        for info_a, info_d in zip(infos_a, infos_d, strict=True):
            assert info_a.keys() == info_d.keys()
            assert info_a["TimeLimit.truncated"] == info_d["TimeLimit.truncated"]
            if "terminal_observation" in info_d:
                np.testing.assert_array_equal(info_a["terminal_observation"], info_d["terminal_observation"])
            _assert_info_equal(info_a, info_d)
        dones += done_a.sum()
    assert dones > 0


@pytest.mark.parametrize("keys", [(), ("termination_code",), ("rate_cost", "force")], ids=repr)
def test_sb3_adapters_info_keys_choose_the_per_env_entries_and_the_batch_keeps_every_one(keys):
    """``info_keys`` (how training builds its env) leaves the steps alone and only thins the
    per-env dicts: the kept entries equal the full adapter's, and every entry of every env is in
    ``batch_info`` (an env reset within the step: its ended episode's row)."""
    from riser_gym.envs.sb3 import make_sb3_vec_env

    kwargs = dict(max_episode_steps=4, displacement_limit=9.0)
    full = make_sb3_vec_env("RiserVessel3DRandom-v1", num_envs=3, **kwargs)
    lean = make_sb3_vec_env("RiserVessel3DRandom-v1", num_envs=3, info_keys=keys, **kwargs)
    full.seed(5)
    lean.seed(5)
    np.testing.assert_array_equal(full.reset(), lean.reset())
    for info_f, info_l in zip(full.reset_infos, lean.reset_infos, strict=True):
        assert set(info_l) == set(keys)
        _assert_info_equal(info_f, info_l, keys)
    dones = 0
    for actions in _actions(7, 10, (3, 3)):
        obs_f, rew_f, done_f, infos_f = full.step(actions)
        obs_l, rew_l, done_l, infos_l = lean.step(actions)
        for a, b in [(obs_f, obs_l), (rew_f, rew_l), (done_f, done_l)]:
            np.testing.assert_array_equal(a, b)
        for e, (info_f, info_l) in enumerate(zip(infos_f, infos_l, strict=True)):
            assert set(info_l) == {*keys, "TimeLimit.truncated"} | ({"terminal_observation"} if done_f[e] else set())
            _assert_info_equal(info_f, info_l, (*keys, "TimeLimit.truncated"))
            if done_f[e]:
                np.testing.assert_array_equal(info_f["terminal_observation"], info_l["terminal_observation"])
            for key in INFO_KEYS:
                np.testing.assert_array_equal(lean.batch_info[key][e], info_f[key], err_msg=key)
        dones += done_f.sum()
    assert dones > 0


@pytest.mark.parametrize(
    ("keys", "match"), [("force", "sequence of names"), (["force", "speed"], "unknown \\['speed'\\]")]
)
def test_sb3_adapter_refuses_unknown_info_keys(keys, match):
    from riser_gym.envs.sb3 import make_sb3_vec_env

    with pytest.raises(ValueError, match=f"info_keys must .*{match}"):
        make_sb3_vec_env("RiserVessel3D-v1", info_keys=keys)


def test_the_training_env_carries_the_keys_its_wrappers_read():
    """The training stack's per-env infos: the termination reason, and the rate cost that a
    rate penalty reads; an evaluation env's carry every entry (its metrics read the arrays)."""
    from agents.engine import TRAINING_INFO_KEYS
    from agents.factory import make_vec_env

    for rate_penalty, extra in [(1.0, ()), (3.0, ("rate_cost",))]:
        venv = make_vec_env("RiserVessel3D-v1", 2, info_keys=TRAINING_INFO_KEYS, rate_penalty=rate_penalty)
        venv.reset()
        infos = venv.step(np.zeros((2, 3), dtype=np.float32))[3]
        assert set(infos[0]) == {*TRAINING_INFO_KEYS, *extra, "TimeLimit.truncated"}
    venv = make_vec_env("RiserVessel3D-v1", 2)
    venv.reset()
    assert set(venv.step(np.zeros((2, 3), dtype=np.float32))[3][0]) == {*INFO_KEYS, "TimeLimit.truncated"}


# ---------------------------------------------------------------------- task semantics
@pytest.mark.cross_backend
def test_reward_parts_sum_and_match_their_definitions():
    """The env's numba kernel against numpy's trapezoid, sums and the simulator's slope: one
    evaluation of each formula by two programs, to one evaluation's rounding (tests/limits.py)."""
    env = RiserVesselEnv(domain_randomization=True, displacement_noise=1e-3, slope_noise=1e-5)
    cfg = env.config
    env.reset(seed=2)
    previous = None
    for action in _actions(3, 10):
        _, reward, _, _, info = env.step(action)
        assert isinstance(reward, float)
        assert reward == pytest.approx(-sum(info[p] for p in PARTS), rel=EVALUATION_RTOL)
        clipped = np.clip(action.astype(float), -1, 1)
        x = env.displacement_field
        mean_square = np.trapezoid(np.sum(x**2, axis=0), env.task.sim.s) / env.task.sim.l
        assert info["mean_square_displacement"] == pytest.approx(mean_square, rel=EVALUATION_RTOL)
        assert info["displacement_cost"] == pytest.approx(cfg.displacement_weight * mean_square, rel=EVALUATION_RTOL)
        assert info["effort_cost"] == pytest.approx(cfg.effort_weight * np.sum(clipped**2), rel=EVALUATION_RTOL)
        expected_rate = 0.0 if previous is None else cfg.rate_weight * np.sum((clipped - previous) ** 2)
        assert info["rate_cost"] == pytest.approx(expected_rate, rel=EVALUATION_RTOL, abs=1e-300)
        np.testing.assert_allclose(info["force"], action_to_force(action, cfg.limits), rtol=EVALUATION_RTOL)
        assert info["max_displacement"] == np.abs(x).max()
        np.testing.assert_array_equal(info["top_displacement"], env.task.sim.top_displacement[0])
        np.testing.assert_allclose(info["top_slope"], env.task.sim.top_slope[0], rtol=EVALUATION_RTOL)
        previous = clipped
    assert info["rate_cost"] > 0 and info["effort_cost"] > 0


@pytest.mark.cross_backend
def test_observation_is_the_boundary_measurements_with_backward_difference_rates():
    """The env's kernel and the public numpy conversions are two programs: the float32
    observation to its rounding both ways (tests/limits.py)."""
    env = RiserVesselEnv()
    sim = env.task.sim
    scales = ObservationScales()
    obs, _ = env.reset(seed=0)
    np.testing.assert_array_equal(obs[6:], 0.0)  # at rest: zero rates
    before = {"displacement": sim.top_displacement[0], "slope": sim.top_slope[0]}
    obs, *_ = env.step(np.array([0.5, -0.5, 0.2], dtype=np.float32))
    now = {"displacement": sim.top_displacement[0], "slope": sim.top_slope[0]}
    measured = {
        **now,
        "velocity": (now["displacement"] - before["displacement"]) / 0.1,
        "slope_rate": (now["slope"] - before["slope"]) / 0.1,
    }
    assert_observations_agree(measurements_to_observation(measured, scales), obs)
    back = observation_to_measurements(obs, scales)
    for name, value in measured.items():
        assert_observations_agree(value, back[name])  # the float32 rounding, scaled back
    # not the simulator's exact velocity: a backward difference over 0.1 s differs from it
    assert not np.allclose(back["velocity"], sim.top_velocity[0], rtol=1e-3)


@pytest.mark.cross_backend
def test_initial_velocity_gives_exact_initial_rates():
    env = RiserVesselEnv()
    s = env.task.sim.s
    velocity = np.tile(0.5 * s / s[-1], (3, 1))
    obs, _ = env.reset(options={"velocity": velocity})
    assert_observations_agree(np.full(3, 0.5 / 2.0), obs[6:9])  # float32 observations
    assert_observations_agree(env.task.sim.top_slope_rate[0] / 0.002, obs[9:])


@pytest.mark.parametrize("window", [1, 4, 10])
def test_the_observation_window_is_the_mean_of_the_last_periods_signals(window):
    """observation_window = m: each signal is the mean over the last m periods of what a default
    env shows (same seed, same noise): of the samples (the episode's first included), and of the
    one-period rates, which is (s_t - s_{t-m}) / (m dt); fewer before m periods have passed. The
    rewards and terminations are unchanged."""
    kwargs = {"max_episode_steps": 60, "displacement_limit": 9.0}  # random episodes that end early too
    plain = gym.make_vec("RiserVessel3DRandom-v1", num_envs=3, **kwargs)
    averaged = gym.make_vec("RiserVessel3DRandom-v1", num_envs=3, observation_window=window, **kwargs)
    obs_p, _ = plain.reset(seed=3)
    obs_a, _ = averaged.reset(seed=3)
    np.testing.assert_array_equal(obs_a, obs_p)  # the first observation: one sample, no rates
    samples = [[o[:6].astype(float)] for o in obs_p]  # the plain env's signals since each episode's start
    rates = [[] for _ in range(3)]
    restart = np.zeros(3, dtype=bool)  # this step is the autoreset's (NEXT_STEP): a reset observation
    ended = 0
    for actions in _actions(9, 130, (3, 3)):
        obs_p, reward_p, term_p, trunc_p, _ = plain.step(actions)
        obs_a, reward_a, term_a, trunc_a, _ = averaged.step(actions)
        np.testing.assert_array_equal(reward_a, reward_p)
        np.testing.assert_array_equal(term_a, term_p)
        for e in range(3):
            if restart[e]:
                np.testing.assert_array_equal(obs_a[e], obs_p[e])
                samples[e], rates[e] = [obs_p[e, :6].astype(float)], []
                continue
            samples[e].append(obs_p[e, :6].astype(float))
            rates[e].append(obs_p[e, 6:].astype(float))
            expected = np.concatenate([np.mean(samples[e][-window:], axis=0), np.mean(rates[e][-window:], axis=0)])
            np.testing.assert_allclose(obs_a[e], expected, rtol=2e-5, atol=2e-5)
        restart = term_p | trunc_p
        ended += restart.sum()
    assert ended > 3


def test_sensor_noise_is_seeded_and_off_in_the_nominal_task():
    nominal = RiserVesselEnv()
    clean = RiserVesselEnv(displacement_noise=0.0, slope_noise=0.0)
    noisy = RiserVesselEnv(displacement_noise=1e-3, slope_noise=1e-5)
    obs_clean, _ = clean.reset(seed=0)
    np.testing.assert_array_equal(nominal.reset(seed=5)[0], obs_clean)
    obs_noisy, _ = noisy.reset(seed=0)
    physical = observation_to_measurements(obs_noisy - obs_clean, ObservationScales())
    assert 0 < np.abs(physical["displacement"]).max() < 6e-3  # 1 mm standard deviation
    assert 0 < np.abs(physical["slope"]).max() < 6e-5  # 1e-5 standard deviation
    again = RiserVesselEnv(displacement_noise=1e-3, slope_noise=1e-5)
    np.testing.assert_array_equal(again.reset(seed=0)[0], obs_noisy)
    # the rates difference the noisy samples: noise on the velocities, about sqrt(2) 1 mm / 0.1 s
    errors = []
    for _ in range(200):
        obs_a, *_ = noisy.step(np.zeros(3, dtype=np.float32))
        obs_b, *_ = clean.step(np.zeros(3, dtype=np.float32))
        errors.append(observation_to_measurements(obs_a - obs_b, ObservationScales())["velocity"])
    assert np.std(errors) == pytest.approx(np.sqrt(2) * 1e-3 / 0.1, rel=0.15)


def test_domain_randomization_draws_inside_the_ranges():
    ranges = DomainRandomization()
    nominal = RiserParams()
    for name in ("mass_scale", "tension_scale", "axial_stiffness_scale", "bending_stiffness_scale"):
        low, high = getattr(ranges, name)
        assert low < 1.0 < high  # the nominal plant is inside
    env = RiserVesselEnv(domain_randomization=True)
    masses = []
    for seed in range(6):
        env.reset(seed=seed)
        params = env.task.sim.params[0]
        masses.append(params.M)
        assert 0.8 * nominal.M <= params.M <= 1.2 * nominal.M
        assert 0.8 * nominal.T <= params.T <= 1.2 * nominal.T
        assert 0.5 * nominal.c <= params.c <= 2.0 * nominal.c
        load = env.task.sim.distributed_loads[0]
        assert 0.0 <= load.surface_speed <= 1.5 and -np.pi <= load.heading < np.pi
        x = env.displacement_field
        assert np.all(x[:, 0] == 0) and np.abs(x[:, -1]).max() <= 10.0 + 1e-9
    assert len(set(masses)) == 6


def test_time_limit_truncates_and_nothing_terminates_on_the_nominal_task():
    env = gym.make("RiserVessel3D-v1")
    env.reset(seed=0)
    action = np.zeros(3, dtype=np.float32)
    for step in range(1, 1001):
        _, _, terminated, truncated, info = env.step(action)
        assert terminated is False and info["termination_code"] == 0
        assert truncated is (step == 1000)
    assert info["time"] == pytest.approx(100.0)


def test_displacement_limit_terminates_with_a_reason():
    env = RiserVesselEnv(displacement_limit=9.99)
    env.reset(seed=0)
    _, _, terminated, truncated, info = env.step(np.zeros(3, dtype=np.float32))
    assert terminated is True and truncated is False
    assert TERMINATION_REASONS[info["termination_code"]] == "displacement_limit"
    assert info["termination_code"] == TERMINATION_CODES["displacement_limit"] == 1


def test_non_finite_state_terminates_with_a_finite_observation():
    env = RiserVesselEnv()
    env.reset(seed=0)
    env.task.sim._x[0, 0, 50] = np.inf  # as if the integration had blown up
    obs, reward, terminated, _, info = env.step(np.zeros(3, dtype=np.float32))
    assert terminated is True and TERMINATION_REASONS[info["termination_code"]] == "non_finite_state"
    assert info["termination_code"] == 2
    assert env.observation_space.contains(obs) and np.isfinite(reward)
    limit_cost = env.config.displacement_weight * 50.0**2
    assert info["displacement_cost"] == pytest.approx(limit_cost)
    assert info["termination_cost"] == pytest.approx(limit_cost * 999)
    assert reward == pytest.approx(-sum(info[p] for p in PARTS), rel=1e-12)


def _crash_score(push, env_id="RiserVessel3D-v1"):
    """Total cost and length of one episode under the open-loop force ``push(t)``."""
    env = gym.make(env_id)
    env.reset(seed=0)
    total, infos = 0.0, []
    for k in range(1000):
        _, reward, terminated, truncated, info = env.step(np.asarray(push(0.1 * k), dtype=np.float32))
        total -= reward
        infos.append(info)
        if terminated or truncated:
            break
    return total, k + 1, infos


def test_crashing_never_pays_and_crashing_sooner_costs_more():
    zero, zero_steps, _ = _crash_score(lambda t: np.zeros(3))
    fast, fast_steps, fast_infos = _crash_score(lambda t: np.ones(3))  # full thrust: the limit in ~14 s
    # bang-bang at 30% thrust in resonance with the vessel's swing (0.1753 rad/s): the limit in ~70 s
    slow, slow_steps, slow_infos = _crash_score(lambda t: [0.3 * np.sign(np.sin(0.1753 * t)), 0, 0])
    assert zero_steps == 1000
    assert fast_steps < slow_steps < 1000
    for steps, infos in ((fast_steps, fast_infos), (slow_steps, slow_infos)):
        last = infos[-1]
        assert last["termination_code"] == TERMINATION_CODES["displacement_limit"]
        assert last["max_displacement"] > 50.0
        assert all(info["termination_cost"] == 0.0 for info in infos[:-1])
        assert last["displacement_cost"] == pytest.approx(25.0)
        assert last["termination_cost"] == pytest.approx(25.0 * (1000 - steps))
    assert zero < slow < fast
    assert slow >= 25.0 * (1001 - slow_steps) and fast >= 25.0 * (1001 - fast_steps)


def test_a_crash_is_charged_to_horizon_steps_alike_in_every_front_end():
    limit = 2.0  # the nominal initial shape (10 m at the top) is beyond it at once
    cost = 0.01 * limit**2
    for horizon, kwargs in ((1000, {}), (300, {"horizon_steps": 300})):
        vec = RiserVesselVectorEnv(num_envs=2, max_episode_steps=300, displacement_limit=limit, **kwargs)
        vec.reset(seed=0)
        _, reward, terminated, _, info = vec.step(np.zeros((2, 3), dtype=np.float32))
        assert terminated.all()
        np.testing.assert_allclose(info["termination_cost"], cost * (horizon - 1))
        np.testing.assert_allclose(reward, -cost * horizon)
        env = gym.make("RiserVessel3D-v1", max_episode_steps=300, displacement_limit=limit, **kwargs)
        env.reset(seed=0)
        _, single_reward, terminated, _, info = env.step(np.zeros(3, dtype=np.float32))
        assert terminated and single_reward == reward[0]
    with pytest.raises(ValueError, match="horizon_steps"):
        RiserVesselEnv(horizon_steps=0)


def test_a_blow_up_within_one_period_costs_no_more_than_the_limit():
    # 1e12 N on the vessel for 0.1 s throws it kilometres: the step's cost is the limit's, not 1e100
    env = RiserVesselEnv(force_limits=(1e12, 1e12, 1e12))
    env.reset(seed=0)
    _, reward, terminated, _, info = env.step(np.ones(3, dtype=np.float32))
    assert terminated and np.isfinite(reward)
    assert info["displacement_cost"] == pytest.approx(25.0)
    assert reward == pytest.approx(-(25.0 * 1000 + info["effort_cost"]))


def test_render_draws_the_riser():
    env = RiserVesselEnv(render_mode="rgb_array")
    env.reset(seed=0)
    first = env.render()
    for _ in range(20):
        env.step(np.array([1.0, -1.0, 0.0], dtype=np.float32))
    later = env.render()
    assert first.shape == later.shape and first.shape[2] == 3 and first.dtype == np.uint8
    assert not np.array_equal(first, later)
    env.close()


# ---------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"control_dt": -0.1}, "control_dt"),
        ({"control_dt": 0.015}, "control_dt"),
        ({"n_elements": 2}, "n_elements"),
        ({"n_elements": 50.5}, "n_elements"),
        ({"displacement_noise": -1e-3}, "displacement_noise"),
        ({"slope_noise": float("nan")}, "slope_noise"),
        ({"observation_window": 0}, r"observation_window must be an integer in \[1, 10000\]"),
        ({"observation_window": 2.5}, r"observation_window must be an integer in \[1, 10000\]"),
        ({"vessel_disturbance": "storm"}, "vessel_disturbance"),
        ({"distributed_load": 3}, "distributed_load"),
        ({"displacement_weight": -1.0}, "displacement_weight"),
        ({"rate_weight": "high"}, "rate_weight"),
        ({"displacement_limit": 0.0}, "displacement_limit"),
        ({"force_limits": (1e7, 1e7)}, "force_limits"),
        ({"force_limits": (1e7, -1.0, 2e6)}, "force_limits"),
        ({"domain_randomization": "yes"}, "domain_randomization"),
        ({"render_mode": "human"}, "render_mode"),
    ],
)
def test_bad_kwargs_raise_naming_the_parameter(kwargs, name):
    with pytest.raises(ValueError, match=name):
        RiserVesselEnv(**kwargs)


def test_bad_vector_kwargs_raise():
    with pytest.raises(ValueError, match="num_envs"):
        RiserVesselVectorEnv(num_envs=0)
    with pytest.raises(ValueError, match="max_episode_steps"):
        RiserVesselVectorEnv(num_envs=2, max_episode_steps=0)
    with pytest.raises(TypeError, match="not_a_kwarg"):
        RiserVesselEnv(not_a_kwarg=1)


@pytest.mark.parametrize(
    "action",
    [
        np.array([np.nan, 0.0, 0.0], dtype=np.float32),
        np.array([0.0, np.inf, 0.0]),
        np.zeros(2, dtype=np.float32),
        np.zeros((1, 3), dtype=np.float32),
    ],
)
def test_bad_actions_raise(action):
    env = RiserVesselEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(action)


def test_bad_vector_actions_and_options_raise():
    env = RiserVesselVectorEnv(num_envs=2)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(np.zeros((2, 2), dtype=np.float32))
    with pytest.raises(ValueError, match="action"):
        env.step(np.array([[0, 0, 0], [0, np.nan, 0]], dtype=np.float32))
    with pytest.raises(ValueError, match="reset options"):
        env.reset(options={"params": {}})
    with pytest.raises(ValueError, match="displacement"):
        env.reset(options={"displacement": -np.ones((3, 101))})  # not pinned at the seabed


def test_out_of_range_actions_are_clipped():
    env = RiserVesselEnv()
    env.reset(seed=0)
    *_, info = env.step(np.array([3.0, -2.0, 0.5], dtype=np.float32))
    np.testing.assert_array_equal(info["force"], [1e7, -1e7, 0.5 * 2e6])
    assert env.config.limits == ForceLimits()


def test_vector_env_renders_every_env():
    env = RiserVesselVectorEnv(num_envs=2, render_mode="rgb_array")
    env.reset(seed=0)
    frames = env.render()
    assert len(frames) == 2 and frames[0].ndim == 3
    env.close()


def test_observation_bounds_are_finite():
    env = RiserVesselEnv()
    assert np.all(np.isfinite(env.observation_space.low)) and np.all(env.observation_space.high == OBSERVATION_BOUND)


def test_a_control_period_below_one_simulator_step_is_refused():
    with pytest.raises(ValueError, match="control_dt"):
        RiserVesselEnv(control_dt=1e-12)


def test_randomization_and_scales_as_json_dicts_or_a_clear_error():
    env = gym.make("RiserVessel3DRandom-v1", randomization={"mass_scale": [0.9, 1.1]}, scales={"displacement": 5.0})
    config = env.unwrapped.config
    assert config.randomization.mass_scale == (0.9, 1.1) and config.scales.displacement == 5.0
    with pytest.raises(ValueError, match=r"randomization has no fields \['mass'\]"):
        RiserVesselEnv(randomization={"mass": [0.9, 1.1]})
    with pytest.raises(ValueError, match="scales must be ObservationScales"):
        RiserVesselEnv(scales=3)


def test_a_refused_reset_changes_neither_the_plant_nor_the_random_stream():
    env = gym.make("RiserVessel3DRandom-v1")
    env.reset(seed=5)
    task = env.unwrapped.task
    before = (task.sim.params[0], env.unwrapped.np_random.bit_generator.state)
    with pytest.raises(ValueError, match="displacement"):
        env.reset(options={"displacement": np.zeros((3, 7))})
    assert (task.sim.params[0], env.unwrapped.np_random.bit_generator.state) == before
    reference = gym.make("RiserVessel3DRandom-v1")
    reference.reset(seed=5)
    np.testing.assert_array_equal(env.reset()[0], reference.reset()[0])  # the stream carries on as if untouched
