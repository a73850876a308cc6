r"""What each result file may hold, checked before any of its values is formatted for the text.

A result file is input: the output folder may hold a stale, damaged or hand-edited one. Every
value the writeup reads is described here, file by file (``SCHEMAS``): its type, for numbers a
finite value in a plausible range (a cost above 0, a fraction in [0, 1], a count a whole
number, ...), for strings one the writeup knows (a k rule, a link of the UR5e, a figure's file
name, ...). ``validate`` walks a file's content against its schema and refuses the first value
that does not fit, in one line naming the file, the key and the value. Keys the writeup does
not read are not looked at.

No TeX from a result file reaches the text unchecked. Names (links, maps, figures, rules) must be
plain words, and the extractors make their TeX. The k rules' labels are the one exception: the
studies write them from the one k-rule table (``twoD.k_rules``, which the report does not
import), and a label is taken only when it is one of the few TeX forms such labels have
(``TEX_LABEL``: math of letters, digits, ``\lceil``, ``\rceil``, ``\ln``, ``\texttt`` and
balanced braces), so that no other control sequence (``\input``, ``\def``, ...) can pass.
"""

from __future__ import annotations

import math
import re
import reprlib
from dataclasses import dataclass

from report.ur5e_values import LINK_NAMES
from report.values import Malformed, Source

_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxlist, _REPR.maxdict, _REPR.maxstring, _REPR.maxlong = 2, 4, 3, 50, 30


def shown(value, limit: int = 80) -> str:
    """``repr(value)`` cut to ``limit`` characters, for a message."""
    text = _REPR.repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _fail(src: Source, where: str, expected: str, value) -> Malformed:
    return Malformed(
        f"{src.file}: {where or 'the file'} must be {expected}, got {shown(value)}; rerun "
        f"`python run.py {src.command}`"
    )


class Kind:
    """A kind of value: ``check`` raises Malformed unless ``value`` is one."""

    def check(self, value, where: str, src: Source) -> None:
        raise NotImplementedError


@dataclass(frozen=True)
class Num(Kind):
    """A JSON number (not a bool), finite, in [lo, hi] (above lo when ``above``), whole when
    ``whole``."""

    lo: float = -math.inf
    hi: float = math.inf
    whole: bool = False
    above: bool = False

    def expected(self) -> str:
        what = "a whole number" if self.whole else "a number"
        low = f"above {self.lo:g}" if self.above else f"at least {self.lo:g}"
        if math.isinf(self.lo) and math.isinf(self.hi):
            return f"{what} (finite)"
        if math.isinf(self.hi):
            return f"{what} {low}"
        if math.isinf(self.lo):
            return f"{what} at most {self.hi:g}"
        if self.above:
            return f"{what} above {self.lo:g} and at most {self.hi:g}"
        return f"{what} in [{self.lo:g}, {self.hi:g}]"

    def check(self, value, where: str, src: Source) -> None:
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
        if ok:
            try:
                x = float(value)
            except OverflowError:
                x = math.inf
            ok = math.isfinite(x) and (x > self.lo if self.above else x >= self.lo)
            ok = ok and x <= self.hi and (not self.whole or x == int(x))
        if not ok:
            raise _fail(src, where, self.expected(), value)


@dataclass(frozen=True)
class Flag(Kind):
    """true or false."""

    def check(self, value, where: str, src: Source) -> None:
        if not isinstance(value, bool):
            raise _fail(src, where, "true or false", value)


@dataclass(frozen=True)
class Text(Kind):
    """A string, one of ``choices`` or matching ``pattern`` whole."""

    choices: tuple[str, ...] = ()
    pattern: str = ""
    what: str = "a string"

    def check(self, value, where: str, src: Source) -> None:
        ok = isinstance(value, str) and (
            value in self.choices if self.choices else re.fullmatch(self.pattern, value)
        )
        if not ok:
            expected = f"one of {list(self.choices)}" if self.choices else self.what
            raise _fail(src, where, expected, value)


