"""The planar arm's checks of ``run.py grade`` (sections 4.2 and 4.3): inputs and references.

Each check is a ``Check``: the task the submission's child runs on inputs made here, and a judge
that compares its answers with this package's exact answers on the same inputs (forward
kinematics, the orientation tests of ``twoD.segments`` behind ``validate_robot`` and
``config_validity_checker``, certified edges, ``twoD.shortcut.densely_valid`` for paths). A
collision checker must have no false negatives (invalid called valid); false positives are
allowed up to ``grade_checks.FP_SHARE`` of the free inputs.
"""

from __future__ import annotations

import math

import numpy as np

from exercises.grade_checks import TOL, Check, numbers, verdicts
from exercises.grade_sandbox import Task
from twoD.building_blocks import BuildingBlocks2D
from twoD.shortcut import densely_valid

START = np.array([0.78, -0.78, 0.0, 0.0])  # the spec's query of section 4.3, radians
GOAL = np.array([0.8, 0.8, 0.3, 0.5])
DENSE_STEP = 0.002  # radians between configurations of the dense re-check of a path
EDGE_STRETCH = 0.2  # radians: a colliding edge of the check collides over at least this much

# Forward kinematics worked out by hand: link ends (4, 2) of configurations [rad].
KNOWN_FK = [
    ([0, 0, 0, 0], [[80, 0], [150, 0], [190, 0], [230, 0]]),
    ([math.pi / 2, 0, 0, 0], [[0, 80], [0, 150], [0, 190], [0, 230]]),
    ([0, math.pi / 2, 0, 0], [[80, 0], [80, 70], [80, 110], [80, 150]]),
    ([0, 0, math.pi / 2, -math.pi / 2], [[80, 0], [150, 0], [150, 40], [190, 40]]),
    (
        [math.pi / 2, -math.pi / 2, math.pi / 2, -math.pi / 2],
        [[0, 80], [70, 80], [70, 120], [110, 120]],
    ),
]

# Arms (5, 2), base first, whose non-adjacent links touch exactly, in integer coordinates:
# link 4 ends on link 2 (a T), and links 2 and 4 overlap on one line (folded at joint 3).
TOUCHING = [
    [[0, 0], [80, 0], [80, 70], [56, 38], [80, 6]],
    [[0, 0], [80, 0], [150, 0], [110, 0], [70, 0]],
]


def touching_arms() -> np.ndarray:
    """``TOUCHING`` under the 8 symmetries of the square (exact in integers): (16, 5, 2)."""
    arms = np.array(TOUCHING, dtype=float)
    out = []
    for mirror in (1.0, -1.0):
        a = arms * [1.0, mirror]
        for _ in range(4):
            out.append(a)
            a = np.stack([-a[..., 1], a[..., 0]], axis=-1)
    return np.concatenate(out)


def _in_map(bb: BuildingBlocks2D, q: np.ndarray) -> np.ndarray:
    """(N,) True where every joint of the configurations q (N, 4) lies in the map."""
    joints = bb.compute_forward_kinematics(q).reshape(-1, 2)
    return np.all(bb.env.contains_points(joints).reshape(len(q), 4), axis=1)


def checks(sizes, bb: BuildingBlocks2D, map_path: str, wanted, rng_of) -> list[Check]:
    """The checks of sections 4.2 and 4.3 on the map ``map_path`` (``bb`` is this package's
    arm on it) whose "<section> <name>" ``wanted`` accepts, the inputs of each drawn from
    ``rng_of("<section> <name>")``; ``sizes`` as in ``exercises.grade``."""
    out = []
    for section, name, build in BUILDERS:
        check_id = f"{section} {name}"
        if not wanted(check_id):
            continue
        task, inputs, judge, params = build(sizes, bb, rng_of(check_id))
        params = {"map": map_path, "budget": sizes.budget, **params}
        timeout = sizes.prm_timeout if task == "prm" else sizes.timeout
        out.append(Check(section, name, Task(check_id, task, params, inputs, timeout), judge))
    return out


