"""Inflation factor study (spec 5.2.5): checking time, false negatives and false positives.

The samples are the course's file random_samples_100k.npy when it lies in threeD/ (or a file
given explicitly, ``load_samples``), else its stand-in, the 100,000 random configurations
``numpy.random.default_rng(0).uniform(-pi, pi, size=(100000, 6))`` (radians), generated on
demand and cached outside version control. For each
inflation factor 1.0, 1.1, ..., 1.8 every sample is checked with the batch collision checker
``BuildingBlocks3D.is_in_collision``; the model at factor 1.0 is the ground truth, so a false
negative is a sample that collides at 1.0 but not at the factor, a false positive one that is free
at 1.0 but collides at the factor. Times cover the checking call only, not building the model.

Why an inflated model can miss collisions the finer one finds. Inflating does not simply grow
each sphere of the factor-1.0 model. A segment of length L covered by spheres of radius f r gets
max(ceil(L / (f r)) + 1, 3) of them, evenly spaced from one end to the other, so a larger radius
means fewer spheres whose centres sit at different places. Between two neighbouring centres a
distance h apart the union of the spheres is only sqrt((f r)^2 - (h / 2)^2) thick, which can be
less than r, while a sphere of the finer model may be centred exactly there and reach r from the
axis. Example: the upper arm's x segment (L = 0.425 m, r = 0.05 m) has 10 spheres at factor 1.0
and 9 at factor 1.1 (spacing 0.0531 m); the fine sphere centred 0.1889 m along the segment lies
0.0236 m from the nearest coarse centre, where the coarse union is
sqrt(0.055^2 - 0.0236^2) = 0.0497 m thick, less than the fine sphere's 0.05 m. An obstacle or
another link touching that part of the fine sphere collides in the fine model and not in the
inflated one. Hence false negatives need not be zero, nor fall monotonically with the factor,
even though inflation mostly adds false positives; they are rare, because such a contact needs an
obstacle or link within a fraction of a millimetre of a thin spot (the JSON holds the counts).
Only an inflated model whose union contains the finer one's would be free of them.
"""

from __future__ import annotations

import hashlib
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from outputs import atomic_path, figure_saved, write_json, write_text  # noqa: E402
from twoD import checks  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
CACHE = ROOT / ".cache" / "random_samples_100k.npy"
# Where the course's study template looks for the course's samples, under either spelling.
COURSE_SAMPLES = tuple(
    ROOT / "threeD" / name for name in ("random_samples_100k.npy", "random_samples_100K.npy")
)
STAND_IN = "stand-in: numpy.random.default_rng(0).uniform(-pi, pi, size=(100000, 6))"
N_SAMPLES = 100_000
# Most configurations read from a samples file (48 MB of float64).
MAX_SAMPLE_ROWS = 1_000_000
SAMPLE_SEED = 0
FACTORS = tuple(round(1.0 + 0.1 * i, 1) for i in range(9))
ENVS = (0, 1)
TOOL_LENGTH = 0.135  # metres, the gripper


def generate_samples(n: int = N_SAMPLES) -> np.ndarray:
    """The homework's random configurations ``default_rng(0).uniform(-pi, pi, (n, 6))``, radians."""
    return np.random.default_rng(SAMPLE_SEED).uniform(-np.pi, np.pi, size=(n, 6))


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def random_samples(n: int = N_SAMPLES, cache: str | Path | None = CACHE) -> np.ndarray:
    """The first ``n`` of the 100,000 random samples, shape (n, 6), radians.

    The full set is read from ``cache`` (a .npy file) when it holds it, otherwise generated and
    written there atomically, with the SHA-256 of the whole file beside it (``<cache>.sha256``).
    A cache whose checksum is missing or differs (a damaged row anywhere), or that does not hold
    the (100000, 6) floats, is replaced. ``cache=None`` generates without caching.
    """
    n = checks.integer(n, "number of samples", 1, f"an integer in [1, {N_SAMPLES}]")
    if n > N_SAMPLES:
        raise ValueError(f"number of samples must be an integer in [1, {N_SAMPLES}], got {n!r}")
    if cache is None:
        return generate_samples()[:n]
    cache = Path(cache)
    checksum = cache.with_name(cache.name + ".sha256")
    samples = None
    try:
        if cache.is_file() and checksum.read_text().strip() == _digest(cache):
            samples = np.load(cache, allow_pickle=False)
    except (OSError, ValueError):
        samples = None
    if samples is None or samples.shape != (N_SAMPLES, 6) or samples.dtype != np.float64:
        samples = generate_samples()
        with atomic_path(cache) as tmp:
            np.save(tmp, samples)
        write_text(checksum, _digest(cache) + "\n")
    return samples[:n]


