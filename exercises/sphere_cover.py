"""Covering a cylindrical link with k equal spheres (spec 5.2.2 a, b).

The link is the solid cylinder Z of radius r and length 10 r whose axis runs along x from (0, 0, 0)
to (10 r, 0, 0). All lengths below and in the JSON are in units of r.

Construction. Cut Z into k equal sub-cylinders of length s = 10 r / k and centre one sphere on the
axis at the middle of each, c_i = ((i - 1/2) s, 0, 0), i = 1..k. The points of a sub-cylinder
farthest from its centre are its rim points at axial distance s/2 and radial distance r, so the
sphere contains its sub-cylinder exactly when its radius is at least

    R_k = sqrt(r^2 + (s / 2)^2) = sqrt(r^2 + (5 r / k)^2),

which gives R_1 = sqrt(26) r, R_2 = sqrt(29) r / 2, R_5 = sqrt(2) r, R_10 = sqrt(5) r / 2. The union
of the k spheres contains Z, so a collision test with them has no false negatives.

No arrangement of k equal spheres does better (k = 1, 2, 5, 10). The union must contain the lateral
surface of Z, of area 2 pi r * 10 r, so by subadditivity some sphere must cover at least the area
2 pi r s of it. Let A(rho, R) be the area of the (infinite) cylinder surface of radius r inside a
ball of radius R whose centre lies at distance rho from the axis:

    A(rho, R) = 2 r * integral_0^(2 pi) sqrt(max(0, R^2 - r^2 - rho^2 + 2 r rho cos t)) dt.

On the axis A(0, R) = 4 pi r sqrt(R^2 - r^2), which equals 2 pi r s exactly at R = R_k: an on-axis
sphere of radius R_k covers a band of length s and nothing more. For rho <= R - r the radicand is
non-negative for every t, and Jensen's inequality for the concave square root gives
A(rho, R) <= 4 pi r sqrt(R^2 - r^2 - rho^2) <= A(0, R). For R - r < rho < R + r (beyond that A = 0)
:func:`max_lateral_area_ratio` evaluates max_rho A(rho, R_k) / A(0, R_k) by quadrature on a fine
grid; it stays below 1 for k = 1, 2, 5, 10 (and up to k = 15). Since A grows strictly
with R, any k spheres of radius R < R_k cover less than k * 2 pi r s = 20 pi r^2 of the surface,
so they cannot contain Z. Equality at R_k forces every sphere onto the axis with disjoint bands,
so the cover above is the unique optimum, and with it its false-positive (excess) volume.
The argument fails for many spheres (at k = 20 an off-axis sphere covers 23 % more surface than an
on-axis one): once R_k approaches r, small spheres that cover each cross-section together can win.

Trade-off (5.2.2 b). More spheres mean a smaller radius and much less excess volume (16.677
cylinder volumes for k = 1, 0.2363 for k = 10, see the JSON), hence fewer false positives,
but the cost of a sphere-sphere collision test grows with the number of spheres (pairs grow with
the product of the counts). Checked numerically: uniform random points of Z are all covered, and
with the radius shrunk by 1 % the rim point at a sub-cylinder boundary (or at an end face) is not.
Excess volume (the union of the spheres minus the cylinder, in cylinder volumes), exactly. The
union is a solid of revolution about the x axis; at each x its cross-section is the disk of the
nearest centre, so the union is k slabs of length s, one per sphere (the lenses where neighbours
overlap counted once), plus the two caps beyond the end faces:

    V = k pi (R^2 s - s^3 / 12) + 2 pi (R^2 (R - s/2) - (R^3 - (s/2)^3) / 3),

and the excess is V / (10 pi r^3) - 1: 16.677, 4.186, 0.7105 and 0.2363 for k = 1, 2, 5, 10.
A Monte-Carlo estimate (uniform points in the union's bounding box) checks it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.integrate import quad  # noqa: E402
from scipy.spatial import cKDTree  # noqa: E402

import cli  # noqa: E402
import print_size  # noqa: E402
from exercises.bounds import Bound  # noqa: E402
from outputs import figure_saved, write_json  # noqa: E402
from twoD import checks  # noqa: E402

LENGTH = 10.0  # cylinder length in units of its radius r
PRINT_WIDTH = 0.62  # of the text width: the figure is drawn at its print size
SPHERE_COUNTS = (1, 2, 5, 10)
CYLINDER_VOLUME = np.pi * LENGTH  # pi r^2 * 10 r, in units of r^3


def _check_count(k) -> int:
    if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k < 1:
        raise ValueError(f"number of spheres k must be an integer >= 1, got {k!r}")
    return int(k)


def cover(k: int) -> tuple[np.ndarray, float]:
    """Centres and radius of the optimal cover of the cylinder by ``k`` equal spheres.

    Returns
    -------
    centres : ndarray, shape (k, 3)
        Sphere centres in units of r, on the x axis at the middles of the k sub-cylinders.
    radius : float
        ``sqrt(1 + (5 / k)^2)``, in units of r.
    """
    k = _check_count(k)
    s = LENGTH / k
    centres = np.zeros((k, 3))
    centres[:, 0] = (np.arange(k) + 0.5) * s
    return centres, float(np.hypot(1.0, s / 2))


def covered(points: np.ndarray, centres: np.ndarray, radius: float, rtol: float = 1e-12):
    """Which points lie in the union of the spheres.

    Parameters
    ----------
    points : ndarray, shape (N, 3)
        Points in units of r.
    centres : ndarray, shape (k, 3)
        Sphere centres in units of r.
    radius : float
        Common sphere radius in units of r.
    rtol : float
        Relative slack for points exactly on a sphere (rounding): boundary points count as inside.

    Returns
    -------
    ndarray of bool, shape (N,)
        True where some centre is within ``radius * (1 + rtol)``.
    """
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or points.shape[1] != 3:
        raise ValueError(f"points must have shape (N, 3), got {points.shape}")
    nearest, _ = cKDTree(np.asarray(centres, dtype=float)).query(points)
    return nearest <= radius * (1.0 + rtol)


def sample_cylinder(n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` points uniform in the solid cylinder (radius 1, x from 0 to 10), shape (n, 3)."""
    x = rng.uniform(0.0, LENGTH, n)
    rho = np.sqrt(rng.uniform(0.0, 1.0, n))  # area element rho d rho: uniform in the disk
    t = rng.uniform(0.0, 2 * np.pi, n)
    return np.column_stack([x, rho * np.cos(t), rho * np.sin(t)])


