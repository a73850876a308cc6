"""Inflation factor study (spec 5.2.5): checking time, false negatives and false positives.

The samples are the course's file random_samples_100k.npy when it lies in threeD/ (or a file
given explicitly, ``load_samples``), else its stand-in, the 100,000 random configurations
``numpy.random.default_rng(0).uniform(-pi, pi, size=(100000, 6))`` (radians), generated on
demand and cached outside version control. For each
inflation factor 1.0, 1.1, ..., 1.8 every sample is checked with the batch collision checker
``BuildingBlocks3D.is_in_collision``; the model at factor 1.0 is the ground truth, so a false
negative is a sample that collides at 1.0 but not at the factor, a false positive one that is free
at 1.0 but collides at the factor. Times cover the checking call only, not building the model.

Times: each check of the samples in one environment at one factor is a timed unit of
``exercises.timing``; all units run together in interleaved rounds (every environment and factor
once per round, in a shuffled order), so a slow spell of a shared machine falls on every factor
and both environments alike. ``time_s`` is the median of a unit's repeats, ``time`` their
``timing.summary``.

False negatives. Inflating does not simply grow each sphere of the factor-1.0 model: a segment
of length L covered by spheres of radius f r gets max(ceil(L / (f r)) + 1, 3) of them, fewer for
a larger f, at other places. ``exercises.inflation_bound`` proves that for f >= 2 / sqrt(3) the
inflated spheres of a segment still contain every sphere of the finer model, so a collision of
the finer model is one of the inflated model too: no false negatives from factor 1.2 on. At 1.1
containment fails (the upper arm's fine spheres poke out by up to about 2 mm), so a false
negative is possible there, though rare (the JSON holds the counts).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

import cli  # noqa: E402
import print_size  # noqa: E402
from exercises import timing  # noqa: E402
from exercises.bounds import Bound  # noqa: E402
from exercises.inflation_analysis import analyse  # noqa: E402
from exercises.inflation_bound import F_MIN, cover_analysis  # noqa: E402
from exercises.inflation_samples import (  # noqa: E402, F401  (the study's samples, re-exported)
    CACHE,
    COURSE_SAMPLES,
    MAX_SAMPLE_ROWS,
    N_SAMPLES,
    SAMPLE_SEED,
    STAND_IN,
    describe_samples,
    generate_samples,
    load_samples,
    random_samples,
    study_samples,
)
from outputs import figure_saved, write_json  # noqa: E402

FACTORS = tuple(round(1.0 + 0.1 * i, 1) for i in range(9))
# Seed of the order in which each round of the timing runs the checks.
ORDER_SEED = 0
TIMING_INCLUDES = (
    "time_s of (environment, factor) = one is_in_collision call on all the samples (the model "
    "and its checker built and warmed up beforehand, outside the time); the median of the "
    "unit's repeats"
)
ENVS = (0, 1)
PRINT_WIDTH = 0.99  # of the text width: the figure is drawn at its print size
TOOL_LENGTH = 0.135  # metres, the gripper


def make_checker(env_idx: int, factor: float):
    """The UR5e's ``BuildingBlocks3D``, spheres inflated by ``factor``, in env ``env_idx``."""
    from threeD.building_blocks import BuildingBlocks3D

    return BuildingBlocks3D.for_env(env_idx, factor, TOOL_LENGTH)


def sphere_radii(factor: float) -> dict[str, float]:
    """The sphere radius of each link at ``factor``, metres: the link's minimum radius times the
    factor (``UR5e_PARAMS.sphere_radius``); the radius 5.2.5 plots against."""
    from threeD.kinematics import UR5e_PARAMS

    ur = UR5e_PARAMS(inflation_factor=factor, tool_length=TOOL_LENGTH)
    return {link: float(r) for link, r in ur.sphere_radius.items()}


def spheres_per_link(factor: float) -> dict[str, int]:
    """Number of spheres of each link at ``factor``: the model changes shape, not only size."""
    from threeD.kinematics import Transform, UR5e_PARAMS

    local = Transform(UR5e_PARAMS(inflation_factor=factor, tool_length=TOOL_LENGTH))
    return {link: len(centres) for link, centres in local.local_sphere_coords.items()}


