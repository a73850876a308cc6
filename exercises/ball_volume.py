"""Volume of a d-dimensional unit ball near its surface, and what it means for connection radii.

The volume of the d-ball of radius rho is ``V_d(rho) = pi^(d/2) / Gamma(d/2 + 1) * rho^d``
(https://en.wikipedia.org/wiki/Volume_of_an_n-ball). The fraction of the unit ball's volume that
lies within ``eps`` of its surface is therefore

    eta_d(eps) = (V_d(1) - V_d(1 - eps)) / V_d(1) = 1 - (1 - eps)^d,

which rises towards 1 and levels off there as d grows (the inner ball's share (1 - eps)^d is what
shrinks geometrically): in high dimensions almost all of the volume, hence almost all uniform
samples, sit in a thin shell. The formula is checked by Monte Carlo with samples drawn uniformly
in the ball by a method that does not use the r^d law: normalise a standard normal vector in
R^(d+2) onto the unit sphere S^(d+1) and keep its first d coordinates (Voelker, Gosmann and
Stewart, "Efficiently sampling vectors and coordinates from the n-sphere and n-ball", 2017).

Connection radii. PRM* connects each of n samples to all others within
``r_n = gamma (log n / n)^(1/d)``, with
``gamma > gamma* = 2 (1 + 1/d)^(1/d) (mu(X_free) / zeta_d)^(1/d)``
(Karaman and Frazzoli, "Sampling-based algorithms for optimal motion planning", IJRR 2011,
Theorem 34); zeta_d is the unit ball's volume. The expected number of samples inside a connection
ball is proportional to r^d, so shrinking the radius by a factor (1 - eps) loses the fraction
eta_d(eps) of the neighbours, hence of the edges and their collision checks: in d = 10 a 10 %
smaller radius saves 65 % of them. Which radius is safe is set by gamma > gamma*, not by the
shells; what the shells say is how much a valid reduction saves. At gamma = gamma* a sample has
zeta_d gamma*^d / mu(X_free) log n = 2^d (1 + 1/d) log n expected neighbours (about 1126 log n in
d = 10), against e (1 + 1/d) log n (about 2.99 log n) for k-PRM* (Theorem 35): both rules grow
like log n, with constants that differ by a factor 2^d / e, and the k rule needs no mu(X_free).
For a free space the size of the unit ball, r_n stays comparable with the whole space for any
practical n once d is large: it drops below the thickness of the shell holding half of the volume
(then fewer than half of the samples lie within r_n of the free space's boundary, whose
neighbourhood balls it cuts) at about 400 samples in d = 2 but only at about 2e16 in d = 10. The
study computes these figures (``connection`` in the JSON).

The Monte-Carlo estimates of one d share its samples, so the 27 estimates are 9 independent
groups of 3 correlated ones. Their largest |z| is nevertheless unremarkable by Sidak's
inequality (for jointly normal estimates, whatever their correlation,
P(max |Z_i| < z) >= prod P(|Z_i| < z)): the JSON gives the bound
1 - (1 - 2 (1 - Phi(z_max)))^27 on the chance of so large a deviation.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.optimize import brentq  # noqa: E402
from scipy.special import gamma as gamma_function  # noqa: E402
from scipy.stats import norm  # noqa: E402

import cli  # noqa: E402
import print_size  # noqa: E402
from exercises.bounds import Bound  # noqa: E402
from outputs import figure_saved, write_json  # noqa: E402
from twoD import checks  # noqa: E402

DIMENSIONS = tuple(range(2, 11))
EPSILONS = (0.2, 0.1, 0.01)
WARMUP_DIMENSIONS = (2, 9)
WARMUP_EPS = 0.1
WARMUP_OPTIONS = {"a": 0.01, "b": 0.10, "c": 0.20, "d": 0.60}
SAMPLE_COUNTS = (10**3, 10**4, 10**5, 10**6)
PRINT_WIDTH = 0.62  # of the text width: both figures are drawn at their print size


def _check_dimension(d) -> np.ndarray:
    d = np.asarray(d)
    if not np.issubdtype(d.dtype, np.integer) or np.any(d < 1):
        raise ValueError(f"dimension d must be an integer >= 1, got {d!r}")
    return d


def _check_eps(eps) -> np.ndarray:
    eps = np.asarray(eps, dtype=float)
    if np.any(~np.isfinite(eps)) or np.any(eps < 0) or np.any(eps > 1):
        raise ValueError(f"eps must lie in [0, 1] (units of the radius), got {eps!r}")
    return eps


def ball_volume(d, radius=1.0) -> np.ndarray:
    """Volume of the d-dimensional ball of the given radius.

    Parameters
    ----------
    d : int or array of int
        Dimension(s), >= 1.
    radius : float or array
        Radius (any length unit); broadcast against ``d``.

    Returns
    -------
    ndarray
        ``pi^(d/2) / Gamma(d/2 + 1) * radius^d``, in length units to the power d.
    """
    d = _check_dimension(d)
    return np.pi ** (d / 2) / gamma_function(d / 2 + 1) * np.asarray(radius, dtype=float) ** d


def shell_fraction(d, eps) -> np.ndarray:
    """eta_d(eps): fraction of the unit d-ball's volume within ``eps`` of its surface.

    Computed from the volume formula as ``(V_d(1) - V_d(1 - eps)) / V_d(1)``; ``d`` and ``eps``
    broadcast against each other.
    """
    d = _check_dimension(d)
    eps = _check_eps(eps)
    return (ball_volume(d, 1.0) - ball_volume(d, 1.0 - eps)) / ball_volume(d, 1.0)


def shell_thickness(d, fraction) -> np.ndarray:
    """Thickness eps of the surface shell holding ``fraction`` of the unit d-ball's volume.

    The inverse of :func:`shell_fraction` in eps: ``1 - (1 - fraction)^(1/d)``.
    """
    d = _check_dimension(d)
    fraction = _check_eps(fraction)
    return 1.0 - (1.0 - fraction) ** (1.0 / d)


def sample_unit_ball(d: int, n: int, rng: np.random.Generator) -> np.ndarray:
    """Draw ``n`` points uniformly in the unit d-ball, shape (n, d).

    Normalises standard normal vectors of R^(d+2) onto the unit sphere and drops two coordinates,
    which is uniform in the d-ball (Voelker et al. 2017) without using the radial law r^d.
    """
    d = int(_check_dimension(d))
    if n < 1:
        raise ValueError(f"number of samples must be >= 1, got {n}")
    g = rng.standard_normal((n, d + 2))
    return g[:, :d] / np.linalg.norm(g, axis=1, keepdims=True)


def monte_carlo_shell_fraction(
    d: int, eps, n: int, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """Estimate eta_d(eps) from ``n`` uniform samples of the unit d-ball.

    Returns
    -------
    estimate, stderr : ndarray, shape like ``eps``
        Fraction of samples with norm >= 1 - eps, and its binomial standard error
        ``sqrt(p (1 - p) / n)``.
    """
    eps = _check_eps(eps)
    norms = np.linalg.norm(sample_unit_ball(d, n, rng), axis=1)
    p = (norms[:, None] >= 1.0 - eps.ravel()[None, :]).mean(axis=0).reshape(eps.shape)
    return p, np.sqrt(p * (1.0 - p) / n)


def prm_star_radius(n, d, free_volume_ratio: float = 1.0) -> np.ndarray:
    """Smallest PRM* connection radius ``gamma* (log n / n)^(1/d)`` (Karaman and Frazzoli 2011).

    Parameters
    ----------
    n : int or array
        Number of samples, >= 2.
    d : int or array of int
        Dimension of the configuration space.
    free_volume_ratio : float
        mu(X_free) / zeta_d, the free space's volume relative to the unit d-ball (1 when the free
        space is the unit ball itself).

    Returns
    -------
    ndarray
        Radius in the length unit of the space (here: units of the unit ball's radius).
    """
    d = _check_dimension(d)
    n = np.asarray(n, dtype=float)
    if np.any(n < 2):
        raise ValueError(f"number of samples n must be >= 2, got {n!r}")
    gamma_star = 2.0 * (1.0 + 1.0 / d) ** (1.0 / d) * free_volume_ratio ** (1.0 / d)
    return gamma_star * (np.log(n) / n) ** (1.0 / d)


def samples_for_radius(radius: float, d: int) -> float:
    """Number of samples n at which the PRM* radius (unit-ball free space) falls to ``radius``."""
    if not 0 < radius < prm_star_radius(3, d):
        raise ValueError(f"radius must lie in (0, r_PRM*(n=3)), got {radius!r}")
    # r_n decreases in n for n >= 3; solve in log n, where the function is smooth.
    log_n = brentq(lambda t: np.log(prm_star_radius(np.exp(t), d)) - np.log(radius), np.log(3), 200)
    return float(np.exp(log_n))


def warmup_answers(dims=WARMUP_DIMENSIONS, eps: float = WARMUP_EPS) -> dict:
    """The warm-up questions: eta_d(eps) and the nearest multiple-choice option for each d."""
    answers = {}
    for d in dims:
        eta = float(shell_fraction(d, eps))
        option = min(WARMUP_OPTIONS, key=lambda k: abs(WARMUP_OPTIONS[k] - eta))
        answers[str(d)] = {"eps": eps, "eta": eta, "option": option}
    return answers


@dataclass
class BallVolumeStudy:
    """Numbers of the study; arrays are indexed (eps, d) unless stated."""

    d: np.ndarray
    eps: np.ndarray
    eta: np.ndarray
    mc_eta: np.ndarray
    mc_stderr: np.ndarray
    n_samples: int
    seed: int
    warmup: dict
    connection: dict = field(default_factory=dict)


def connection_material(dims=DIMENSIONS, counts=SAMPLE_COUNTS) -> dict:
    """PRM* radii for a unit-ball free space against the shells that hold most of the volume."""
    d = np.asarray(dims)
    radius = {str(n): prm_star_radius(n, d).tolist() for n in counts}
    # Expected fraction of all samples inside the connection ball of a sample at the centre
    # (the ball is clipped by the free space once r >= 1).
    neighbours = {
        str(n): (np.minimum(prm_star_radius(n, d), 1.0) ** d * (n - 1)).tolist() for n in counts
    }
    half = shell_thickness(d, 0.5)
    return {
        "gamma_star": (2.0 * (1.0 + 1.0 / d) ** (1.0 / d)).tolist(),
        "n": list(counts),
        "prm_star_radius": radius,
        "expected_neighbours_at_centre": neighbours,
        "shell_thickness_50": half.tolist(),
        "shell_thickness_90": shell_thickness(d, 0.9).tolist(),
        "n_for_radius_below_shell_50": [
            samples_for_radius(h, k) for h, k in zip(half, d, strict=True)
        ],
        "neighbours_kept_if_radius_cut_10pct": (1.0 - shell_fraction(d, 0.1)).tolist(),
        # Expected neighbours per log n: r-disc at gamma* (zeta_d gamma*^d / mu = 2^d (1 + 1/d),
        # any mu) and k-PRM* (e (1 + 1/d)); their ratio 2^d / e.
        "neighbours_per_log_n_rdisc": (2.0**d * (1.0 + 1.0 / d)).tolist(),
        "neighbours_per_log_n_knn": (np.e * (1.0 + 1.0 / d)).tolist(),
        "rdisc_over_knn": (2.0**d / np.e).tolist(),
    }


def compute(
    dims=DIMENSIONS, eps=EPSILONS, n_samples: int = 200_000, seed: int = 0
) -> BallVolumeStudy:
    """Compute eta_d(eps) from the formula and by Monte Carlo, the warm-up and the radius material.

    Parameters
    ----------
    dims : sequence of int
        Dimensions d.
    eps : sequence of float
        Shell thicknesses, in units of the radius.
    n_samples : int
        Monte-Carlo samples per dimension (the same samples serve every eps).
    seed : int
        Seed of the Monte-Carlo generator.
    """
    d = _check_dimension(np.asarray(dims))
    eps = _check_eps(np.asarray(eps, dtype=float))
    rng = np.random.default_rng(checks.integer(seed, "seed", minimum=0))
    eta = shell_fraction(d[None, :], eps[:, None])
    mc = [monte_carlo_shell_fraction(int(k), eps, n_samples, rng) for k in d]
    return BallVolumeStudy(
        d=d,
        eps=eps,
        eta=eta,
        mc_eta=np.array([m[0] for m in mc]).T,
        mc_stderr=np.array([m[1] for m in mc]).T,
        n_samples=n_samples,
        seed=seed,
        warmup=warmup_answers(),
        connection=connection_material(d),
    )


def _draw_eta(study: BallVolumeStudy, path) -> Path:
    """Plot eta_d(eps) against d, one curve per eps, with the Monte-Carlo estimates (markers),
    and under it each estimate's deviation from the formula in standard errors, with the band
    of +-1.96 (95 %) shaded."""
    with plt.rc_context(print_size.RC):
        fig, (top, bottom) = plt.subplots(
            2,
            1,
            figsize=(print_size.width(PRINT_WIDTH), 3.4),
            sharex=True,
            gridspec_kw={"height_ratios": [2.6, 1]},
        )
        with figure_saved(fig, path, dpi=200):
            z = (study.mc_eta - study.eta) / np.maximum(study.mc_stderr, 1e-300)
            markers = ("o", "s", "^", "D")
            for i, e in enumerate(study.eps):
                colour, marker = f"C{i}", markers[i % len(markers)]
                top.plot(study.d, study.eta[i], "-", color=colour, lw=1.4)
                top.plot(study.d, study.mc_eta[i], marker, color=colour, ms=4.5, mfc="none",
                         mew=1.0)  # fmt: skip
                # Each curve named above its right end, where the curves are far apart.
                top.annotate(rf"$\varepsilon$ = {e:g}", (study.d[-1], study.eta[i, -1]),
                             xytext=(-4, 5), textcoords="offset points", ha="right",
                             va="bottom", color=colour)  # fmt: skip
                dodge = (i - (len(study.eps) - 1) / 2) * 0.16
                bottom.plot(study.d + dodge, z[i], marker, color=colour, ms=3.5)
            top.plot([], [], "-", color="0.3", lw=1.4, label="formula")
            top.plot([], [], "o", color="0.3", ms=4.5, mfc="none",
                     label=f"Monte Carlo, {study.n_samples:,} per d")  # fmt: skip
            top.set_ylabel(r"$\eta_d(\varepsilon)$")
            top.set_ylim(0, 1)
            top.grid(alpha=0.3)
            top.legend(loc="upper left", handlelength=1.6, handletextpad=0.5)
            bound = max(3.0, float(np.ceil(np.abs(z).max() * 2) / 2))
            bottom.axhspan(-1.96, 1.96, color="0.88", lw=0, zorder=0)
            bottom.axhline(0.0, color="0.4", lw=0.8, zorder=1)
            bottom.text(1.0, 1.96, "95 % ", transform=bottom.get_yaxis_transform(), ha="right",
                        va="bottom", fontsize=print_size.SMALL, color="0.3")  # fmt: skip
            bottom.set_ylim(-bound, bound)
            bottom.set_yticks([-2, 0, 2])
            bottom.set_ylabel("MC $-$ formula\n(std. errors)")
            bottom.set_xlabel("dimension d")
            bottom.set_xticks(study.d)
            bottom.grid(alpha=0.3, axis="x")
            fig.tight_layout(h_pad=0.4)
            fig.align_ylabels()
    return Path(path)


def _draw_connection(study: BallVolumeStudy, path) -> Path:
    """Plot the PRM* radius against d for several n, with the half-volume shell thickness."""
    c = study.connection
    with plt.rc_context(print_size.RC):
        fig, ax = plt.subplots(figsize=(print_size.width(PRINT_WIDTH), 3.3))
        with figure_saved(fig, path, dpi=200):
            for n in c["n"]:
                exponent = int(round(np.log10(n)))
                ax.plot(study.d, c["prm_star_radius"][str(n)], "o-", ms=3.5,
                        label=rf"$r_n$, $n = 10^{{{exponent}}}$")  # fmt: skip
            ax.plot(study.d, c["shell_thickness_50"], "k--", label="shell holding 50 %")
            ax.plot(study.d, c["shell_thickness_90"], "k:", label="shell holding 90 %")
            ax.axhline(1.0, color="gray", lw=0.8)
            ax.set_yscale("log")
            ax.set_xlabel("dimension d")
            ax.set_ylabel("length (unit-ball radii)")
            ax.set_title(r"PRM$^*$ radius $\gamma^*(\log n/n)^{1/d}$, free space = unit ball")
            ax.grid(alpha=0.3, which="both")
            fig.tight_layout(rect=(0, 0.12, 1, 1))
            handles, labels = ax.get_legend_handles_labels()
            fig.legend(handles, labels, loc="lower center", ncol=3, frameon=False,
                       handlelength=1.8, columnspacing=1.0)  # fmt: skip
    return Path(path)


def draw(study: BallVolumeStudy, out_dir) -> list[Path]:
    """ball_volume.png (eta_d(eps) against d, formula and Monte Carlo) and
    ball_volume_connection.png (PRM* radii against the shells) in ``out_dir``."""
    out_dir = Path(out_dir)
    return [
        _draw_eta(study, out_dir / "ball_volume.png"),
        _draw_connection(study, out_dir / "ball_volume_connection.png"),
    ]


def to_json(study: BallVolumeStudy) -> dict:
    """The study as the JSON object the writeup quotes (eta keys are eps as text, e.g. "0.2");
    ``keep`` is 1 - eta, the fraction of the volume inside the inner ball, and
    ``monte_carlo.comparisons`` the number of (d, eps) at which the sampler was compared."""
    key = [f"{e:g}" for e in study.eps]
    data = {
        "d": study.d.tolist(),
        "eps": study.eps.tolist(),
        "eta": {k: row.tolist() for k, row in zip(key, study.eta, strict=True)},
        "monte_carlo": {
            "n_samples_per_d": study.n_samples,
            "seed": study.seed,
            "sampler": "normal vector in R^(d+2) normalised, first d coordinates",
            "eta": {k: row.tolist() for k, row in zip(key, study.mc_eta, strict=True)},
            "stderr": {k: row.tolist() for k, row in zip(key, study.mc_stderr, strict=True)},
            "max_abs_z": float(
                np.max(np.abs(study.mc_eta - study.eta) / np.maximum(study.mc_stderr, 1e-300))
            ),
        },
        "warmup": study.warmup,
        "connection": study.connection,
        "keep": {k: (1.0 - row).tolist() for k, row in zip(key, study.eta, strict=True)},
    }
    mc = data["monte_carlo"]
    mc["comparisons"] = int(study.eta.size)
    mc["independent_groups"] = int(len(study.d))
    mc["max_abs_z_chance_bound"] = sidak_bound(mc["max_abs_z"], mc["comparisons"])
    return data


def sidak_bound(z: float, count: int) -> float:
    """Upper bound on the chance that the largest |Z| of ``count`` jointly normal standard
    deviates reaches ``z``, whatever their correlation (Sidak 1967):
    1 - (1 - 2 (1 - Phi(z)))^count."""
    return float(1.0 - (1.0 - 2.0 * norm.sf(z)) ** count)


def save(study: BallVolumeStudy, out_dir) -> list[Path]:
    """The figures of :func:`draw`, then ball_volume.json (:func:`to_json`), in ``out_dir``."""
    return [*draw(study, out_dir), write_json(Path(out_dir) / "ball_volume.json", to_json(study))]


# --- the command line (``exercises.registry``) ----------------------------------------


def arguments(parser, command: str) -> None:
    """The options of ``run.py ball-volume``."""
    cli.option(parser, "--samples", int, 200_000, "Monte-Carlo samples per d")
    cli.option(parser, "--seed", int, 0, "Monte-Carlo seed")


BOUNDS = {"ball-volume": (Bound("Monte-Carlo samples per d", 2e6, lambda a: a.samples),)}


def main(args) -> int:
    """eta_d(eps) near the unit ball's surface, Monte-Carlo check, PRM* radius material."""
    print(f"ball volume: formula and {args.samples} Monte-Carlo samples per d ...", flush=True)
    study = compute(n_samples=args.samples, seed=args.seed)
    cli.done(*save(study, args.out))
    return 0