def rim_points(k: int, angles: int = 16) -> np.ndarray:
    """Rim points (radius 1) on every sub-cylinder boundary x = i * 10 / k, i = 0..k; (M, 3)."""
    x = np.linspace(0.0, LENGTH, _check_count(k) + 1)
    t = np.linspace(0.0, 2 * np.pi, angles, endpoint=False)
    xx, tt = np.meshgrid(x, t, indexing="ij")
    return np.column_stack([xx.ravel(), np.cos(tt.ravel()), np.sin(tt.ravel())])


def lateral_area(rho: float, radius: float) -> float:
    """Area of the unit-radius cylinder surface inside a ball, in units of r^2.

    Parameters
    ----------
    rho : float
        Distance of the ball's centre from the cylinder axis, units of r.
    radius : float
        Ball radius, units of r.
    """
    if rho == 0:
        return 4 * np.pi * np.sqrt(max(radius**2 - 1.0, 0.0))
    c = (rho**2 + 1.0 - radius**2) / (2 * rho)  # cos t where the radicand vanishes
    if c >= 1:
        return 0.0
    upper = np.pi if c <= -1 else float(np.arccos(c))

    def band(t):
        return 2 * np.sqrt(max(0.0, radius**2 - 1.0 - rho**2 + 2 * rho * np.cos(t)))

    return 2 * quad(band, 0.0, upper, limit=200)[0]


def max_lateral_area_ratio(k: int, grid: int = 501) -> float:
    """max of A(rho, R_k) / A(0, R_k) over R_k - 1 <= rho <= R_k + 1, sampled on ``grid`` points.

    Below 1 means no off-axis sphere of radius R_k covers as much of the lateral surface as the
    on-axis one; rho <= R_k - 1 is settled by Jensen's inequality (module docstring) and
    rho >= R_k + 1 covers nothing.
    """
    _, radius = cover(k)
    rhos = np.linspace(max(radius - 1.0, 0.0), radius + 1.0, grid)
    return max(lateral_area(p, radius) for p in rhos) / lateral_area(0.0, radius)