@dataclass
class EnvStudy:
    """Results for one environment; arrays are indexed like ``factor``.

    ``time_s`` holds the median time [s] of each factor's repeats, ``time_s_repeats`` all of
    them (one list per factor, in run order; a single time each when not given).
    """

    env_idx: int
    factor: np.ndarray
    time_s: np.ndarray
    in_collision: np.ndarray
    false_negatives: np.ndarray
    false_positives: np.ndarray
    time_s_repeats: list | None = None

    def __post_init__(self):
        if self.time_s_repeats is None:
            self.time_s_repeats = [[float(t)] for t in np.asarray(self.time_s)]


@dataclass
class InflationStudy:
    """The whole study: one :class:`EnvStudy` per environment, the sample count, total time,
    spheres per link per factor, where the samples came from, ``timing.design`` of the
    repeats (None when not timed by the rule) and the sphere radius of each link per factor
    (metres; ``sphere_radii``)."""

    envs: list[EnvStudy]
    n_samples: int
    total_time_s: float
    spheres: dict = field(default_factory=dict)
    samples_source: str = STAND_IN
    timing: dict | None = None
    radii: dict = field(default_factory=dict)


def compare(truth: np.ndarray, hit: np.ndarray) -> tuple[int, int]:
    """False negatives (truth and not hit) and false positives (hit and not truth), as counts."""
    return int(np.count_nonzero(truth & ~hit)), int(np.count_nonzero(hit & ~truth))


def _checkers(env_idx: int, samples: np.ndarray, factors) -> tuple[np.ndarray, list]:
    """The checked factors and a warmed-up checker per factor in ``env_idx`` (a first call on a
    few samples keeps one-time allocations out of the timing)."""
    factors = np.asarray(factors, dtype=float)
    if factors.size == 0 or not np.isclose(factors[0], 1.0):
        raise ValueError(f"factors must start with the ground truth 1.0, got {factors.tolist()}")
    if np.any(factors <= 0):
        raise ValueError(f"inflation factors must be positive, got {factors.tolist()}")
    checkers = [make_checker(env_idx, float(f)) for f in factors]
    for checker in checkers:
        checker.is_in_collision(samples[:8])
    return factors, checkers


def _env_study(env_idx: int, factors: np.ndarray, timed: list, progress=None) -> EnvStudy:
    """The EnvStudy of ``env_idx`` from its factors' timed checks (``timing.repeat_each``)."""
    truth = timed[0].answer
    counts, fns, fps = [], [], []
    for f, unit in zip(factors, timed, strict=True):
        hit, times = unit.answer, unit.times
        fn, fp = compare(truth, hit)
        counts.append(int(np.count_nonzero(hit)))
        fns.append(fn)
        fps.append(fp)
        if progress:
            progress(
                f"env {env_idx}, factor {f:.1f}: {np.median(times):.3f} s (median of "
                f"{len(times)}), {counts[-1]} in collision, {fn} false negatives, "
                f"{fp} false positives"
            )
    return EnvStudy(
        env_idx=int(env_idx),
        factor=factors,
        time_s=np.array([unit.median for unit in timed]),
        in_collision=np.array(counts),
        false_negatives=np.array(fns),
        false_positives=np.array(fps),
        time_s_repeats=[list(unit.times) for unit in timed],
    )


def study_envs(
    envs,
    samples: np.ndarray,
    factors=FACTORS,
    progress: Callable[[str], None] | None = None,
    timing_rule: timing.Rule = timing.RULE,
) -> tuple[list[EnvStudy], dict]:
    """Check ``samples`` (N, 6) [rad] at every factor in every environment of ``envs``; factor
    1.0 is each environment's truth.

    Each (environment, factor) check of all samples is one timed unit, and all units run
    together in interleaved rounds (``exercises.timing.repeat_each``), so that a slow spell of
    the machine falls on both environments and every factor alike and their times compare.
    Returns the environments' results and ``timing.design`` of the repeats.
    """
    built = [_checkers(e, samples, factors) for e in envs]
    units = [lambda c=c: c.is_in_collision(samples) for _, checkers in built for c in checkers]
    timed = timing.repeat_each(units, rule=timing_rule, seed=ORDER_SEED)
    out, at = [], 0
    for env_idx, (fs, checkers) in zip(envs, built, strict=True):
        out.append(_env_study(env_idx, fs, timed[at : at + len(checkers)], progress))
        at += len(checkers)
    return out, timing.design(timed, timing_rule, TIMING_INCLUDES, ORDER_SEED)