# The TeX of a label: these tokens only (control words among a few of math and typewriter).
_TEX_TOKEN = re.compile(r"\\(?:lceil|rceil|ln|log|texttt)(?![A-Za-z])|[A-Za-z0-9 =/*^+,.()$-]|[{}]")


@dataclass(frozen=True)
class TexLabel(Kind):
    r"""A short TeX label such as ``$k=\lceil 10\ln n\rceil$`` or ``\texttt{k17}``: only the
    tokens of ``_TEX_TOKEN``, braces balanced, math shifts paired."""

    def check(self, value, where: str, src: Source) -> None:
        ok = isinstance(value, str) and 0 < len(value) <= 80
        if ok:
            tokens = _TEX_TOKEN.findall(value)
            ok = "".join(tokens) == value and value.count("$") % 2 == 0
            depth = 0
            for token in tokens if ok else ():
                depth += {"{": 1, "}": -1}.get(token, 0)
                ok = ok and depth >= 0
            ok = ok and depth == 0
        if not ok:
            expected = r"a TeX label of letters, digits, $, \lceil, \rceil, \ln, \texttt, {}"
            raise _fail(src, where, expected, value)


@dataclass(frozen=True)
class Each(Kind):
    """A list of at most ``most`` (at least ``least``) values of one kind; ``length`` exactly
    when given."""

    item: object
    least: int = 0
    most: int = 10_000_000
    length: int | None = None

    def check(self, value, where: str, src: Source) -> None:
        if not isinstance(value, list):
            raise _fail(src, where, "a list", value)
        if self.length is not None and len(value) != self.length:
            raise _fail(src, where, f"a list of {self.length}", value)
        if not self.least <= len(value) <= self.most:
            raise _fail(src, where, f"a list of {self.least} to {self.most:,} values", value)
        for i, item in enumerate(value):
            walk(self.item, item, f"{where}[{i}]", src)


@dataclass(frozen=True)
class Keyed(Kind):
    """An object whose keys match ``keys`` (at most ``most`` of them), each value of one kind."""

    item: object
    keys: str
    most: int = 10_000

    def check(self, value, where: str, src: Source) -> None:
        if not isinstance(value, dict) or len(value) > self.most:
            raise _fail(src, where, f"an object of at most {self.most:,} entries", value)
        for key, item in value.items():
            if not re.fullmatch(self.keys, key):
                raise _fail(src, where, f"an object keyed by {self.keys}", key)
            walk(self.item, item, f"{where}.{key}" if where else key, src)


@dataclass(frozen=True)
class Maybe(Kind):
    """``spec``, or one of ``empty`` (null; false where the study writes false for none)."""

    spec: object
    empty: tuple = (None,)

    def check(self, value, where: str, src: Source) -> None:
        if any(value is e for e in self.empty):
            return
        walk(self.spec, value, where, src)


def walk(spec, value, where: str, src: Source) -> None:
    """Check ``value`` against ``spec``: a Kind, or a dict (an object whose listed keys, where
    present, hold their kinds; other keys are not read by the writeup and not looked at)."""
    if isinstance(spec, Kind):
        spec.check(value, where, src)
        return
    if not isinstance(value, dict):
        raise _fail(src, where, "an object", value)
    for key, sub in spec.items():
        if key in value:
            walk(sub, value[key], f"{where}.{key}" if where else key, src)


def validate(src: Source, data) -> None:
    """Refuse ``data`` (the content of ``src.file``) unless every value the writeup reads fits
    its schema; a file without a schema is not checked here.

    Raises
    ------
    Malformed
        One line: the file, the key (``summary[3].runtime_median``), what was expected, the
        value (cut) and the subcommand to rerun.
    """
    if src.file in SCHEMAS:
        walk(SCHEMAS[src.file], data, "", src)


# --- the kinds of the studies' values -------------------------------------------------------------