def union_volume_exact(k: int) -> float:
    """Exact volume of the union of the optimal k spheres, in units of r^3 (solid of revolution:
    k slabs pi (R^2 s - s^3 / 12), lenses counted once, plus two end caps; module docstring)."""
    _, radius = cover(k)
    s = LENGTH / _check_count(k)
    h = s / 2
    pieces = k * np.pi * (radius**2 * s - s**3 / 12)  # each sphere over its own band
    cap = np.pi * (radius**2 * (radius - h) - (radius**3 - h**3) / 3)  # beyond each end face
    return float(pieces + 2 * cap)


def excess_volume_monte_carlo(
    centres: np.ndarray, radius: float, n: int, rng: np.random.Generator
) -> tuple[float, float]:
    """Volume of the union outside the cylinder, relative to the cylinder, by Monte Carlo.

    Samples ``n`` points uniformly in the union's bounding box. Returns the ratio and its standard
    error.
    """
    lo = np.array([centres[:, 0].min() - radius, -radius, -radius])
    hi = np.array([centres[:, 0].max() + radius, radius, radius])
    p = rng.uniform(lo, hi, size=(n, 3))
    inside_cylinder = (p[:, 0] >= 0) & (p[:, 0] <= LENGTH) & (p[:, 1] ** 2 + p[:, 2] ** 2 <= 1.0)
    hit = covered(p, centres, radius, rtol=0.0) & ~inside_cylinder
    box = float(np.prod(hi - lo))
    f = hit.mean()
    return box * f / CYLINDER_VOLUME, box * np.sqrt(f * (1 - f) / n) / CYLINDER_VOLUME


@dataclass
class CoverResult:
    """The cover by k spheres and its numerical checks; lengths in units of r."""

    k: int
    centres: np.ndarray
    radius: float
    excess_volume_ratio: float
    excess_volume_ratio_stderr: float
    excess_volume_ratio_exact: float
    n_points_checked: int
    all_covered: bool
    shrunk_uncovered_random: int
    shrunk_uncovered_rim: bool
    max_lateral_area_ratio: float


@dataclass
class SphereCoverStudy:
    """The covers, one per k in the order asked, and the seed of their checks."""

    covers: list[CoverResult]
    seed: int


def compute(
    counts=SPHERE_COUNTS, n_points: int = 100_000, n_volume: int = 400_000, seed: int = 0
) -> SphereCoverStudy:
    """Build the cover for each k and verify it.

    Parameters
    ----------
    counts : sequence of int
        Numbers of spheres k.
    n_points : int
        Random points of the cylinder checked for coverage (at the radius and 1 % smaller).
    n_volume : int
        Monte-Carlo samples for the excess volume of each cover.
    seed : int
        Seed of the generator shared by all checks.
    """
    n_points = checks.positive_int(n_points, "n_points")
    n_volume = checks.positive_int(n_volume, "n_volume")
    seed = checks.integer(seed, "seed", minimum=0)
    rng = np.random.default_rng(seed)
    results = []
    for k in counts:
        centres, radius = cover(k)
        points = sample_cylinder(n_points, rng)
        rim = rim_points(k)
        ratio, stderr = excess_volume_monte_carlo(centres, radius, n_volume, rng)
        results.append(
            CoverResult(
                k=int(k),
                centres=centres,
                radius=radius,
                excess_volume_ratio=ratio,
                excess_volume_ratio_stderr=stderr,
                excess_volume_ratio_exact=union_volume_exact(k) / CYLINDER_VOLUME - 1.0,
                n_points_checked=n_points + len(rim),
                all_covered=bool(
                    covered(points, centres, radius).all() and covered(rim, centres, radius).all()
                ),
                shrunk_uncovered_random=int((~covered(points, centres, 0.99 * radius)).sum()),
                shrunk_uncovered_rim=bool(not covered(rim, centres, 0.99 * radius).all()),
                max_lateral_area_ratio=max_lateral_area_ratio(k),
            )
        )
    return SphereCoverStudy(results, int(seed))