_EXPECTED = "expected a .npy file holding an (N, 6) array of finite floats (joint angles, radians)"


def load_samples(path) -> np.ndarray:
    """The configurations of a samples file such as the course's random_samples_100k.npy.

    Parameters
    ----------
    path : path-like
        A .npy file holding an (N, 6) float array, N >= 1, of joint angles in radians.

    Returns
    -------
    ndarray, shape (N, 6), float

    Raises
    ------
    FileNotFoundError
        If there is no such file.
    ValueError
        In one line naming the file and what was expected, if the file is not a plain .npy
        array (pickled objects are never loaded), or its dtype, shape or values are wrong.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"samples file {path} not found ({_EXPECTED})")
    with path.open("rb") as handle:
        magic = handle.read(6)
    if magic != b"\x93NUMPY":  # what np.save writes first; anything else would be unpickled
        what = "an .npz archive" if magic.startswith(b"PK") else "not a .npy file"
        raise ValueError(f"samples file {path} is {what}; {_EXPECTED}")
    try:
        # Mapped, not read: the header's shape and type are checked before the data is loaded.
        data = np.load(path, allow_pickle=False, mmap_mode="r")
    except ValueError as exc:
        what = (
            "holds Python objects (pickled data)" if "object" in str(exc).lower() else "is damaged"
        )
        raise ValueError(f"samples file {path} {what}; {_EXPECTED}") from None
    except (OSError, EOFError):
        raise ValueError(f"samples file {path} is damaged; {_EXPECTED}") from None
    if not np.issubdtype(data.dtype, np.floating):
        raise ValueError(f"samples file {path} holds {data.dtype} values; {_EXPECTED}")
    if data.ndim != 2 or data.shape[1] != 6 or len(data) == 0:
        raise ValueError(f"samples file {path} holds an array of shape {data.shape}; {_EXPECTED}")
    if len(data) > MAX_SAMPLE_ROWS:
        raise ValueError(
            f"samples file {path} holds {len(data):,} configurations; at most {MAX_SAMPLE_ROWS:,}"
        )
    try:
        data = np.array(data, dtype=float)
    except (OSError, ValueError):  # shorter than its header says
        raise ValueError(f"samples file {path} is damaged; {_EXPECTED}") from None
    bad = np.flatnonzero(~np.all(np.isfinite(data), axis=1))
    if len(bad):
        raise ValueError(f"samples file {path} has a non-finite value in row {bad[0]}; {_EXPECTED}")
    return data


def study_samples(n=None, samples_file=None, course_files=COURSE_SAMPLES):
    """The samples of the study and a line saying where they come from.

    ``samples_file`` when given, else the first of ``course_files`` that exists (the course's
    random_samples_100k.npy in threeD/), else the stand-in ``random_samples``; of them the first
    ``n`` (default all).

    Returns
    -------
    samples : ndarray, shape (n, 6)
        Joint angles, radians.
    source : str
        "file <path>" or ``STAND_IN``.
    """
    path = samples_file or next((f for f in course_files if Path(f).is_file()), None)
    if path is None:
        return random_samples(N_SAMPLES if n is None else n), STAND_IN
    samples = load_samples(path)
    if n is not None:
        if (
            isinstance(n, bool)
            or not isinstance(n, (int, np.integer))
            or not 1 <= n <= len(samples)
        ):
            raise ValueError(
                f"number of samples must be an integer in [1, {len(samples)}] (the rows of "
                f"{path}), got {n!r}"
            )
        samples = samples[:n]
    return samples, f"file {path}"


def describe_samples(samples: np.ndarray, source: str) -> str:
    """One line saying how many samples the study uses and where they come from."""
    where = source
    if source == STAND_IN:
        where += f" (the course's random_samples_100k.npy is not in {COURSE_SAMPLES[0].parent})"
    return f"{len(samples)} samples, {where}"


def make_checker(env_idx: int, factor: float):
    """The UR5e's ``BuildingBlocks3D``, spheres inflated by ``factor``, in env ``env_idx``."""
    from threeD.building_blocks import BuildingBlocks3D

    return BuildingBlocks3D.for_env(env_idx, factor, TOOL_LENGTH)