COUNT = Num(0, 1e12, whole=True)
POSITIVE_COUNT = Num(1, 1e12, whole=True)
SEED = Num(0, 2**64, whole=True)
FRACTION = Num(0, 1)
NONNEGATIVE = Num(0, 1e12)
POSITIVE = Num(0, 1e12, above=True)
SIGNED = Num(-1e12, 1e12)
SECONDS = Num(0, 1e6, above=True)  # a measured time: never 0, at most 11 days
SIGNED_SECONDS = Num(-1e6, 1e6)  # a difference of times
COST = Num(0, 1e4, above=True)  # a path's length in joint space (radians)
ANGLE = Num(-2 * math.pi, 2 * math.pi)  # a joint angle of a path or a snapshot (radians)
DEGREES = Num(-360, 360)
METRES = Num(-100, 100)
MAP_UNITS = Num(-1e9, 1e9)  # twoD.environment.MAX_MAP_SIZE
ENV = Num(0, 3, whole=True)
FACTOR = Num(0, 100, above=True)  # an inflation factor (threeD.ur5e_params.MAX_INFLATION)
RATIO = Num(-1e6, 1e6)

K_RULE = Text(pattern=r"[A-Za-z0-9/]{1,32}", what="a k rule (letters, digits and /)")
KEY = Text(pattern=r"[A-Za-z0-9]{1,32}", what="a macro key (letters and digits)")
TEX_LABEL = TexLabel()
LINK = Text(choices=tuple(LINK_NAMES))
LINK_KEY = "|".join(LINK_NAMES)
PAIR = Each(LINK, length=2)
FIGURE = Text(pattern=r"[A-Za-z0-9_.-]{1,100}\.png", what="a figure's file name (.png)")
FILE_NAME = Text(pattern=r"[A-Za-z0-9_.-]{1,100}", what="a file name")
NAME = Text(pattern=r"[a-z0-9_]{1,40}", what="a name of lower-case letters, digits and _")
FACTOR_KEY = r"\d{1,3}\.\d"
SOURCE = Text(
    pattern=r"stand-in: .{0,300}|file (?:.{0,4000}/)?[A-Za-z0-9_.-]{1,100}",
    what="'stand-in: ...' or 'file <path>' whose name is letters, digits, '_', '.' and '-'",
)

# A repeated time, as exercises.timing.summary writes it.
SUMMARY = {
    "median_s": SECONDS,
    "min_s": SECONDS,
    "max_s": SECONDS,
    "repeats": POSITIVE_COUNT,
    "spread": Num(1, 1e12),
    "steady": Flag(),
    "times_s": Each(SECONDS, least=1),
}
# What a study states of its timing, as exercises.timing.design writes it.
DESIGN = {
    "rule": {
        "min_repeats": POSITIVE_COUNT,
        "max_repeats": POSITIVE_COUNT,
        "budget_s": NONNEGATIVE,
        "steady_ratio": Num(1, 1e6),
    },
    "units": COUNT,
    "rounds": COUNT,
    "runs": COUNT,
    "unsteady": COUNT,
}

SHORTCUT = {
    "cost_before": COST,
    "cost_after": COST,
    "time_s": SECONDS,
    "time": SUMMARY,
    "vertices_before": POSITIVE_COUNT,
    "vertices_after": POSITIVE_COUNT,
    "dense_step_rad": POSITIVE,
    "dense_valid_after": Flag(),
}

TIMED = {"runtime_s": SECONDS, "runtime": SUMMARY}  # a timed run, its median and repeats

# --- the files ------------------------------------------------------------------------------------