def compute(
    samples: np.ndarray,
    envs=ENVS,
    factors=FACTORS,
    progress: Callable[[str], None] | None = None,
    samples_source: str = STAND_IN,
    timing_rule: timing.Rule = timing.RULE,
) -> InflationStudy:
    """Run :func:`study_envs` on the environments ``envs`` and the samples (N, 6), radians.

    ``samples_source`` says where the samples came from (``study_samples``); it goes into the
    JSON, as does the timing (``timing_rule`` and the design of the repeats).
    """
    import time

    samples = np.asarray(samples, dtype=float)
    if samples.ndim != 2 or samples.shape[1] != 6 or len(samples) == 0:
        raise ValueError(f"samples must have shape (N, 6) with N >= 1, got {samples.shape}")
    start = time.perf_counter()
    results, design = study_envs(list(envs), samples, factors, progress, timing_rule)
    return InflationStudy(
        envs=results,
        n_samples=len(samples),
        total_time_s=time.perf_counter() - start,
        spheres={f"{f:.1f}": spheres_per_link(float(f)) for f in factors},
        samples_source=samples_source,
        timing=design,
        radii={f"{f:.1f}": sphere_radii(float(f)) for f in factors},
    )


def link_radii(factor) -> dict[str, np.ndarray]:
    """The sphere radius [m] of each link at inflation ``factor`` (scalar or array): the link's
    minimum radius (``UR5e_PARAMS.min_sphere_radius``) times the factor."""
    from threeD.kinematics import UR5e_PARAMS

    base = UR5e_PARAMS().min_sphere_radius
    return {link: r * np.asarray(factor, dtype=float) for link, r in base.items()}


def radius_rows() -> list[tuple[str, float]]:
    """The links grouped by their minimum sphere radius, largest first: (names, radius [m])."""
    from threeD.kinematics import UR5e_PARAMS
    from threeD.scene import link_label

    groups: dict[float, list[str]] = {}
    for link, r in UR5e_PARAMS().min_sphere_radius.items():
        groups.setdefault(r, []).append(link_label(link))
    return [(", ".join(names), r) for r, names in sorted(groups.items(), reverse=True)]


def draw(study: InflationStudy, out_dir) -> list[Path]:
    """inflation_study.png in ``out_dir``, three panels against the inflation factor, both
    environments in each: the checking time (median, bars min-max of the repeats), the false
    positives in % of the samples free at factor 1.0, and the false negatives (counts), with
    the factors from which ``exercises.inflation_bound`` rules them out shaded. Each panel's
    top axis gives the sphere radius of the links at the factor (``radius_rows``, one row of
    tick labels per radius group). Drawn at its print size (``PRINT_WIDTH`` of the text
    width)."""
    path = Path(out_dir) / "inflation_study.png"
    markers = ("o", "s", "^", "D")
    rows = radius_rows()
    with plt.rc_context(print_size.RC):
        fig, axes = plt.subplots(
            1, 3, figsize=(print_size.width(PRINT_WIDTH), 3.3), layout="constrained"
        )
        with figure_saved(fig, path, dpi=200):
            t_ax, fp_ax, fn_ax = axes
            for i, env in enumerate(study.envs):
                style = {"marker": markers[i % 4], "color": f"C{i}", "label": f"env {env.env_idx}",
                         "ms": 4, "lw": 1.2}  # fmt: skip
                times = [1e3 * np.asarray(t) for t in env.time_s_repeats]
                med = 1e3 * np.asarray(env.time_s)
                bars = np.array([med - [t.min() for t in times], [t.max() for t in times] - med])
                t_ax.errorbar(env.factor, med, yerr=bars, capsize=2, **style)
                free = max(study.n_samples - int(env.in_collision[0]), 1)
                fp_ax.plot(env.factor, 100 * env.false_positives / free, **style)
                fn_ax.plot(env.factor, env.false_negatives, **style)
            t_ax.set_ylabel(f"ms for {study.n_samples:,} samples (median, min-max)")
            t_ax.set_title("checking time")
            t_ax.set_ylim(bottom=0)
            fp_ax.set_ylabel("% of the samples free at f = 1.0")
            fp_ax.set_title("false positives")
            fp_ax.set_ylim(0, 105)
            fn_ax.set_ylabel("samples")
            fn_ax.set_title("false negatives")
            top = max(1, max(int(e.false_negatives.max()) for e in study.envs))
            fn_ax.set_ylim(-0.05 * top, 1.15 * top)
            fn_ax.yaxis.set_major_locator(MaxNLocator(integer=True))
            factors = np.unique(np.concatenate([e.factor for e in study.envs]))
            xlim = (factors.min() - 0.04, factors.max() + 0.04)
            fn_ax.axvspan(F_MIN, xlim[1], color="0.9", zorder=0)
            note = f"none possible\nfor f $\\geq$ {F_MIN:.3f}"
            fn_ax.text((F_MIN + factors.max()) / 2, 0.5 * top, note, ha="center", va="center")
            ticks = factors[::2] if len(factors) > 5 else factors
            for ax in axes:
                ax.set_xlabel("inflation factor f")
                ax.set_xticks(ticks)
                ax.set_xlim(*xlim)
                ax.grid(alpha=0.3)
                ax.legend(loc="upper left" if ax is fp_ax else "best")
                radius = ax.secondary_xaxis("top")
                radius.set_xticks(
                    ticks, ["\n".join(f"{r * f:.3f}" for _, r in rows) for f in ticks]
                )
                radius.tick_params(labelsize=print_size.SMALL, pad=1)
            names = "; ".join(f"row {k + 1}: {name}" for k, (name, _) in enumerate(rows))
            fig.supxlabel(f"top axes: sphere radius [m] at f ({names})",
                          fontsize=print_size.SMALL)  # fmt: skip
    return [path]