def spheres_per_link(factor: float) -> dict[str, int]:
    """Number of spheres of each link at ``factor``: the model changes shape, not only size."""
    from threeD.kinematics import Transform, UR5e_PARAMS

    local = Transform(UR5e_PARAMS(inflation_factor=factor, tool_length=TOOL_LENGTH))
    return {link: len(centres) for link, centres in local.local_sphere_coords.items()}


@dataclass
class EnvStudy:
    """Results for one environment; arrays are indexed like ``factor``."""

    env_idx: int
    factor: np.ndarray
    time_s: np.ndarray
    in_collision: np.ndarray
    false_negatives: np.ndarray
    false_positives: np.ndarray


@dataclass
class InflationStudy:
    """The whole study: one :class:`EnvStudy` per environment, the sample count, total time,
    spheres per link per factor and where the samples came from."""

    envs: list[EnvStudy]
    n_samples: int
    total_time_s: float
    spheres: dict = field(default_factory=dict)
    samples_source: str = STAND_IN


def compare(truth: np.ndarray, hit: np.ndarray) -> tuple[int, int]:
    """False negatives (truth and not hit) and false positives (hit and not truth), as counts."""
    return int(np.count_nonzero(truth & ~hit)), int(np.count_nonzero(hit & ~truth))


def study_env(
    env_idx: int,
    samples: np.ndarray,
    factors=FACTORS,
    progress: Callable[[str], None] | None = None,
) -> EnvStudy:
    """Check ``samples`` (N, 6) [rad] at every factor in ``env_idx``; factor 1.0 is the truth."""
    factors = np.asarray(factors, dtype=float)
    if factors.size == 0 or not np.isclose(factors[0], 1.0):
        raise ValueError(f"factors must start with the ground truth 1.0, got {factors.tolist()}")
    if np.any(factors <= 0):
        raise ValueError(f"inflation factors must be positive, got {factors.tolist()}")
    times, counts, fns, fps = [], [], [], []
    truth = None
    for f in factors:
        checker = make_checker(env_idx, float(f))
        checker.is_in_collision(samples[:8])  # first call: allocations outside the timing
        start = time.perf_counter()
        hit = checker.is_in_collision(samples)
        times.append(time.perf_counter() - start)
        if truth is None:
            truth = hit
        fn, fp = compare(truth, hit)
        counts.append(int(np.count_nonzero(hit)))
        fns.append(fn)
        fps.append(fp)
        if progress:
            progress(
                f"env {env_idx}, factor {f:.1f}: {times[-1]:.2f} s, {counts[-1]} in collision, "
                f"{fn} false negatives, {fp} false positives"
            )
    return EnvStudy(
        env_idx=int(env_idx),
        factor=factors,
        time_s=np.array(times),
        in_collision=np.array(counts),
        false_negatives=np.array(fns),
        false_positives=np.array(fps),
    )


def compute(
    samples: np.ndarray,
    envs=ENVS,
    factors=FACTORS,
    progress: Callable[[str], None] | None = None,
    samples_source: str = STAND_IN,
) -> InflationStudy:
    """Run :func:`study_env` for each environment on the same samples (N, 6), radians.

    ``samples_source`` says where the samples came from (``study_samples``); it goes into the
    JSON.
    """
    samples = np.asarray(samples, dtype=float)
    if samples.ndim != 2 or samples.shape[1] != 6 or len(samples) == 0:
        raise ValueError(f"samples must have shape (N, 6) with N >= 1, got {samples.shape}")
    start = time.perf_counter()
    results = [study_env(e, samples, factors, progress) for e in envs]
    return InflationStudy(
        envs=results,
        n_samples=len(samples),
        total_time_s=time.perf_counter() - start,
        spheres={f"{f:.1f}": spheres_per_link(float(f)) for f in factors},
        samples_source=samples_source,
    )