BALL_VOLUME = {
    "d": Each(Num(1, 1000, whole=True), least=1),
    "eps": Each(Num(0, 1, above=True)),
    "eta": Keyed(Each(FRACTION), keys=r"[0-9.]{1,10}"),
    "keep": Keyed(Each(FRACTION), keys=r"[0-9.]{1,10}"),
    "warmup": Keyed({"eta": FRACTION, "option": Text(choices=("a", "b", "c", "d"))}, r"\d{1,4}"),
    "monte_carlo": {
        "n_samples_per_d": POSITIVE_COUNT,
        "max_abs_z": NONNEGATIVE,
        "comparisons": COUNT,
    },
    "connection": {
        "n": Each(POSITIVE_COUNT, least=1),
        "gamma_star": Each(POSITIVE),
        "shell_thickness_50": Each(FRACTION),
        "shell_thickness_90": Each(FRACTION),
        "n_for_radius_below_shell_50": Each(Num(0, 1e300)),
        "neighbours_per_log_n_rdisc": Each(NONNEGATIVE),
        "neighbours_per_log_n_knn": Each(NONNEGATIVE),
        "rdisc_over_knn": Each(NONNEGATIVE),
        "prm_star_radius": Keyed(Each(NONNEGATIVE), keys=r"\d{1,13}"),
        "expected_neighbours_at_centre": Keyed(Each(NONNEGATIVE), keys=r"\d{1,13}"),
    },
}

TETHER_RUN = {
    "map": FILE_NAME,
    "obstacles": COUNT,
    "visibility_vertices": COUNT,
    "visibility_edges": COUNT,
    "gh_nodes": COUNT,
    "classes_at_target": COUNT,
    "L": Num(0, 1e9, above=True),
    "visibility_time_s": SECONDS,
    "gh_time_s": SECONDS,
    "query_time_s": SECONDS,
    "timing": Keyed(SUMMARY, keys=r"[a-z]{1,20}"),
    "query": {
        "p_s": Each(MAP_UNITS, length=2),
        "p_t": Each(MAP_UNITS, length=2),
        "w_s": Each(Num(-1e4, 1e4, whole=True), most=1000),
    },
    "start_cable_length": Num(0, 1e9),
    "target_class_lengths": Each(Num(0, 1e9)),
    "reachable": Flag(),
    "reason": Text(pattern=r"[^\n]{0,500}", what="a line of text"),
    "answer_length": Maybe(Num(0, 1e9)),
    "target_word": Maybe(Each(Num(-1e4, 1e4, whole=True), most=1000)),
    "target_cable_length": Maybe(Num(0, 1e9)),
    "retract_vertices": COUNT,
}

TETHER = {
    "example": TETHER_RUN,
    "many": {
        **TETHER_RUN,
        "gh_nodes_by_L": Each(
            {
                "L": Num(0, 1e9, above=True),
                "gh_nodes": COUNT,
                "gh_time_s": SECONDS,
                "gh_time": SUMMARY,
            },
            least=1,
        ),
        "gh_growth": {
            "step_L": POSITIVE,
            "ratio_geomean": NONNEGATIVE,
            "ratio_min": NONNEGATIVE,
            "ratio_max": NONNEGATIVE,
            "log_slope": RATIO,
            "r2": Num(-1e6, 1),
            "doubling_L": RATIO,
            "gh_time_per_node_first_s": SECONDS,
            "gh_time_per_node_last_s": SECONDS,
            "time_grows": Maybe(Each(Flag())),
        },
    },
    "timing": Maybe(DESIGN),
}

ARM = {
    "joints": Each(Each(MAP_UNITS, length=2)),
    "q_rad": Each(ANGLE),
    "valid": Flag(),
    "reasons": Each(Text(choices=("joint limits", "out of bounds", "obstacle", "self-collision"))),
    "file": FIGURE,
}

PRM = {
    "success": Flag(),
    "n": POSITIVE_COUNT,
    "k": POSITIVE_COUNT,
    "k_rule": K_RULE,
    "k_rule_tex": TEX_LABEL,
    "nodes": COUNT,
    "edges": COUNT,
    "seed": SEED,
    "cost": COST,
    **TIMED,
    "path": Each(Each(ANGLE), least=2),
    "shortcut": SHORTCUT,
    "valid_share": {"samples": POSITIVE_COUNT, "share": FRACTION, "stderr": FRACTION},
}

POINT = {"rule": K_RULE, "n": POSITIVE_COUNT, "cost": COST, "runtime_s": SECONDS}