def to_json(study: InflationStudy) -> dict:
    """The study as the JSON object the writeup quotes, keyed by environment index; each entry's
    ``analysis`` is :func:`analyse`, its ``cover`` ``inflation_bound.cover_analysis`` (the same
    in every entry: it concerns the model, not the environment)."""
    factors = sorted({round(float(f), 10) for e in study.envs for f in e.factor})
    cover = cover_analysis(factors, TOOL_LENGTH)
    out = {}
    for env in study.envs:
        out[str(env.env_idx)] = {
            "factor": [round(float(f), 10) for f in env.factor],
            "time_s": np.asarray(env.time_s, dtype=float).tolist(),
            "time": [timing.summary(t) for t in env.time_s_repeats],
            "in_collision": env.in_collision.tolist(),
            "false_negatives": env.false_negatives.tolist(),
            "false_positives": env.false_positives.tolist(),
            "n_samples": study.n_samples,
            "spheres_per_link": study.spheres,
            "sphere_radius_m": study.radii,
            "total_time_s": study.total_time_s,
            "samples_source": study.samples_source,
            "timing": study.timing,
            "cover": cover,
            "analysis": analyse(env, study),
        }
    return out


def save(study: InflationStudy, out_dir) -> list[Path]:
    """The figure of :func:`draw`, then inflation_study.json (:func:`to_json`), in ``out_dir``."""
    figures = draw(study, out_dir)
    return [*figures, write_json(Path(out_dir) / "inflation_study.json", to_json(study))]


# --- the command line (``exercises.registry``) ----------------------------------------


def arguments(parser, command: str) -> None:
    """The options of ``run.py inflation-study``."""
    cli.option(parser, "--samples", int, None, "first N of the samples (default all)")
    text = "a .npy (N, 6) array of configurations [rad] (default: threeD/random_samples_100k.npy "
    cli.option(parser, "--samples-file", cli.file_path, None, text + "when it exists, else the "
               "stand-in)")  # fmt: skip
    shown = " ".join(map(str, ENVS))
    text = f"environments among 0 1 2 3 (default {shown})"
    cli.option(parser, "--envs", int, list(ENVS), text, nargs="+")


BOUNDS = {
    "inflation-study": (Bound("samples", 1e6, lambda a: a.samples if a.samples is not None else 0),)
}
DISTINCT = {"inflation-study": ("envs", "--envs")}


def main(args) -> int:
    """Time, false negatives and false positives of the UR5e sphere model per inflation factor."""
    samples, source = study_samples(args.samples, args.samples_file)
    print(f"inflation study: {describe_samples(samples, source)}", flush=True)
    print(f"inflation study: envs {args.envs}, {len(FACTORS)} factors ...", flush=True)
    study = compute(samples, envs=args.envs, progress=print, samples_source=source)
    print(f"checked everything in {study.total_time_s:.1f} s", flush=True)
    cli.done(*save(study, args.out))
    return 0
