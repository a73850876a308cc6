r"""What each result file may hold, checked before any of its values is formatted for the text.

A result file is input: the output folder may hold a stale, damaged or hand-edited one. Every
value the writeup reads is described here and in ``report.schema_ur5e``, file by file
(``SCHEMAS``), in the kinds of ``report.kinds``: its type, for numbers a finite value in a
plausible range (a cost above 0, a fraction in [0, 1], a count a whole number, ...), for strings
one the writeup knows (a k rule, a link of the UR5e, a figure's file name, ...). ``validate``
walks a file's content against its schema and refuses the first value that does not fit, in one
line naming the file, the key and the value. Keys the writeup does not read are not looked at.

No TeX from a result file reaches the text unchecked. Names (links, maps, figures, rules) must be
plain words, and the extractors make their TeX. The k rules' labels are the one exception: the
studies write them from the one k-rule table (``twoD.k_rules``, which the report does not
import), and a label is taken only when it is one of the few TeX forms such labels have
(``TEX_LABEL``: math of letters, digits, ``\lceil``, ``\rceil``, ``\ln``, ``\texttt`` and
balanced braces), so that no other control sequence (``\input``, ``\def``, ...) can pass.
"""

from __future__ import annotations

from report.kinds import (
    ANGLE,
    COST,
    COUNT,
    DESIGN,
    FIGURE,
    FILE_NAME,
    FRACTION,
    K_RULE,
    KEY,
    MAP_UNITS,
    NONNEGATIVE,
    POSITIVE,
    POSITIVE_COUNT,
    RATIO,
    SECONDS,
    SEED,
    SHORTCUT,
    SIGNED_SECONDS,
    SUMMARY,
    TEX_LABEL,
    TIMED,
    Each,
    Flag,
    Keyed,
    Maybe,
    Num,
    Text,
    walk,
)
from report.schema_ur5e import (
    COLLISION_DEMO,
    INFLATION_ENV,
    LOCAL_PLANNER,
    SPHERE_COVER,
    UR5E_PRM,
    UR5E_RRT,
)
from report.values import Source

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