PRM_STUDY = {
    "k_rule_labels": Keyed({"tex": TEX_LABEL, "key": KEY}, keys=r"[A-Za-z0-9/]{1,32}", most=100),
    "ns": Each(POSITIVE_COUNT, least=1),
    "runs": Each(
        {
            "k_rule": K_RULE,
            "seed": SEED,
            "n": POSITIVE_COUNT,
            "runtime_s": SECONDS,
            "cost": Maybe(COST),
            "edges": Maybe(COUNT),
        }
    ),
    "summary": Each(
        {
            "k_rule": K_RULE,
            "n": POSITIVE_COUNT,
            "k": POSITIVE_COUNT,
            "runs": POSITIVE_COUNT,
            "successes": COUNT,
            "runtime_median": SECONDS,
            "runtime_min": SECONDS,
            "runtime_max": SECONDS,
            "edges_mean": Maybe(NONNEGATIVE),
            "unsteady": COUNT,
            **{f"cost_{name}": Maybe(COST) for name in ("mean", "median", "min", "max")},
            "cost_range": Maybe(NONNEGATIVE),
        }
    ),
    "analysis": {
        "rules": Each(K_RULE, least=1),
        "seeds": POSITIVE_COUNT,
        "runs": POSITIVE_COUNT,
        "n_min": POSITIVE_COUNT,
        "n_max": POSITIVE_COUNT,
        "n_steps": COUNT,
        "failures": {
            "count": COUNT,
            "fraction": FRACTION,
            "at_n": Each(POSITIVE_COUNT),
            "at_smallest_n": {
                "count": COUNT,
                "k_max": COUNT,
                "k_min_connecting_every_seed": Maybe(COUNT),
            },
            "later": {
                "count": COUNT,
                "lost": COUNT,
                "places": Each({"rule": K_RULE, "seed": SEED, "ns": Each(POSITIVE_COUNT)}),
            },
        },
        "seed_rises": {
            "steps": COUNT,
            "rises": COUNT,
            "fraction": Maybe(FRACTION),
            "largest": Maybe(
                {
                    "rule": K_RULE,
                    "seed": SEED,
                    "n0": POSITIVE_COUNT,
                    "n1": POSITIVE_COUNT,
                    "rise": NONNEGATIVE,
                }
            ),
            "few_neighbours_at_most": COUNT,
            "groups": Keyed(
                {
                    "rules": Each(K_RULE),
                    "steps": COUNT,
                    "rises": COUNT,
                    "max_rise": Maybe(NONNEGATIVE),
                },
                keys=r"[a-z_]{1,40}",
            ),
            "rarer_and_smaller_with_more_neighbours": Flag(),
        },
        "mean_rises": {
            "steps": COUNT,
            "rises": COUNT,
            "by_membership": COUNT,
            "own": COUNT,
            "example": Maybe(
                {
                    "rule": K_RULE,
                    "n0": POSITIVE_COUNT,
                    "n1": POSITIVE_COUNT,
                    **{
                        key: COST
                        for key in (
                            "mean_n0",
                            "mean_n1",
                            "both_mean_n0",
                            "both_mean_n1",
                            "joined_mean_n1",
                        )
                    },
                    **{
                        key: Each(SEED)
                        for key in ("seeds_n0", "seeds_n1", "seeds_both", "seeds_joined")
                    },
                    "joined_costlier": Flag(),
                },
                empty=(None, False),
            ),
        },
        "at_largest_n": Maybe(
            {
                "best": POINT,
                "worst": POINT,
                "fastest": POINT,
                "slowest": POINT,
                "best_ties": Each(K_RULE),
                "same_costs": Each(Each(K_RULE)),
                "time_ratio": POSITIVE,
                "cost_gain": Num(-1e6, 1),
                "beat": Maybe(POINT),
            }
        ),
        "front": Each(POINT),
        "near_best": Maybe({**POINT, "best_cost": COST, "speedup": POSITIVE}),
        "front_points": COUNT,
        "points": COUNT,
        "kprm_constant": POSITIVE,
        "coinciding": Each({"rules": Each(K_RULE), "k": POSITIVE_COUNT, "n": POSITIVE_COUNT}),
        "repeats": Maybe(
            {
                "repeats_min": Maybe(COUNT),
                "repeats_max": Maybe(COUNT),
                "spread_median": Maybe(Num(1, 1e12)),
                "spread_max": Maybe(Num(1, 1e12)),
                "unsteady": Maybe(COUNT),
            }
        ),
        "seed_agreement": Maybe(
            {
                "n_min": POSITIVE_COUNT,
                "points": COUNT,
                "ratio_median": Num(1, 1e12),
                "ratio_max": Num(1, 1e12),
            }
        ),
        "runtime_fit": Maybe(
            {
                "per_checked_edge_s": SIGNED_SECONDS,
                "fixed_s": SIGNED_SECONDS,
                "r2": Num(-1e6, 1),
                "runs": POSITIVE_COUNT,
                "checked_edges_min": COUNT,
                "checked_edges_max": COUNT,
            }
        ),
    },
    "timing": Maybe(DESIGN),
}

