"""The UR5e's checks of ``run.py grade`` (sections 5.2.1 to 5.2.4): inputs and references.

The references are this package's exact answers: the sphere model's verdicts
(``threeD.collision``, the same inflation factor as the submission's), the link pairs that can
collide, the spec's local-planner rule (``threeD.edge_checks``, ``exercises.grade_probes``) and,
for sampling, the mechanical limits and the goal bias's binomial law.
"""

from __future__ import annotations

import numpy as np
from scipy import stats

from exercises.grade_checks import Check, answers, budget_note, verdicts
from exercises.grade_probes import MINIMUMS, PROBE_RADIUS, judge_probes, probes
from exercises.grade_sandbox import Task
from threeD.building_blocks import BuildingBlocks3D
from threeD.collision import SphereCollisionChecker
from threeD.environment import query
from threeD.kinematics import SELF_COLLISION_PAIRS

P_BIAS = 0.2  # goal bias of the sampling check
P_MIN = 1e-4  # the least p-value of the goal share's and the uniformity's tests
COLLISION_CASES = ((0, 1.0), (1, 1.0), (2, 1.0), (3, 1.0), (1, 1.5))  # (env, inflation)
CONF1, CONF2 = query(1)  # the spec's conf1 -> conf2 of 5.2.4, radians


def checks(sizes, wanted, rng_of, progress=None) -> list[Check]:
    """The checks of section 5.2 whose "<section> <name>" ``wanted`` accepts, the inputs of
    each drawn from ``rng_of("<section> <name>")``; ``sizes`` as in ``exercises.grade``;
    ``progress(line)`` hears of the references as they are made."""
    say = progress or (lambda line: None)
    out = []
    for section, name, build in BUILDERS:
        check_id = f"{section} {name}"
        if not wanted(check_id):
            continue
        say(f"references of {check_id}")
        task, inputs, judge, params = build(sizes, rng_of(check_id))
        task = Task(check_id, task, {"budget": sizes.budget, **params}, inputs, sizes.timeout)
        out.append(Check(section, name, task, judge))
    return out


def _sample(sizes, rng):
    """sample: within the limits, the goal with probability P_BIAS, else uniform."""
    goal = CONF2
    limits = BuildingBlocks3D.for_env(0).limits

    def judge(result):
        return _judge_samples(result, goal, limits, sizes.samples)

    return "sample", {"goal": goal}, judge, {"n": sizes.samples, "p_bias": P_BIAS, "seed": 0}


def _collision(env: int, inflation: float):
    """is_in_collision in ``env`` at ``inflation`` against the exact sphere model."""

    def build(sizes, rng):
        q, colliding = _collision_inputs(rng, env, inflation, sizes.collisions)

        def judge(result):
            return verdicts(~colliding, result, "colliding", "free", says_collides=True)

        return "collision", {"q": q}, judge, {"env": env, "inflation": inflation}

    return build


def _pairs(sizes, rng):
    """is_in_collision on configurations colliding through one link pair alone."""
    q, pair_of, found = _pair_inputs(rng, sizes.pair_configs)

    def judge(result):
        return _judge_pairs(result, pair_of, found)

    return "collision", {"q": q}, judge, {"env": 0, "inflation": 1.0}


def _local_verdicts(sizes, rng):
    """local_planner on conf1 -> conf2 in env 1 at each resolution, against the rule's."""
    resolutions = list(sizes.resolutions)
    verdict = {
        m: [
            BuildingBlocks3D.for_env(1, resolution=r, min_configs=m).local_planner(CONF1, CONF2)
            for r in resolutions
        ]
        for m in MINIMUMS
    }

    def judge(result):
        return _judge_local(result, verdict, resolutions)

    params = {"env": 1, "resolutions": resolutions}
    return "local_verdict", {"conf1": CONF1, "conf2": CONF2}, judge, params


def _local_probes(sizes, rng):
    """local_planner's configurations, found by probe obstacles (``grade_probes``)."""
    found = probes(CONF1, CONF2, sizes.resolutions)

    def judge(result):
        return judge_probes(found, answers(result, (), bool))

    inputs = {"conf1": CONF1, "conf2": CONF2, "centres": found["centres"]}
    params = {"resolutions": found["resolutions"].tolist(), "radius": PROBE_RADIUS}
    return "local_probe", inputs, judge, params


def _judge_samples(result: dict, goal, limits, asked: int) -> tuple[bool, str]:
    """Samples (n, 6) within ``limits``, the goal with probability P_BIAS, else uniform."""
    got = answers(result, (6,))
    n = len(got)
    inside = np.all((got >= limits[:, 0]) & (got <= limits[:, 1]), axis=1)
    is_goal = np.all(np.abs(got - goal) <= 1e-12, axis=1)
    share = stats.binomtest(int(is_goal.sum()), n, P_BIAS).pvalue
    rest = got[~is_goal]
    uniform = (
        min(
            (
                stats.kstest(rest[:, j], "uniform", args=(lo, hi - lo)).pvalue
                for j, (lo, hi) in enumerate(limits)
            ),
            default=0.0,
        )
        if len(rest) > 1
        else 0.0
    )
    figure = (
        f"{int(inside.sum()):,} of {n:,} within the limits, goal {is_goal.mean():.1%} "
        f"(p_bias {P_BIAS:.0%}; binomial p {share:.2g}), uniform per joint (least KS p "
        f"{uniform:.2g})" + budget_note(result, asked)
    )
    return bool(inside.all()) and share >= P_MIN and uniform >= P_MIN, figure


