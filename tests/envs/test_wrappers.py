"""The agent-side transforms (riser_gym.wrappers' cores): the Gymnasium wrapper, the SB3 VecEnv
wrapper and the policy form of each against each other."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import riser_gym  # noqa: F401  (registers the ids)
from riser_gym.envs.task import COST_KEYS
from riser_gym.wrappers import ActionRepeat

ENV = "RiserVessel3DRandom-v1"


@pytest.mark.parametrize("ramp", [False, True], ids=["hold", "ramp"])
@pytest.mark.parametrize("crash", [False, True], ids=["time-limit", "crash"])
def test_action_repeat_equals_the_sb3_adapters_step_for_step(crash, ramp):
    """Same seed, same actions: the same observations, summed rewards and cost parts, and the
    episode ends at the same agent step (a crash within a repeat stops it there); held or ramped."""
    from riser_gym.envs.sb3 import make_sb3_vec_env

    k, seed = 4, 7
    kwargs = {"max_episode_steps": 90, **({"displacement_limit": 10.6} if crash else {})}
    wrapped = ActionRepeat(gym.make(ENV, **kwargs), repeat=k, ramp=ramp)
    adapter = make_sb3_vec_env(ENV, num_envs=1, action_repeat=k, action_ramp=ramp, **kwargs)
    adapter.seed(seed)
    obs_w, _ = wrapped.reset(seed=seed)
    obs_a = adapter.reset()
    np.testing.assert_array_equal(obs_w, obs_a[0])
    rng = np.random.default_rng(0)
    steps = 0
    while True:
        action = np.full(3, 1.0, np.float32) if crash else rng.uniform(-0.3, 0.3, 3).astype(np.float32)
        obs_w, reward_w, terminated, truncated, info_w = wrapped.step(action)
        obs_a, reward_a, dones, infos = adapter.step(action[None])
        steps += 1
        assert bool(dones[0]) == (terminated or truncated)
        np.testing.assert_allclose(reward_w, reward_a[0], rtol=1e-6)  # the adapter's rewards are float32
        for key in COST_KEYS:
            np.testing.assert_allclose(info_w[key], infos[0][key], rtol=1e-12)
        if dones[0]:
            np.testing.assert_array_equal(obs_w, infos[0]["terminal_observation"])
            assert info_w["termination_code"] == infos[0]["termination_code"] == (1 if crash else 0)
            break
        np.testing.assert_array_equal(obs_w, obs_a[0])
    assert (steps < 90 // k) if crash else steps == -(-90 // k)  # 23 agent steps: the last holds 2 periods


def test_action_repeat_keeps_the_score_of_the_plain_task():
    """The episode's total reward under a held action is the plain 0.1 s task's."""
    plain, wrapped = gym.make(ENV), ActionRepeat(gym.make(ENV), repeat=10)
    plain.reset(seed=3)
    wrapped.reset(seed=3)
    action = np.array([0.05, -0.02, 0.0], np.float32)
    score_plain = score_wrapped = 0.0
    done = False
    while not done:
        *_, reward, terminated, truncated, _ = plain.step(action)
        score_plain += reward
        done = terminated or truncated
    done = False
    while not done:
        *_, reward, terminated, truncated, _ = wrapped.step(action)
        score_wrapped += reward
        done = terminated or truncated
    assert score_wrapped == pytest.approx(score_plain, rel=1e-12)


@pytest.mark.parametrize("repeat", [0, -1, 2.5, True])
def test_action_repeat_refuses_a_repeat_that_is_not_a_positive_integer(repeat):
    with pytest.raises(ValueError, match="repeat must be an integer >= 1"):
        ActionRepeat(gym.make(ENV), repeat=repeat)


def test_a_ramp_needs_a_repeat_and_a_boolean():
    from riser_gym.envs.sb3 import make_sb3_vec_env

    with pytest.raises(ValueError, match="ramp needs repeat > 1"):
        ActionRepeat(gym.make(ENV), repeat=1, ramp=True)
    with pytest.raises(ValueError, match="action_ramp needs action_repeat > 1"):
        make_sb3_vec_env(ENV, 1, action_repeat=1, action_ramp=True)
    with pytest.raises(ValueError, match="ramp must be True or False"):
        ActionRepeat(gym.make(ENV), repeat=4, ramp="yes")
    with pytest.raises(ValueError, match="action_ramp must be True or False"):
        make_sb3_vec_env(ENV, 1, action_repeat=4, action_ramp=1)


class _LinearModel:
    """A fixed deterministic 'agent': tanh of a seeded linear map of the observation."""

    def __init__(self) -> None:
        self.weights = np.random.default_rng(5).normal(0.0, 0.4, (12, 3))

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        return np.tanh(np.asarray(obs)[..., :12] @ self.weights).astype(np.float32), state


def test_a_ramped_agent_acts_alike_in_training_and_on_the_plain_task():
    """The adapter's action_ramp (training) and agents.factory.ActionRepeatPolicy(ramp=True) on
    the 0.1 s task (evaluation): the same applied forces, period by period (start + (a - start) i / k,
    start the previous decision, zero at an episode's start), hence the same rewards; across an
    episode end."""
    from agents.factory import ActionRepeatPolicy, make_vec_env

    k, n, kwargs = 4, 2, {"max_episode_steps": 30}
    model = _LinearModel()
    adapter = make_vec_env(ENV, n, kwargs, action_repeat=k, action_ramp=True)
    plain = make_vec_env(ENV, n, kwargs)
    policy = ActionRepeatPolicy(model, k, ramp=True)
    adapter.seed(2)
    plain.seed(2)
    obs_a, obs_p = adapter.reset(), plain.reset()
    start, starts = np.zeros((n, 3)), np.ones(n, dtype=bool)
    for _ in range(12):  # 48 periods: one episode of 30 and part of the next
        target, _ = model.predict(obs_a)
        obs_a, reward_a, dones_a, infos_a = adapter.step(target)
        total = np.zeros(n)
        for period in range(1, k + 1):
            action, _ = policy.predict(obs_p, episode_start=starts)
            np.testing.assert_allclose(action, start + (target - start) * period / k, rtol=1e-6, atol=1e-7)
            obs_p, reward_p, dones_p, infos_p = plain.step(action)
            forces = np.array([info["force"] for info in infos_p])
            np.testing.assert_allclose(forces / np.array([1e7, 1e7, 2e6]), action, rtol=1e-6)
            total += reward_p
            starts = dones_p
            if dones_p.any():
                break
        np.testing.assert_allclose(reward_a, total, rtol=1e-5)
        np.testing.assert_array_equal(dones_a, dones_p)
        start = np.where(dones_a[:, None], 0.0, target)


def test_previous_action_equals_the_sb3_stacks_step_for_step():
    """riser_gym.wrappers.PreviousAction == train.py --previous-action's PreviousActionVecEnv."""
    from agents.factory import make_vec_env
    from riser_gym.wrappers import PreviousAction

    kwargs = {"max_episode_steps": 4}
    wrapped = PreviousAction(gym.make(ENV, **kwargs))
    stack = make_vec_env(ENV, 1, kwargs, previous_action=True)
    stack.seed(5)
    obs_w, _ = wrapped.reset(seed=5)
    obs_s = stack.reset()
    assert wrapped.observation_space.shape == stack.observation_space.shape == (15,)
    np.testing.assert_array_equal(obs_w, obs_s[0])
    rng = np.random.default_rng(1)
    for step in range(1, 9):
        action = rng.uniform(-1.2, 1.2, 3).astype(np.float32)
        obs_w, reward_w, terminated, truncated, _ = wrapped.step(action)
        obs_s, reward_s, dones, infos = stack.step(action[None])
        np.testing.assert_allclose(reward_w, reward_s[0], rtol=1e-6)
        if dones[0]:
            assert truncated and step % 4 == 0
            np.testing.assert_array_equal(obs_w, infos[0]["terminal_observation"])
            obs_w, _ = wrapped.reset()
        np.testing.assert_array_equal(obs_w, obs_s[0])
    assert wrapped.observation_space.contains(obs_w)


def test_an_action_scale_is_the_task_with_its_limits_and_weights_scaled():
    """The exact identity behind the scale: an agent whose unit action is s of the limits, on the
    task, is the unscaled agent on the task with force limits s F and effort and rate weights
    w s^2 (the same forces, the same cost). Both forms (the single-env wrapper and train.py's
    stack, which keeps the agent's own action in its previous-action observation) give the same
    rewards and forces as that task, actions beyond [-1, 1] clipped first."""
    from agents.factory import make_vec_env
    from riser_gym.envs.task import TaskConfig
    from riser_gym.wrappers import ActionScale, PreviousAction

    s, seed, kwargs = 0.3, 3, {"max_episode_steps": 8}
    base = TaskConfig()
    scaled_task = {
        **kwargs,
        "force_limits": [s * f for f in base.force_limits],
        "effort_weight": base.effort_weight * s**2,
        "rate_weight": base.rate_weight * s**2,
    }
    reference = gym.make(ENV, **scaled_task)
    wrapped = PreviousAction(ActionScale(gym.make(ENV, **kwargs), scale=s))
    stack = make_vec_env(ENV, 1, kwargs, action_scale=s, previous_action=True)
    stack.seed(seed)
    obs_r, _ = reference.reset(seed=seed)
    obs_w, _ = wrapped.reset(seed=seed)
    obs_s = stack.reset()
    np.testing.assert_array_equal(obs_w, obs_s[0])
    rng = np.random.default_rng(4)
    for _ in range(6):
        action = rng.uniform(-1.5, 1.5, 3).astype(np.float32)
        clipped = np.clip(action, -1.0, 1.0)
        obs_r, reward_r, *_, info_r = reference.step(clipped)
        obs_w, reward_w, *_, info_w = wrapped.step(action)
        obs_s, reward_s, _, infos = stack.step(action[None])
        np.testing.assert_allclose(info_w["force"], s * clipped * np.array(base.force_limits), rtol=1e-6)
        for info in (info_w, infos[0]):
            np.testing.assert_allclose(info["force"], info_r["force"], rtol=1e-12)
        np.testing.assert_allclose(reward_w, reward_r, rtol=1e-12)
        np.testing.assert_allclose(reward_s[0], reward_r, rtol=1e-6)  # the stack's rewards are float32
        np.testing.assert_array_equal(obs_w[:12], obs_r)
        np.testing.assert_array_equal(obs_w[12:], clipped)  # the agent's own action, not the force
        np.testing.assert_array_equal(obs_w, obs_s[0])


@pytest.mark.parametrize("scale", [0, 0.0, -0.5, 1.5, float("nan"), True, "0.5"])
def test_an_action_scale_outside_0_1_is_refused_by_name(scale):
    from agents.factory import make_vec_env
    from riser_gym.wrappers import ActionScale

    with pytest.raises(ValueError, match=r"action_scale must be .*\(0, 1\]"):
        ActionScale(gym.make(ENV), scale=scale)
    with pytest.raises(ValueError, match=r"action_scale must be .*\(0, 1\]"):
        make_vec_env(ENV, 1, action_scale=scale)


def test_a_residual_agent_takes_no_action_scale():
    from agents.factory import make_vec_env

    with pytest.raises(ValueError, match="action_scale must be 1 for a residual agent"):
        make_vec_env(ENV, 1, residual=True, action_scale=0.5)


def test_a_nan_action_is_still_refused_through_the_scale():
    from agents.factory import make_vec_env
    from riser_gym.wrappers import ActionScale

    wrapped = ActionScale(gym.make(ENV), scale=0.5)
    wrapped.reset(seed=0)
    with pytest.raises(ValueError, match="action must be finite"):
        wrapped.step(np.array([np.nan, 0.0, 0.0], np.float32))
    stack = make_vec_env(ENV, 1, action_scale=0.5)
    stack.reset()
    with pytest.raises(ValueError, match="action must be finite"):
        stack.step(np.array([[np.nan, 0.0, 0.0]], np.float32))


class _CountingRecurrentModel:
    """A 'recurrent model' whose memory counts its decisions per env (RecurrentPPO's layout:
    ``(h, c)``, each ``(layers, envs, size)``) and whose action is that count / 100."""

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        n = len(obs)
        h = np.zeros((1, n, 1)) if state is None else state[0].copy()
        h[0, np.asarray(episode_start, dtype=bool)] = 0.0
        h += 1.0
        return np.repeat(h[0] / 100.0, 3, axis=1).astype(np.float32), (h, h.copy())


def test_action_repeat_policy_advances_a_recurrent_memory_at_decisions_only():
    """With the batch out of step (one env's episode restarts between the others' decisions), the
    others' memory must not advance at that env's decision: a recurrent agent's memory steps once
    per decision, as in training."""
    from agents.factory import ActionRepeatPolicy

    policy, state = ActionRepeatPolicy(_CountingRecurrentModel(), 4), None
    obs = np.zeros((2, 12), np.float32)
    # decisions every 4 periods; env 0 restarts at period 6 (its count starts again, its next
    # decision is at 10), env 1 decides at 0, 4, 8 only
    expected = {0: [1, 1, 1, 1, 2, 2, 1, 1, 1, 1, 2, 2], 1: [1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3]}
    for period in range(12):
        starts = np.array([period in (0, 6), period == 0])
        action, state = policy.predict(obs, state, starts)
        np.testing.assert_allclose(action[:, 0], [expected[0][period] / 100, expected[1][period] / 100], rtol=1e-6)


class _RecordingModel:
    """A fixed deterministic 'agent' (tanh of a seeded linear map of all it observes) that keeps
    the observations it was shown and the actions it took."""

    def __init__(self, size: int) -> None:
        self.weights = np.random.default_rng(size).normal(0.0, 0.5, (size, 3))
        self.seen: list[np.ndarray] = []
        self.taken: list[np.ndarray] = []

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        obs = np.asarray(obs).reshape(-1, self.weights.shape[0])
        action = (1.5 * np.tanh(obs @ self.weights)).astype(np.float32)  # beyond [-1, 1] at times: clipped
        self.seen.append(obs.copy())
        self.taken.append(action.copy())
        return action, state


def _close(actual, desired, err_msg=""):
    np.testing.assert_allclose(actual, desired, rtol=1e-5, atol=1e-7, err_msg=err_msg)


#: (name, Gymnasium wrapper, VecEnv wrapper of the adapter, policy form, periods per agent step, obs size)
def _forms(name):
    from riser_gym.envs import sb3_transforms as t
    from riser_gym.envs.sb3 import make_sb3_vec_env
    from riser_gym.wrappers import ActionScale, PreviousAction

    k, s = 4, 0.3
    if name.startswith("repeat"):
        ramp = name == "repeat-ramp"
        return (
            lambda env: ActionRepeat(env, k, ramp),
            lambda **kw: make_sb3_vec_env(ENV, 1, action_repeat=k, action_ramp=ramp, **kw),
            lambda model: t.ActionRepeatPolicy(model, k, ramp),
            k,
            12,
        )
    if name == "scale":
        return (
            lambda env: ActionScale(env, s),
            lambda **kw: t.ActionScaleVecEnv(make_sb3_vec_env(ENV, 1, **kw), s),
            lambda model: t.ActionScalePolicy(model, s),
            1,
            12,
        )
    return (
        PreviousAction,
        lambda **kw: t.PreviousActionVecEnv(make_sb3_vec_env(ENV, 1, **kw)),
        t.PreviousActionPolicy,
        1,
        15,
    )


@pytest.mark.parametrize("name", ["repeat-hold", "repeat-ramp", "scale", "previous"])
def test_each_transform_acts_alike_in_its_three_forms(name):
    """One seeded episode (its last agent step cut short by the time limit under repeat): the
    Gymnasium wrapper, the VecEnv wrapper and the policy form on the plain task show the agent
    the same observations, so it takes the same actions, and the task pays the same rewards."""
    from riser_gym.envs.sb3 import make_sb3_vec_env

    gym_form, vec_form, policy_form, periods, size = _forms(name)
    kwargs, seed = {"max_episode_steps": 30}, 4
    runs = {}

    env, model = gym_form(gym.make(ENV, **kwargs)), _RecordingModel(size)
    obs, _ = env.reset(seed=seed)
    rewards, done = [], False
    while not done:
        obs, reward, terminated, truncated, _ = env.step(model.predict(obs)[0][0])
        rewards.append(reward)
        done = terminated or truncated
    runs["gymnasium"] = (model, rewards)

    venv, model = vec_form(**kwargs), _RecordingModel(size)
    venv.seed(seed)
    obs, rewards, dones = venv.reset(), [], np.zeros(1, bool)
    while not dones[0]:
        obs, reward, dones, _ = venv.step(model.predict(obs)[0])
        rewards.append(float(reward[0]))
    runs["vecenv"] = (model, rewards)

    plain, model = make_sb3_vec_env(ENV, 1, **kwargs), _RecordingModel(size)
    policy = policy_form(model)
    plain.seed(seed)
    obs, rewards, dones, start, step = plain.reset(), [], np.zeros(1, bool), np.ones(1, bool), 0
    while not dones[0]:
        action, _ = policy.predict(obs, episode_start=start)
        obs, reward, dones, _ = plain.step(action)
        if step % periods == 0:
            rewards.append(0.0)
        rewards[-1] += float(reward[0])
        start, step = dones, step + 1
    runs["policy"] = (model, rewards)

    reference, reference_rewards = runs.pop("gymnasium")
    assert len(reference.seen) == -(-30 // periods)
    for form, (model, rewards) in runs.items():
        assert len(model.seen) == len(reference.seen), form
        # a policy's actions are float32 (SB3's predict): a ramped period's force is rounded to it
        same = np.testing.assert_array_equal if (form, name) != ("policy", "repeat-ramp") else _close
        same(np.concatenate(model.seen), np.concatenate(reference.seen), err_msg=form)
        same(np.concatenate(model.taken), np.concatenate(reference.taken), err_msg=form)
        np.testing.assert_allclose(rewards, reference_rewards, rtol=1e-6, err_msg=form)  # the VecEnvs' are float32