SPHERE_COVER = Keyed(
    {
        "centres": Each(Each(Num(-1e3, 1e3), length=3)),
        "radius": POSITIVE,
        "excess_volume_ratio": NONNEGATIVE,
        "excess_volume_ratio_exact": NONNEGATIVE,
        "excess_volume_ratio_stderr": NONNEGATIVE,
        "sub_cylinder_length": POSITIVE,
        "n_points_checked": POSITIVE_COUNT,
        "all_covered": Flag(),
        "shrunk_1pct_uncovered_random_points": COUNT,
        "max_lateral_area_ratio": NONNEGATIVE,
    },
    keys=r"[1-9]\d{0,2}",
)

COLLISION_DEMO = {
    "link_pairs": {
        "non_adjacent": Each(PAIR),
        "checked": Each(PAIR),
        "left_out": Each(PAIR),
        "grid_poses": COUNT,
        "f_max": FACTOR,
        "one_link_apart": Each(
            {
                "pair": PAIR,
                "gap_min_m": METRES,
                "gap_max_m": METRES,
                "checked": Flag(),
                "always_overlap_from": Maybe(FACTOR),
            }
        ),
    },
    "snapshots": Each(
        {
            "name": NAME,
            "configuration_rad": Each(ANGLE, length=6),
            "env": ENV,
            "inflation": FACTOR,
            "in_collision": Flag(),
            "collisions": {
                "self": Each(PAIR),
                "floor": Each(LINK),
                "obstacles": Each({"link": LINK, "obstacle": COUNT}),
            },
            "file": FIGURE,
        }
    ),
}

LOCAL_PLANNER = {
    "joint_distance_rad": NONNEGATIVE,
    "conf1_deg": Each(DEGREES, length=6),
    "conf2_deg": Each(DEGREES, length=6),
    "rows": Each(
        {
            "min_configs": Num(2, 1e6, whole=True),
            "resolution": POSITIVE,
            "configs_checked": POSITIVE_COUNT,
            "valid": Flag(),
            "colliding_indices": Each(COUNT),
        },
        least=1,
        most=1000,
    ),
    "colliding": {
        "count": COUNT,
        "longest_start": FRACTION,
        "longest_end": FRACTION,
        "longest_fraction": FRACTION,
        "longest_rad": NONNEGATIVE,
        "longer_than_half": Flag(),
        "scan_points": COUNT,
        "even_counts_min3": Each(POSITIVE_COUNT),
    },
}

UR5E_PLAN = {
    "success": Flag(),
    "env": ENV,
    "seed": SEED,
    "cost": COST,
    "straight_cost": NONNEGATIVE,
    "detour_ratio": NONNEGATIVE,
    **TIMED,
    "nodes": COUNT,
    "edges": COUNT,
    "path": Each(Each(ANGLE, length=6), least=2),
    "path_certified": Maybe(Flag()),  # None: not checked (no path, or an older file)
    "resolution": Maybe(POSITIVE),
    "edge_check": Text(choices=("certified", "local-planner")),
    "shortcut": SHORTCUT,
}

