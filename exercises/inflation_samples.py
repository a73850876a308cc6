"""The samples of the inflation study (spec 5.2.5): the course's file or its stand-in.

The course's random_samples_100k.npy is used when it lies in threeD/ (or a file given
explicitly, ``load_samples``); otherwise its stand-in, the 100,000 random configurations
``numpy.random.default_rng(0).uniform(-pi, pi, size=(100000, 6))`` (radians), generated on
demand and cached outside version control with a checksum.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np

from outputs import atomic_path, write_text
from twoD import checks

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
    if path.exists() and not path.is_file():
        raise ValueError(f"samples file {path} is not a regular file; {_EXPECTED}")
    if not path.is_file():
        raise FileNotFoundError(f"samples file {path} not found ({_EXPECTED})")
    with path.open("rb") as handle:
        magic = handle.read(6)
        if magic != b"\x93NUMPY":  # what np.save writes first; anything else would be unpickled
            what = "an .npz archive" if magic.startswith(b"PK") else "not a .npy file"
            raise ValueError(f"samples file {path} is {what}; {_EXPECTED}")
        handle.seek(0)
        _check_header(path, handle)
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
    big = np.flatnonzero(np.any(np.abs(data) > checks.MAX_ABS_ANGLE, axis=1))
    if len(big):
        row = data[big[0]]
        value = row[np.argmax(np.abs(row))]
        raise ValueError(
            f"samples file {path}: row {big[0]} holds {value:g}, beyond "
            f"+-{checks.MAX_ABS_ANGLE:g} rad; {_EXPECTED}"
        )
    return data


def _check_header(path: Path, handle) -> None:
    """The shape and type a .npy file's header announces, checked before numpy maps the file
    (which multiplies the shape out and warns of overflow for an absurd one)."""
    try:
        version = np.lib.format.read_magic(handle)
        read = {
            (1, 0): np.lib.format.read_array_header_1_0,
            (2, 0): np.lib.format.read_array_header_2_0,
        }.get(version)
        if read is None:
            return  # a newer format: np.load checks it
        shape, _, dtype = read(handle)
    except (ValueError, OSError, EOFError, SyntaxError):
        raise ValueError(f"samples file {path} is damaged; {_EXPECTED}") from None
    if dtype.hasobject:
        raise ValueError(f"samples file {path} holds Python objects (pickled data); {_EXPECTED}")
    if dtype.kind != "f":
        raise ValueError(f"samples file {path} holds {dtype} values; {_EXPECTED}")
    if len(shape) != 2 or shape[1] != 6 or shape[0] == 0:
        raise ValueError(f"samples file {path} holds an array of shape {shape}; {_EXPECTED}")
    if shape[0] > MAX_SAMPLE_ROWS:
        raise ValueError(
            f"samples file {path} holds an array of shape {shape}: {shape[0]:,} "
            f"configurations, at most {MAX_SAMPLE_ROWS:,}"
        )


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
