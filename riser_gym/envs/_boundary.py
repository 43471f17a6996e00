"""The task's per-step sensor and cost arithmetic, fused in one numba loop over the batch.

Thirty-odd small numpy operations per step would cost more than the physics of one riser
(about 10 us per 0.1 s); this loop does them in one call. Each env's row is computed alone
and in a fixed order, so a batch gives bit-for-bit the numbers of single envs.
:mod:`riser_gym.envs.task` documents the quantities; the tests recompute them with numpy.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def _scaled(value, inverse_scale, bound):
    scaled = value * inverse_scale
    if scaled != scaled:  # NaN (a non-finite state): 0, inside the space
        return 0.0
    return min(max(scaled, -bound), bound)


@numba.njit(cache=True)
def observe_and_score(
    x,
    active,
    noise,
    previous_sample,
    inverse_control_dt,
    inverse_2h,
    inverse_scales,
    bound,
    node_weights,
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

    * sample ``= (top displacement, top slope) + noise[e]``; rates ``= (sample -
      previous_sample[e]) * inverse_control_dt``; ``previous_sample[e] = sample``;
    * ``observation[e] = clip((sample, rates) * inverse_scales, -bound, bound)`` (float32,
      NaN to 0);
    * ``costs[e] = (w_x * mean_square, w_u |a|^2, w_du |a - a_prev|^2, mean_square)`` with
      ``weights = (w_x, w_u, w_du)``, no rate term where ``has_previous_action[e]`` is false;
      then ``previous_action[e] = a`` and ``has_previous_action[e] = True``;
    * ``max_abs[e]``: the largest ``|x|`` over nodes and directions; ``top[e]``: the exact
      (noise-free) top displacement and slope.
    """
    n, _, m = x.shape
    sample = np.empty(6)
    for e in range(n):
        if not active[e]:
            continue
        for axis in range(3):
            end = x[e, axis, m - 1]
            slope = (3.0 * end - 4.0 * x[e, axis, m - 2] + x[e, axis, m - 3]) * inverse_2h
            top[e, axis] = end
            top[e, 3 + axis] = slope
            sample[axis] = end + noise[e, axis]
            sample[3 + axis] = slope + noise[e, 3 + axis]
        for k in range(6):
            rate = (sample[k] - previous_sample[e, k]) * inverse_control_dt
            previous_sample[e, k] = sample[k]
            observation[e, k] = _scaled(sample[k], inverse_scales[k], bound)
            observation[e, 6 + k] = _scaled(rate, inverse_scales[6 + k], bound)
        mean_square = 0.0
        largest = 0.0
        for j in range(m):
            square = x[e, 0, j] ** 2 + x[e, 1, j] ** 2 + x[e, 2, j] ** 2
            mean_square += node_weights[j] * square
            for axis in range(3):
                largest = max(largest, abs(x[e, axis, j]))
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