def draw(study: InflationStudy, out_dir) -> list[Path]:
    """inflation_study.png in ``out_dir``: per environment, the checking time (left axis), false
    negatives and false positives (right)."""
    path = Path(out_dir) / "inflation_study.png"
    fig, axes = plt.subplots(1, len(study.envs), figsize=(6.2 * len(study.envs), 4.4))
    with figure_saved(fig, path, dpi=150):
        for ax, env in zip(np.atleast_1d(axes), study.envs, strict=True):
            ax.plot(env.factor, env.time_s, "o-", color="tab:blue", label="time")
            ax.set_xlabel("inflation factor (sphere radius / minimum radius)")
            ax.set_ylabel(f"time to check {study.n_samples} samples (s)", color="tab:blue")
            ax.set_ylim(0, 1.15 * env.time_s.max())
            fn_ax = ax.twinx()
            fn_ax.plot(
                env.factor, env.false_negatives, "s-", color="tab:red", label="false negatives"
            )
            fn_ax.set_ylabel("false negatives", color="tab:red")
            fn_ax.set_ylim(0, max(1, env.false_negatives.max()) * 1.15)
            fn_ax.yaxis.set_major_locator(MaxNLocator(integer=True))
            fp_ax = ax.twinx()
            fp_ax.spines["right"].set_position(("outward", 55))
            fp_ax.plot(
                env.factor, env.false_positives, "^--", color="tab:green", label="false positives"
            )
            fp_ax.set_ylabel("false positives", color="tab:green")
            fp_ax.set_ylim(0, max(1, env.false_positives.max()) * 1.15)
            handles = [a.get_lines()[0] for a in (ax, fn_ax, fp_ax)]
            ax.legend(handles, [h.get_label() for h in handles], loc="upper left", fontsize=8)
            ax.set_title(f"environment {env.env_idx}: factor 1.0 is the ground truth")
            ax.grid(alpha=0.3)
        fig.tight_layout()
    return [path]


def analyse(env: EnvStudy, study: InflationStudy) -> dict:
    """What the writeup states of one environment: totals and extremes of the counts, the time's
    range, collision and false-positive shares, the first factor at which every sample collides
    (None if none), the spheres of the model per factor, and the false negatives of all
    environments together.

    Fractions are of the ``n_samples`` samples, except ``false_positives_last_of_free``: the
    false positives at the largest factor over the samples free at factor 1.0.
    """
    n = study.n_samples
    hits, fp = env.in_collision, env.false_positives
    every = [float(f) for f, h in zip(env.factor, hits, strict=True) if h == n]
    return {
        "false_negatives_total": int(np.sum(env.false_negatives)),
        "false_negatives_max": int(np.max(env.false_negatives)),
        "false_positives_max": int(np.max(fp)),
        "time_min_s": float(np.min(env.time_s)),
        "time_max_s": float(np.max(env.time_s)),
        "time_ratio": float(np.max(env.time_s) / np.min(env.time_s)),
        "in_collision_fraction_first": float(hits[0] / n),
        "in_collision_fraction_last": float(hits[-1] / n),
        "false_positives_fraction_last": float(fp[-1] / n),
        "false_positives_last_of_free": float(fp[-1] / max(n - hits[0], 1)),
        "all_collide_from": round(every[0], 10) if every else None,
        "spheres_total": {f: sum(links.values()) for f, links in study.spheres.items()},
        "false_negatives_all_envs": int(sum(np.sum(e.false_negatives) for e in study.envs)),
    }


def to_json(study: InflationStudy) -> dict:
    """The study as the JSON object the writeup quotes, keyed by environment index; each entry's
    ``analysis`` is :func:`analyse`."""
    out = {}
    for env in study.envs:
        out[str(env.env_idx)] = {
            "factor": [round(float(f), 10) for f in env.factor],
            "time_s": env.time_s.tolist(),
            "in_collision": env.in_collision.tolist(),
            "false_negatives": env.false_negatives.tolist(),
            "false_positives": env.false_positives.tolist(),
            "n_samples": study.n_samples,
            "spheres_per_link": study.spheres,
            "total_time_s": study.total_time_s,
            "samples_source": study.samples_source,
            "analysis": analyse(env, study),
        }
    return out


def save(study: InflationStudy, out_dir) -> list[Path]:
    """The figure of :func:`draw`, then inflation_study.json (:func:`to_json`), in ``out_dir``."""
    figures = draw(study, out_dir)
    return [*figures, write_json(Path(out_dir) / "inflation_study.json", to_json(study))]
