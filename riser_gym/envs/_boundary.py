"""The task's per-step sensor and cost arithmetic, fused in one numba loop over the batch.

Thirty-odd small numpy operations per step would cost more than the physics of one riser
(about 10 us per 0.1 s); this loop does them in one call, and a step's loop runs each env on the
thread that has just advanced it (reading a field from another core's cache costs about as
much as the arithmetic). Each env's row is computed alone
and in a fixed order, so a batch gives bit-for-bit the numbers of single envs.
:mod:`riser_gym.envs.task` documents the quantities; the tests recompute them with numpy.
"""

from __future__ import annotations

import math

import numba


@numba.njit(cache=True, inline="always")
def _scaled(value, inverse_scale, bound):
    scaled = value * inverse_scale
    if scaled != scaled:  # NaN (a non-finite state): 0, inside the space
        return 0.0
    return min(max(scaled, -bound), bound)


@numba.njit(cache=True)
def command(action, limits, clipped, force):
    """``clipped = clip(action, -1, 1)`` and ``force = clipped * limits`` (per axis) of an
    ``(n, 3)`` action; ``False`` (the outputs unfinished) where an entry is not finite."""
    for e in range(action.shape[0]):
        for axis in range(3):
            value = action[e, axis]
            if not math.isfinite(value):
                return False
            value = min(max(value, -1.0), 1.0)
            clipped[e, axis] = value
            force[e, axis] = value * limits[axis]
    return True


@numba.njit(cache=True, inline="always")
def _sense(e, k, exact, noise, valid, previous_sample, inverse_control_dt, inverse_scales, bound, observation):
    """Signal ``k`` of env ``e`` (of :func:`observe_and_score`): its sample, rate and observation."""
    sample = exact + noise[e, k]
    if not valid[e, k]:
        sample = previous_sample[e, k]
    rate = (sample - previous_sample[e, k]) * inverse_control_dt
    previous_sample[e, k] = sample
    observation[e, k] = _scaled(sample, inverse_scales[k], bound)
    observation[e, 6 + k] = _scaled(rate, inverse_scales[6 + k], bound)


@numba.njit(cache=True)
def _observe_and_score_env(
    e,
    x,
    noise,
    valid,
    previous_sample,
    inverse_control_dt,
    inverse_2h,
    inverse_scales,
    bound,
    node_weights,
    chord,
    reference,
    action,
    previous_action,
    has_previous_action,
    weights,
    observation,
    costs,
    max_abs,
    top,
):
    """:func:`observe_and_score` of env ``e``."""
    m = x.shape[2]
    for axis in range(3):
        end = x[e, axis, m - 1]
        slope = (3.0 * end - 4.0 * x[e, axis, m - 2] + x[e, axis, m - 3]) * inverse_2h
        top[e, axis] = end
        top[e, 3 + axis] = slope
        _sense(e, axis, end, noise, valid, previous_sample, inverse_control_dt, inverse_scales, bound, observation)
        _sense(
            e, 3 + axis, slope, noise, valid, previous_sample, inverse_control_dt, inverse_scales, bound, observation
        )
    # The running sum keeps its order (its rounding); the largest |x| is the same in any order
    # (a finite state has no NaN; a non-finite one's is replaced by end_period), so each node's
    # three directions are compared off the running chain.
    # The charged displacement is x less the chord's share of the top, x(l) chord, less the
    # reference shape; a task charging from rest has chord = reference = 0, and x - 0 * x - 0 is
    # x to the bit (a non-finite x is replaced by end_period).
    mean_square = 0.0
    largest = 0.0
    top_p, top_q, top_r = x[e, 0, m - 1], x[e, 1, m - 1], x[e, 2, m - 1]
    for j in range(m):
        p, q, r = x[e, 0, j], x[e, 1, j], x[e, 2, j]
        dp = p - top_p * chord[j] - reference[e, 0, j]
        dq = q - top_q * chord[j] - reference[e, 1, j]
        dr = r - top_r * chord[j] - reference[e, 2, j]
        mean_square += node_weights[j] * (dp**2 + dq**2 + dr**2)
        largest = max(largest, max(abs(p), max(abs(q), abs(r))))
    effort = 0.0
    change = 0.0
    for axis in range(3):
        effort += action[e, axis] ** 2
        if has_previous_action[e]:
            change += (action[e, axis] - previous_action[e, axis]) ** 2
        previous_action[e, axis] = action[e, axis]
    has_previous_action[e] = True
    costs[e, 0] = weights[0] * mean_square
    costs[e, 1] = weights[1] * effort
    costs[e, 2] = weights[2] * change
    costs[e, 3] = mean_square
    max_abs[e] = largest


@numba.njit(cache=True)
def observe_and_score(
    x,
    active,
    noise,
    valid,
    previous_sample,
    inverse_control_dt,
    inverse_2h,
    inverse_scales,
    bound,
    node_weights,
    chord,
    reference,
    action,
    previous_action,
    has_previous_action,
    weights,
    observation,
    costs,
    max_abs,
    top,
):
    """For every ``active`` env ``e``, from its field ``x[e]`` ``(3, N + 1)``:

    * sample ``= (top displacement, top slope) + noise[e]``, or ``previous_sample[e]`` where
      not ``valid[e]`` (a dropped sensor holds its last sample); rates ``= (sample -
      previous_sample[e]) * inverse_control_dt``; ``previous_sample[e] = sample``;
    * ``observation[e] = clip((sample, rates) * inverse_scales, -bound, bound)`` (float32,
      NaN to 0);
    * ``costs[e] = (w_x * mean_square, w_u |a|^2, w_du |a - a_prev|^2, mean_square)`` with
      ``weights = (w_x, w_u, w_du)``, ``mean_square`` that of ``x - x(l) chord - reference[e]``
      (``chord`` ``(N + 1,)`` and ``reference`` ``(n, 3, N + 1)`` zero: of ``x``), no rate term
      where ``has_previous_action[e]`` is false;
      then ``previous_action[e] = a`` and ``has_previous_action[e] = True``;
    * ``max_abs[e]``: the largest ``|x|`` over nodes and directions; ``top[e]``: the exact
      (noise-free) top displacement and slope.
    """
    for e in range(x.shape[0]):
        if active[e]:
            _observe_and_score_env(
                e,
                x,
                noise,
                valid,
                previous_sample,
                inverse_control_dt,
                inverse_2h,
                inverse_scales,
                bound,
                node_weights,
                chord,
                reference,
                action,
                previous_action,
                has_previous_action,
                weights,
                observation,
                costs,
                max_abs,
                top,
            )