def _distance(sizes, bb, rng):
    """compute_distance: the Euclidean joint-space distance of random pairs."""
    a, b = rng.uniform(-np.pi, np.pi, (2, sizes.pairs, 4))
    dist = bb.compute_distance(a, b)
    return "distance", {"a": a, "b": b}, lambda r: numbers(r, dist, "pairs", "rad"), {}


def _fk_known(sizes, bb, rng):
    """compute_forward_kinematics on the configurations worked out by hand."""
    q = np.array([q for q, _ in KNOWN_FK], dtype=float)
    known = np.array([p for _, p in KNOWN_FK], dtype=float)
    what = "configurations worked out by hand"
    return "fk", {"q": q}, lambda r: numbers(r, known, what, "map units"), {}


def _fk_random(sizes, bb, rng):
    """compute_forward_kinematics on random configurations."""
    q = rng.uniform(-np.pi, np.pi, (sizes.configs, 4))
    fk = bb.compute_forward_kinematics(q)
    return "fk", {"q": q}, lambda r: numbers(r, fk, "random configurations", "map units"), {}


def _validate(sizes, bb, rng):
    """validate_robot: exact self-collision verdicts, the exact contacts first."""
    q = rng.uniform(-np.pi, np.pi, (sizes.positions, 4))
    touching = touching_arms()
    arms = np.concatenate([np.zeros((len(q), 1, 2)), bb.compute_forward_kinematics(q)], axis=1)
    arms = np.concatenate([touching, arms])
    free = np.asarray(bb.validate_robot(arms))
    what = f"self-colliding ({len(touching)} touching exactly)"
    return "validate_robot", {"positions": arms}, lambda r: verdicts(free, r, what, "free"), {}


def _validity(sizes, bb, rng):
    """config_validity_checker: half uniform, half with every joint inside the map."""
    pool = rng.uniform(-np.pi, np.pi, (20 * sizes.validity, 4))
    inside = pool[sizes.validity :][_in_map(bb, pool[sizes.validity :])]
    half = sizes.validity // 2
    q = np.concatenate([pool[:half], inside[: sizes.validity - half]])
    q = q[rng.permutation(len(q))]
    valid = np.asarray(bb.config_validity_checker(q))
    return "validity", {"q": q}, lambda r: verdicts(valid, r, "invalid", "valid"), {}


def _edge_check(sizes, bb, rng):
    """edge_validity_checker: edges between valid ends that collide over a stretch, and
    certified free ones."""
    a, b, colliding = _edges(bb, rng, sizes.edges)

    def judge(result):
        return verdicts(
            ~colliding, result, f"colliding over >= {EDGE_STRETCH} rad", "certified free"
        )

    return "edges", {"a": a, "b": b}, judge, {}


def _prm(sizes, bb, rng):
    """run_PRM on the spec's query, after np.random.seed(0)."""

    def judge(result):
        return _judge_path(bb, result, sizes.prm_n, sizes.prm_k)

    params = {"n": sizes.prm_n, "k": sizes.prm_k, "seed": 0}
    return "prm", {"start": START, "goal": GOAL}, judge, params