UR5E_PRM = {
    **UR5E_PLAN,
    "n": POSITIVE_COUNT,
    "k": POSITIVE_COUNT,
    "k_rule": K_RULE,
    "k_rule_tex": TEX_LABEL,
}
UR5E_RRT = {**UR5E_PLAN, "p_bias": FRACTION, "max_step": POSITIVE, "iterations": COUNT}

INFLATION_ENV = {
    "factor": Each(FACTOR, least=1, most=100),
    "time_s": Each(SECONDS),
    "time": Each(SUMMARY, least=1),
    "timing": Maybe(DESIGN),
    "in_collision": Each(COUNT),
    "false_negatives": Each(COUNT),
    "false_positives": Each(COUNT),
    "n_samples": POSITIVE_COUNT,
    "total_time_s": SECONDS,
    "samples_source": SOURCE,
    "spheres_per_link": Keyed(Keyed(COUNT, keys=LINK_KEY), keys=FACTOR_KEY),
    "sphere_radius_m": Keyed(Keyed(Num(0, 100, above=True), keys=LINK_KEY), keys=FACTOR_KEY),
    "cover": {
        "f_min": POSITIVE,
        "not_contained": Each(FACTOR),
        "per_factor": Keyed(
            {
                "contained": Flag(),
                "theorem": Flag(),
                "capsule_ratio_min": NONNEGATIVE,
                "escape_m": METRES,
                "worst_link": LINK,
                "worst_length_m": NONNEGATIVE,
                "worst_spheres": COUNT,
                "worst_spacing_m": NONNEGATIVE,
            },
            keys=FACTOR_KEY,
        ),
    },
    "analysis": {
        "false_negatives_total": COUNT,
        "false_negatives_max": COUNT,
        "false_positives_max": COUNT,
        "time_min_s": SECONDS,
        "time_max_s": SECONDS,
        "time_first_s": SECONDS,
        "time_last_s": SECONDS,
        "time_ratio": POSITIVE,
        "time_change": RATIO,
        "time_falls": Flag(),
        "time_ranges_apart": Flag(),
        "falling_steps": COUNT,
        "steps": COUNT,
        "time_slope_s_per_factor": Maybe(SIGNED_SECONDS),
        "time_r2": Maybe(Num(-1e6, 1)),
        "obstacle_stage": Maybe(
            {
                "reaching_obstacle_check": Each(COUNT, least=1),
                "reaching_fraction": Each(FRACTION, least=1),
                "extra_time_s": Each(SIGNED_SECONDS, least=1),
                "extra_time_per_reaching_sample_s": Maybe(SIGNED_SECONDS),
                "extra_time_fixed_s": Maybe(SIGNED_SECONDS),
                "extra_time_r2": Maybe(Num(-1e6, 1)),
            }
        ),
        "free_first": COUNT,
        "in_collision_fraction_first": FRACTION,
        "in_collision_fraction_last": FRACTION,
        "false_positives_fraction_last": FRACTION,
        "false_positives_last_of_free": FRACTION,
        "all_collide_from": Maybe(FACTOR),
        "spheres_total": Keyed(COUNT, keys=FACTOR_KEY),
        "false_negatives_all_envs": COUNT,
        "false_negatives_guaranteed_zero": Each(FACTOR),
    },
}

# The schema of every result file the writeup reads (report.extract.EXTRACTORS).
SCHEMAS: dict[str, object] = {
    "ball_volume.json": BALL_VOLUME,
    "tether.json": TETHER,
    "arm.json": ARM,
    "prm.json": PRM,
    "prm_study.json": PRM_STUDY,
    "sphere_cover.json": SPHERE_COVER,
    "collision_demo.json": COLLISION_DEMO,
    "local_planner.json": LOCAL_PLANNER,
    "ur5e_prm.json": UR5E_PRM,
    "ur5e_rrt.json": UR5E_RRT,
    "inflation_study.json": Keyed(INFLATION_ENV, keys=r"[0-3]", most=4),
}