def _collision_inputs(rng, env: int, inflation: float, count: int):
    """``count`` uniform configurations and, with obstacles, half as many more that collide
    with the obstacles only; and which collide (this package's exact model)."""
    bb = BuildingBlocks3D.for_env(env, inflation)
    q = rng.uniform(-np.pi, np.pi, (count, 6))
    if len(bb.env.obstacles):
        pool = rng.uniform(-np.pi, np.pi, (20 * count, 6))
        hit = bb.is_in_collision(pool)
        pool = pool[hit]
        pool = pool[~BuildingBlocks3D.for_env(0, inflation).is_in_collision(pool)]
        q = np.concatenate([q, pool[: count // 2]])
        q = q[rng.permutation(len(q))]
    return q, np.asarray(bb.is_in_collision(q))


def _pair_inputs(rng, per_pair: int):
    """Configurations in env 0 that collide through one link pair and nothing else (no other
    pair, not the floor), up to ``per_pair`` for each pair; the pair of each; the pairs found."""
    bb = BuildingBlocks3D.for_env(0)
    floor = SphereCollisionChecker(bb.transform, bb.env, [])
    single = [SphereCollisionChecker(bb.transform, bb.env, [p]) for p in SELF_COLLISION_PAIRS]

    def which(q):
        on_floor = floor.collide(q)
        hits = np.array([c.collide(q) & ~on_floor for c in single])  # (pairs, N)
        return hits, hits.sum(axis=0) == 1

    pool = rng.uniform(-np.pi, np.pi, (max(5000, 1000 * per_pair), 6))
    hits, alone = which(pool)
    # Configurations where a pair collides with others too: the last two joints drawn again
    # often leave that pair alone.
    more = np.repeat(pool[hits.any(axis=0)][: 500 * per_pair], 5, axis=0)
    more[:, 4:] = rng.uniform(-np.pi, np.pi, (len(more), 2))
    hits2, alone2 = which(more)
    q, pair_of = [], []
    for i in range(len(SELF_COLLISION_PAIRS)):
        rows = np.concatenate([pool[hits[i] & alone], more[hits2[i] & alone2]])[:per_pair]
        q.append(rows)
        pair_of += [i] * len(rows)
    found = sorted(set(pair_of))
    return np.concatenate(q), np.array(pair_of), found


def _judge_pairs(result: dict, pair_of, found) -> tuple[bool, str]:
    """Every configuration of ``_pair_inputs`` collides: which pairs were called free."""
    got = answers(result, (), bool)
    names = ["-".join(n.removesuffix("_link") for n in p) for p in SELF_COLLISION_PAIRS]
    missed = sorted({int(p) for p in pair_of[: len(got)][~got]})
    absent = [names[i] for i in range(len(names)) if i not in found]
    note = f"; not found alone: {', '.join(absent)}" if absent else ""
    if missed:
        shown = ", ".join(
            f"{names[i]} ({int(np.sum(~got & (pair_of[: len(got)] == i)))} of "
            f"{int(np.sum(pair_of[: len(got)] == i))})"
            for i in missed
        )
        return False, f"collisions through one pair called free: {shown}{note}"
    per = np.bincount(pair_of)[found]
    each = f"{per.min()}" if per.min() == per.max() else f"{per.min()} to {per.max()}"
    return True, f"{len(found)} pairs found, each colliding alone in {each} configurations{note}"


def _judge_local(result: dict, verdict: dict, resolutions) -> tuple[bool, str]:
    """local_planner's verdicts on conf1 -> conf2 in env 1 against the rule's, per minimum."""
    got = answers(result, (), bool).tolist()
    valid = [f"{r:g}" for r, v in zip(resolutions, got, strict=True) if v]
    shown = (
        f"valid at {', '.join(valid)} rad, invalid at the {len(got) - len(valid)} others"
        if valid
        else f"invalid at all {len(got)} resolutions"
    )
    matching = [m for m in MINIMUMS if got == list(verdict[m])]
    if matching:
        return True, f"the rule's with minimum {' or '.join(map(str, matching))}: {shown}"
    m = max(MINIMUMS, key=lambda m: sum(a == b for a, b in zip(got, verdict[m], strict=True)))
    i = next(i for i, (a, b) in enumerate(zip(got, verdict[m], strict=True)) if a != b)
    return False, (
        f"at resolution {resolutions[i]:g} rad {'valid' if got[i] else 'invalid'}, the rule "
        f"(minimum {m}) says {'valid' if verdict[m][i] else 'invalid'}; {shown}"
    )


# The checks in order: section, name, and the function making the task's name, inputs, judge
# and parameters from (sizes, a random generator).
BUILDERS = (
    ("5.2.1", "sample", _sample),
    *(
        ("5.2.2-3", f"is_in_collision (env {env}, inflation {f:g})", _collision(env, f))
        for env, f in COLLISION_CASES
    ),
    ("5.2.3", "self-collision pairs", _pairs),
    ("5.2.4", "local_planner verdicts (env 1)", _local_verdicts),
    ("5.2.4", "local_planner configurations", _local_probes),
)