@numba.njit(cache=True)
def _end_period_env(
    e,
    finite,
    elapsed_steps,
    simulator_steps,
    dt,
    displacement_limit,
    limit_cost,
    horizon,
    max_episode_steps,
    limit_code,
    non_finite_code,
    costs,
    max_abs,
    top,
    reward,
    terminated,
    truncated,
    termination_code,
    parts,
):
    """The episode end and the bill of env ``e``'s control period (:func:`end_period`)."""
    steps = elapsed_steps[e] + 1
    elapsed_steps[e] = steps
    displacement_cost, mean_square = costs[e, 0], costs[e, 3]
    termination_cost = 0.0
    code = 0
    largest = max_abs[e]
    if not finite[e]:
        code = non_finite_code
        mean_square = displacement_limit * displacement_limit
        largest = displacement_limit
        top[e, :] = 0.0
    elif max_abs[e] > displacement_limit:
        code = limit_code
    if code != 0:
        displacement_cost = limit_cost
        termination_cost = limit_cost * max(horizon - steps, 0)
    termination_code[e] = code
    terminated[e] = code != 0
    truncated[e] = max_episode_steps > 0 and steps >= max_episode_steps
    parts[0, e] = displacement_cost
    parts[1, e] = costs[e, 1]
    parts[2, e] = costs[e, 2]
    parts[3, e] = termination_cost
    parts[4, e] = mean_square
    parts[5, e] = largest
    parts[6, e] = simulator_steps[e] * dt
    reward[e] = -(displacement_cost + costs[e, 1] + costs[e, 2] + termination_cost)


def _end_period_batch(
    x,
    active,
    noise,
    valid,
    previous_sample,
    inverse_control_dt,
    inverse_2h,
    inverse_scales,
    bound,
    node_weights,
    chord,
    reference,
    action,
    previous_action,
    has_previous_action,
    weights,
    observation,
    costs,
    max_abs,
    top,
    finite,
    elapsed_steps,
    simulator_steps,
    dt,
    displacement_limit,
    limit_cost,
    horizon,
    max_episode_steps,
    limit_code,
    non_finite_code,
    reward,
    terminated,
    truncated,
    termination_code,
    parts,
):
    """A control period's end for every env ``e``: :func:`observe_and_score` where ``active[e]``
    (its first twenty arguments), then the episode end and the bill (the rest):

    * ``elapsed_steps[e] += 1``; ``truncated[e]``: ``elapsed_steps[e] >= max_episode_steps``
      (never where ``max_episode_steps`` is 0);
    * ``terminated[e]``: the state is not ``finite[e]`` (``termination_code`` ``non_finite_code``)
      or a node is beyond ``displacement_limit`` (``limit_code``; else the code is 0). Such a
      step's displacement cost is ``limit_cost`` (capped: a blow-up within one period costs no
      more than reaching the limit), its termination cost ``limit_cost * max(horizon -
      elapsed_steps[e], 0)`` (the limit's cost for every step left to the time limit). A
      non-finite state is gone, so that every info value stays a finite number (whatever a client
      sums or batches), its mean square is reported as ``displacement_limit**2``, its largest
      displacement as the limit and its exact top displacement and slope ``top[e]`` as 0;
    * ``parts[:, e] = (displacement, effort, rate, termination cost, mean square, max_abs,
      time)``, the time ``simulator_steps[e] * dt`` [s], and ``reward[e] = -(displacement +
      effort + rate + termination cost)``, added in that order.

    The batch loop is a ``prange`` like the simulator's: :data:`end_period_parallel` runs each
    env on the thread that has just advanced it, whose cache holds its field.
    """
    for e in numba.prange(x.shape[0]):
        if active[e]:
            _observe_and_score_env(
                e,
                x,
                noise,
                valid,
                previous_sample,
                inverse_control_dt,
                inverse_2h,
                inverse_scales,
                bound,
                node_weights,
                chord,
                reference,
                action,
                previous_action,
                has_previous_action,
                weights,
                observation,
                costs,
                max_abs,
                top,
            )
        _end_period_env(
            e,
            finite,
            elapsed_steps,
            simulator_steps,
            dt,
            displacement_limit,
            limit_cost,
            horizon,
            max_episode_steps,
            limit_code,
            non_finite_code,
            costs,
            max_abs,
            top,
            reward,
            terminated,
            truncated,
            termination_code,
            parts,
        )


#: :func:`_end_period_batch` compiled serially (cached on disk) and multi-threaded, for the
#: batches that the simulator advances on its threads (compiled on first use in each process, as
#: the simulator's: numba's cache would file both compilations of the one function under one key).
end_period = numba.njit(cache=True)(_end_period_batch)
end_period_parallel = numba.njit(cache=False, parallel=True)(_end_period_batch)
