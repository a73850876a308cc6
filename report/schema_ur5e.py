"""The schemas of the UR5e's result files (sphere_cover, collision_demo, local_planner,
ur5e_prm, ur5e_rrt, inflation_study), in the kinds of ``report.kinds``; ``report.schema`` holds
the list of every file's schema and the check.
"""

from __future__ import annotations

from report.kinds import (
    ANGLE,
    COST,
    COUNT,
    DEGREES,
    DESIGN,
    ENV,
    FACTOR,
    FACTOR_KEY,
    FIGURE,
    FRACTION,
    K_RULE,
    LINK,
    LINK_KEY,
    METRES,
    NAME,
    NONNEGATIVE,
    PAIR,
    POSITIVE,
    POSITIVE_COUNT,
    SECONDS,
    SEED,
    SHORTCUT,
    SIGNED_SECONDS,
    SOURCE,
    SUMMARY,
    TEX_LABEL,
    TIMED,
    Each,
    Flag,
    Keyed,
    Maybe,
    Num,
    Text,
)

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
