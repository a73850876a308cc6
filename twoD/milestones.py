"""Milestones: valid configurations drawn from a space, with what the space recorded of each.

``draw`` draws batches of uniform configurations within a joint box, of a fixed sequence of
sizes (``FIRST_BATCH``, doubling up to ``SAMPLE_BATCH``), checks them with the space's check, and
keeps the valid ones in the order drawn. With a ``SampleStream`` the valid configurations left
over from one call begin the next (checked again, in case the map changed) and the batch sizes
go on, so the first n milestones of a random source are the same however they are asked for:
700 at once, or 100 at a time as the spec's TIP suggests (``PRMController.sample_milestones``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

# The batches of random configurations drawn: the first of this many, each next one twice as
# large, up to SAMPLE_BATCH.
FIRST_BATCH = 1024
SAMPLE_BATCH = 200_000


@dataclass(frozen=True)
class Milestones:
    """Valid configurations and what the space recorded when it checked them.

    Attributes
    ----------
    configs : (n, dof) array, radians.
    records : (n, W) array or None: the rows of ``PlanningSpace.check_configs`` (for the planar
        arm and the UR5e, the clearances their certified edge checks start from), None for a
        space that keeps none.
    """

    configs: np.ndarray
    records: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.configs)

    def first(self, n: int) -> Milestones:
        """The first n milestones."""
        return self.rows(slice(0, n))

    def rows(self, rows) -> Milestones:
        """The milestones selected by ``rows`` (a slice, mask or index array)."""
        return Milestones(self.configs[rows], _rows(self.records, rows))

    @staticmethod
    def concatenate(parts: Sequence[Milestones]) -> Milestones:
        """The milestones of ``parts``, in order."""
        records = None if parts[0].records is None else np.concatenate([p.records for p in parts])
        return Milestones(np.concatenate([p.configs for p in parts]), records)


@dataclass
class SampleStream:
    """What ``PRMController.sample`` carries from one call to the next of one stream: the valid
    samples drawn but not handed out yet, and the number of batches drawn (the next batch's
    size follows from it)."""

    pool: Milestones | None = None
    batches: int = 0


def _rows(records: np.ndarray | None, rows) -> np.ndarray | None:
    """``records[rows]``, or None for a space without records."""
    return None if records is None else records[rows]


def draw(
    rng: np.random.Generator,
    limits: np.ndarray,
    check: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray | None]],
    n: int,
    stream: SampleStream | None = None,
) -> Milestones:
    """n valid configurations uniform within ``limits`` (dof, 2) [low, high], from ``rng``.

    ``check(q)`` gives the validity (N,) of (N, dof) configurations and the space's records of
    them (or None). ``stream``: what an earlier call of the same stream left (module
    docstring); without one, the call starts a stream of its own.

    Raises
    ------
    ValueError
        If valid configurations are so rare that fewer than n were found among 1000 n + 10**6
        samples.
    """
    dof = len(limits)
    stream = SampleStream() if stream is None else stream
    parts = []
    if stream.pool is not None and len(stream.pool):
        valid, rows = check(stream.pool.configs)
        parts.append(Milestones(stream.pool.configs[valid], _rows(rows, valid)))
    have, drawn = sum(len(p) for p in parts), 0
    max_draws = 1000 * n + 10**6
    while have < n:
        if drawn >= max_draws:
            raise ValueError(
                f"only {have} of {n} valid configurations among {drawn} samples: "
                "the free space is (nearly) empty"
            )
        batch = min(FIRST_BATCH << min(stream.batches, 20), SAMPLE_BATCH)
        stream.batches += 1
        q = rng.uniform(limits[:, 0], limits[:, 1], size=(batch, dof))
        valid, rows = check(q)
        parts.append(Milestones(q[valid], _rows(rows, valid)))
        have += int(valid.sum())
        drawn += batch
    drawn_all = Milestones.concatenate(parts)
    stream.pool = drawn_all.rows(slice(n, None))
    return drawn_all.rows(slice(0, n))
