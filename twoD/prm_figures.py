"""The figures P1 and P2 of spec 4.3 from the runs of a PRM sweep (matplotlib, files only).

P1 plots path cost against the number of milestones n, P2 against the runtime, one line per k
rule: the mean cost over the seeds that found a path, at the median runtime over the seeds in
P2 (log axis), with each seed's run as a light point behind it. A run whose repeated times
disagree by more than ``exercises.timing.STEADY`` times is drawn hollow in P2. Under each,
the share of seeds that found a path. Used by the P1/P2 study and by the course's
``PRMController.create_graph``.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import ticker  # noqa: E402

import print_size  # noqa: E402
from outputs import figure_saved  # noqa: E402
from twoD.k_rules import K_RULE_BY_NAME  # noqa: E402

PRINT_WIDTH = 0.62  # of the writeup's text width: P1 and P2 are drawn at their print size
HEIGHT_IN = 3.3  # inches, the legend under the axes included


def _label(rule: str) -> str:
    return K_RULE_BY_NAME[rule].label if rule in K_RULE_BY_NAME else f"k = {rule}"


def _groups(runs: list[dict]) -> dict:
    """rule -> sorted ns -> the runs (one per seed) of that rule and n."""
    out: dict = {}
    for run in runs:
        out.setdefault(run["k_rule"], {}).setdefault(int(run["n"]), []).append(run)
    return {rule: dict(sorted(by_n.items())) for rule, by_n in out.items()}


def _draw(runs: list[dict], x_of: str, path: Path, title: str, xlabel: str) -> Path:
    groups = _groups(runs)
    with plt.rc_context(print_size.RC):
        fig, (top, bottom) = plt.subplots(
            2, 1, figsize=(print_size.width(PRINT_WIDTH), HEIGHT_IN), sharex=True,
            gridspec_kw={"height_ratios": [3.2, 1]}, layout="constrained",
        )  # fmt: skip
        with figure_saved(fig, path, dpi=200):
            _plot(groups, x_of, top, bottom)
            seeds = max((len(g) for by_n in groups.values() for g in by_n.values()), default=0)
            top.set_title(f"{title}: mean cost (lines), each of {seeds} seeds' runs (points)")
            top.set_ylabel("path cost (rad)")
            top.grid(alpha=0.3)
            bottom.set_ylabel("found (%)")
            bottom.set_ylim(-5, 105)
            bottom.set_xlabel(xlabel)
            bottom.grid(alpha=0.3)
            if x_of == "runtime":
                bottom.set_xscale("log")
                bottom.xaxis.set_major_locator(ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
                bottom.xaxis.set_major_formatter(ticker.FuncFormatter(lambda x, _: f"{x:g}"))
                bottom.xaxis.set_minor_formatter(ticker.NullFormatter())
            handles, labels = top.get_legend_handles_labels()
            fig.legend(handles, labels, loc="outside lower center", ncol=2, frameon=False)
    return Path(path)


def _plot(groups: dict, x_of: str, top, bottom) -> None:
    """One line per rule on ``top`` (mean cost over the seeds with a path; each seed's run a
    light point, hollow when unsteady in P2) and its share of paths found on ``bottom``; x is
    n (each rule a few n to the side) or the median runtime."""
    for i, (rule, by_n) in enumerate(groups.items()):
        colour = f"C{i}"
        # On the n axis rules that coincide (k = 5 and ceil(ln n) at n = 100) would hide
        # each other: each rule's seeds stand a few n to the side.
        dodge = (i - (len(groups) - 1) / 2) * 5.0 if x_of == "n" else 0.0
        xs, means, shares = [], [], []
        for n, group in by_n.items():
            found = [r for r in group if r["success"]]
            shares.append(100 * len(found) / len(group))
            x = n + dodge if x_of == "n" else float(np.median([r["runtime_s"] for r in group]))
            if found:
                xs.append(x)
                means.append(float(np.mean([r["cost"] for r in found])))
            for r in found:
                steady = r.get("runtime", {}).get("steady", True) or x_of == "n"
                top.scatter(
                    n + dodge if x_of == "n" else r["runtime_s"],
                    r["cost"],
                    s=10,
                    color=colour,
                    alpha=0.35,
                    facecolors=colour if steady else "none",
                    linewidths=0.8,
                    zorder=1,
                )
        top.plot(xs, means, "o-", color=colour, ms=3.5, lw=1.4, label=_label(rule), zorder=3)
        bx = [n + dodge for n in by_n] if x_of == "n" else [
            float(np.median([r["runtime_s"] for r in g])) for g in by_n.values()
        ]  # fmt: skip
        bottom.plot(bx, shares, "o-", color=colour, ms=2.5, lw=1.0)


def draw(runs: list[dict], p1_path, p2_path) -> list[Path]:
    """P1 at ``p1_path`` and P2 at ``p2_path`` from sweep runs (dicts with n, k_rule, cost,
    success, runtime_s and, when timed repeatedly, runtime with its ``steady`` flag)."""
    p1 = _draw(runs, "n", Path(p1_path), "P1", "number of milestones n")
    p2 = _draw(
        runs,
        "runtime",
        Path(p2_path),
        "P2",
        "runtime of a run (s, log scale)",
    )
    return [p1, p2]
