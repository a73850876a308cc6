"""Least-squares lines and how well they fit: the one form in which the studies state a trend.

A study that says a time grows or falls with something (the checked edges of a PRM run, the
inflation factor, the samples that reach the obstacle check) states the line fitted to it and
its coefficient of determination R^2 = 1 - (residual sum of squares) / (total sum of squares):
near 1 when the line explains the data, near 0 when it explains nothing.
"""

from __future__ import annotations

import numpy as np


def line_fit(x, y) -> dict | None:
    """The least-squares line y = intercept + slope x through the points (``x``, ``y``).

    Returns
    -------
    dict or None
        ``slope``, ``intercept`` (in the units of y per unit of x, and of y), ``r2`` (1 when
        every point lies on the line; 1 as well when all y are equal and the line is flat) and
        ``points``; None with fewer than two distinct x, through which no line is determined.

    Raises
    ------
    ValueError
        When ``x`` and ``y`` are not one-dimensional of one length, or hold a value that is not
        finite.
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.ndim != 1 or x.shape != y.shape:
        raise ValueError(f"x and y must be 1-D of one length, got shapes {x.shape}, {y.shape}")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ValueError("x and y must be finite")
    if len(np.unique(x)) < 2:
        return None
    slope, intercept = np.polyfit(x, y, 1)
    residual = float(np.sum((y - (intercept + slope * x)) ** 2))
    total = float(np.sum((y - y.mean()) ** 2))
    r2 = 1.0 - residual / total if total > 0 else 1.0
    return {"slope": float(slope), "intercept": float(intercept), "r2": r2, "points": len(x)}
