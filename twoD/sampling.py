"""Random sources and goal-biased samplers shared by the planners and the building blocks.

Every random process of the package draws from a source made by ``make_rng``: an explicit seed
gives it a generator of its own; no seed means numpy's global state, read at every draw, so that
the course's drivers, which call ``np.random.seed``, stay repeatable.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from twoD import checks

# A sampler: goal configuration (dof,) -> a configuration (dof,) (the goal or a random one).
Sampler = Callable[[np.ndarray], np.ndarray]


class GlobalRandom:
    """numpy's global random state behind the ``Generator`` methods the planners draw with.

    Every call reads ``numpy.random``'s global state at that moment, so after
    ``np.random.seed(s)`` the same calls give the same numbers (the course's drivers seed this
    way). Only the methods the package uses exist: ``random`` and ``uniform``.
    """

    @staticmethod
    def random(size=None):
        """Uniform floats in [0, 1), as ``Generator.random``."""
        return np.random.random(size)  # noqa: NPY002 (the global state, on purpose)

    @staticmethod
    def uniform(low=0.0, high=1.0, size=None):
        """Uniform floats in [low, high), as ``Generator.uniform``."""
        return np.random.uniform(low, high, size)  # noqa: NPY002 (the global state, on purpose)


GLOBAL_RANDOM = GlobalRandom()


def make_rng(seed=None):
    """The random source of a planner or sampler.

    Parameters
    ----------
    seed : None, int >= 0 or numpy.random.Generator
        None: numpy's global state (``GLOBAL_RANDOM``), read at every draw, so that
        ``np.random.seed`` makes runs repeatable; an int: ``np.random.default_rng(seed)``, a
        generator of its own; a Generator: used as it is.

    Raises
    ------
    ValueError
        For any other value (a float, a negative int, a bool, ...).
    """
    if seed is None:
        return GLOBAL_RANDOM
    if isinstance(seed, np.random.Generator):
        return seed
    if isinstance(seed, (int, np.integer)) and not isinstance(seed, (bool, np.bool_)) and seed >= 0:
        return np.random.default_rng(int(seed))
    raise ValueError(
        f"seed must be None, a non-negative integer or a numpy Generator, got {checks.shown(seed)}"
    )


def goal_biased_sample(rng, limits: np.ndarray, goal_prob: float, goal_conf) -> np.ndarray:
    """One draw: a copy of ``goal_conf`` (dof,) with probability ``goal_prob``, else a
    configuration uniform within ``limits`` (dof, 2) [low, high], from ``rng`` (``make_rng``).

    The one goal-biased draw of the package: the RRT's sampler (``goal_biased_sampler``) and
    ``BuildingBlocks3D.sample_random_config`` both make it, so the same seed gives the same
    samples either way."""
    if rng.random() < goal_prob:
        return np.array(goal_conf, dtype=float)
    return rng.uniform(limits[:, 0], limits[:, 1])


# Uniform draws made at once by goal_biased_valid_sample, and the most it makes in all.
VALID_BATCH = 64
MAX_VALID_DRAWS = 10**6


def goal_biased_valid_sample(
    rng, limits: np.ndarray, goal_prob: float, goal_conf, is_valid: Callable
) -> np.ndarray:
    """One draw: a copy of ``goal_conf`` (dof,) with probability ``goal_prob`` (valid or not),
    else the first valid configuration of uniform draws within ``limits`` (dof, 2), made
    VALID_BATCH at a time from ``rng`` (``make_rng``) and checked by ``is_valid`` ((B, dof) ->
    (B,) bool).

    Raises
    ------
    ValueError
        When none of MAX_VALID_DRAWS uniform draws is valid (the free space is empty or
        nearly so).
    """
    if rng.random() < goal_prob:
        return np.array(goal_conf, dtype=float)
    limits = np.asarray(limits, dtype=float)
    for _ in range(MAX_VALID_DRAWS // VALID_BATCH):
        q = rng.uniform(limits[:, 0], limits[:, 1], size=(VALID_BATCH, len(limits)))
        valid = np.flatnonzero(np.asarray(is_valid(q), dtype=bool))
        if len(valid):
            return q[valid[0]]
    raise ValueError(
        f"no valid configuration among {MAX_VALID_DRAWS:,} uniform samples: the free space is "
        "empty or nearly so"
    )


def goal_biased_sampler(limits, p_bias: float, seed=None) -> Sampler:
    """A sampler: ``sampler(goal_conf)`` is ``goal_biased_sample`` with ``p_bias``.

    Parameters
    ----------
    limits : (dof, 2) array
        [low, high] of each joint, radians.
    p_bias : float
        Goal bias, in [0, 1].
    seed : None, int or numpy.random.Generator
        Source of randomness (``make_rng``).
    """
    limits = np.asarray(limits, dtype=float)
    if limits.ndim != 2 or limits.shape[1] != 2 or not np.all(limits[:, 0] <= limits[:, 1]):
        raise ValueError(
            f"limits must be a (dof, 2) array of [low, high] rows, got {checks.shown(limits)}"
        )
    p_bias = checks.probability(p_bias, "p_bias")
    rng = make_rng(seed)

    def sample(goal_conf) -> np.ndarray:
        return goal_biased_sample(rng, limits, p_bias, goal_conf)

    return sample