def _edges(bb: BuildingBlocks2D, rng, count: int):
    """``count`` edges (a, b) between valid configurations, half colliding over a stretch of at
    least EDGE_STRETCH radians (densely checked), half certified free; and which collide."""
    want = count - count // 2
    found_a, found_b, hit = [], [], []
    have_col = have_free = 0
    for _ in range(200):
        if have_col >= want and have_free >= count - want:
            break
        pool = rng.uniform(-np.pi, np.pi, (40 * count + 400, 4))
        a = pool[bb.config_validity_checker(pool)]
        direction = rng.normal(size=a.shape)
        direction /= np.linalg.norm(direction, axis=1, keepdims=True)
        b = a + direction * rng.uniform(0.3, 1.5, (len(a), 1))
        ok = bb.config_validity_checker(b) & np.all(np.abs(b) <= np.pi, axis=1)
        a, b = a[ok], b[ok]
        t = np.linspace(0.0, 1.0, 401)
        dense = (1 - t)[None, :, None] * a[:, None] + t[None, :, None] * b[:, None]
        bad = ~bb.config_validity_checker(dense.reshape(-1, 4)).reshape(len(a), len(t))
        longest = _longest_run(bad) / (len(t) - 1) * np.linalg.norm(b - a, axis=1)
        col = np.flatnonzero(longest >= EDGE_STRETCH)[: want - have_col]
        free_rows = np.flatnonzero(~bad.any(axis=1))
        free_rows = free_rows[bb.edge_validity_checker(a[free_rows], b[free_rows])]
        free_rows = free_rows[: count - want - have_free]
        for rows, flag in ((col, True), (free_rows, False)):
            found_a.append(a[rows])
            found_b.append(b[rows])
            hit.append(np.full(len(rows), flag))
        have_col += len(col)
        have_free += len(free_rows)
    order = rng.permutation(have_col + have_free)
    a, b, hit = (np.concatenate(x)[order] for x in (found_a, found_b, hit))
    return a, b, hit


def _longest_run(bad: np.ndarray) -> np.ndarray:
    """(N,) length of the longest run of True in each row of ``bad`` (N, M)."""
    longest = np.zeros(len(bad), dtype=int)
    run = np.zeros(len(bad), dtype=int)
    for column in bad.T:
        run = np.where(column, run + 1, 0)
        longest = np.maximum(longest, run)
    return longest


def _judge_path(bb: BuildingBlocks2D, result: dict, n: int, k: int) -> tuple[bool, str]:
    """A path of run_PRM: returned, from START to GOAL, every edge densely free, its cost."""
    asked = f"n = {n}, k = {k}"
    if result.get("path") is None:
        return False, f"no path ({result.get('kind', 'None')}) with {asked}"
    path = np.asarray(result["path"], dtype=float)
    if path.ndim != 2 or path.shape[1] != 4 or len(path) < 2 or not np.all(np.isfinite(path)):
        return False, f"the path is not a list of 4 joint angles per configuration: {path.shape}"
    if not (np.allclose(path[0], START, atol=TOL) and np.allclose(path[-1], GOAL, atol=TOL)):
        return (
            False,
            f"the path runs from {np.round(path[0], 4).tolist()} to "
            f"{np.round(path[-1], 4).tolist()}, not from the start to the goal",
        )
    bad = [i for i in range(len(path) - 1) if not densely_valid(path[i : i + 2], bb, DENSE_STEP)]
    cost = bb.compute_path_cost(path)
    figure = f"{len(path) - 1} edges, cost {cost:.4f} rad ({asked})"
    if bad:
        return (
            False,
            f"{len(bad)} of {len(path) - 1} edges collide (dense re-check at {DENSE_STEP} rad); "
            + figure,
        )
    theirs = result.get("cost")
    if theirs is None or not abs(theirs - cost) <= TOL * max(1.0, cost):
        return False, f"compute_path_cost says {theirs}; {figure}"
    return True, f"every edge free at a {DENSE_STEP} rad re-check; {figure}"


# The checks in order: section, name, and the function making the task's name, inputs, judge
# and parameters from (sizes, this package's arm, a random generator).
BUILDERS = (
    ("4.2", "compute_distance", _distance),
    ("4.2", "compute_forward_kinematics (known)", _fk_known),
    ("4.2", "compute_forward_kinematics (random)", _fk_random),
    ("4.2", "validate_robot", _validate),
    ("4.2", "config_validity_checker", _validity),
    ("4.2", "edge_validity_checker", _edge_check),
    ("4.3", "run_PRM", _prm),
)