def draw(study: SphereCoverStudy, out_dir) -> list[Path]:
    """sphere_cover.png in ``out_dir``: a side view (plane y = 0) of each cover, the cylinder's
    section and the spheres' great circles; drawn at its print size (``PRINT_WIDTH`` of the
    text width)."""
    path = Path(out_dir) / "sphere_cover.png"
    covers = study.covers
    rows = [covers[i : i + 2] for i in range(0, len(covers), 2)]
    # Each row as tall as its largest sphere: every panel at one scale.
    heights = [2 * max(res.radius for res in row) + 0.6 for row in rows]
    with plt.rc_context(print_size.RC):
        width = print_size.width(PRINT_WIDTH)
        panel = (width - 0.9) / 2 / (LENGTH + 1.6)  # inches per unit of r
        fig, axes = plt.subplots(
            len(rows),
            2,
            figsize=(width, panel * sum(heights) + 0.75 * len(rows) + 0.3),
            gridspec_kw={"height_ratios": heights},
            squeeze=False,
            layout="constrained",
        )
        with figure_saved(fig, path, dpi=200):
            _draw_covers(fig, axes, covers)
    return [path]


def _draw_covers(fig, axes, results: list[CoverResult]) -> None:
    for ax, res in zip(axes.ravel(), results, strict=False):
        ax.add_patch(plt.Rectangle((0, -1), LENGTH, 2, color="tab:gray", alpha=0.5, lw=0))
        for c in res.centres:
            ax.add_patch(plt.Circle((c[0], c[2]), res.radius, fill=False, color="tab:blue"))
            ax.plot(c[0], c[2], "+", color="tab:blue", ms=4)
        ax.set_xlim(-0.8, LENGTH + 0.8)
        ax.set_ylim(-res.radius - 0.3, res.radius + 0.3)
        ax.set_aspect("equal")
        ax.set_title(
            f"k = {res.k}: R = {res.radius:.3f} r\n"
            f"excess {res.excess_volume_ratio_exact:.3g} $V_{{cyl}}$"
        )
        ax.set_xlabel("x / r")
        ax.set_ylabel("z / r")
    for ax in axes.ravel()[len(results) :]:
        ax.set_visible(False)
    fig.suptitle("k equal spheres around a cylinder (radius r, length 10 r)")


def to_json(study: SphereCoverStudy) -> dict:
    """The covers as the JSON object the writeup quotes, keyed by k; lengths in units of r."""
    return {
        str(res.k): {
            "centres": res.centres.tolist(),
            "radius": res.radius,
            "excess_volume_ratio": res.excess_volume_ratio,
            "excess_volume_ratio_stderr": res.excess_volume_ratio_stderr,
            "excess_volume_ratio_exact": res.excess_volume_ratio_exact,
            "sub_cylinder_length": LENGTH / res.k,
            "n_points_checked": res.n_points_checked,
            "all_covered": res.all_covered,
            "shrunk_1pct_uncovered_random_points": res.shrunk_uncovered_random,
            "shrunk_1pct_rim_point_uncovered": res.shrunk_uncovered_rim,
            "max_lateral_area_ratio": res.max_lateral_area_ratio,
            "seed": study.seed,
        }
        for res in study.covers
    }


def save(study: SphereCoverStudy, out_dir) -> list[Path]:
    """The figure of :func:`draw`, then sphere_cover.json (:func:`to_json`), in ``out_dir``."""
    return [*draw(study, out_dir), write_json(Path(out_dir) / "sphere_cover.json", to_json(study))]


# --- the command line (``exercises.registry``) ----------------------------------------


def arguments(parser, command: str) -> None:
    """The options of ``run.py sphere-cover``."""
    cli.option(parser, "--samples", int, 100_000, "random check points per k")
    cli.option(parser, "--seed", int, 0, "seed of the checks")


BOUNDS = {"sphere-cover": (Bound("check points per cover", 2e6, lambda a: a.samples),)}


def main(args) -> int:
    """Optimal covers of a cylindrical link by k = 1, 2, 5, 10 equal spheres, verified."""
    print(f"sphere cover: k = 1, 2, 5, 10, {args.samples} check points each ...", flush=True)
    study = compute(n_points=args.samples, seed=args.seed)
    cli.done(*save(study, args.out))
    return 0
