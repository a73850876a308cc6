"""Is one configuration of the planar arm valid, and if not why (spec 4.2): verdict, JSON, PNG.

The configuration is four joint angles in radians, the map's START when none is given
(twoD/map_mp.json by default). The reasons are those of ``BuildingBlocks2D.invalidity_reasons``:
joint limits, out of bounds, obstacle, self-collision. The picture shows the configuration with
the map's START and GOAL.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import cli
from outputs import write_json
from twoD.building_blocks import BuildingBlocks2D
from twoD.environment import HERE, MapEnvironment

MAP = HERE / "map_mp.json"


@dataclass
class ArmCheck:
    """The verdict on one configuration.

    Attributes
    ----------
    map_path : Path
        The map, as given.
    q : list of 4 floats
        Joint angles, radians.
    reasons : list of str
        Why the configuration is invalid; empty when it is valid.
    joints : ndarray (4, 2)
        Positions of the joints after the base and of the end effector, map units.
    bb : BuildingBlocks2D
        The arm on its map (for the picture).
    shown : list of dict
        The configurations the picture draws, each {"name", "q_rad", "valid", "reasons"}: the
        map's START and GOAL (those it has) and ``q`` when it is neither, named "checked"
        (the one that is ``q`` gets " (checked)" after its name).
    """

    map_path: Path
    q: list
    reasons: list[str]
    joints: np.ndarray
    bb: BuildingBlocks2D | None = field(default=None, repr=False, compare=False)
    shown: list[dict] = field(default_factory=list)

    @property
    def valid(self) -> bool:
        return not self.reasons

    @property
    def verdict(self) -> str:
        """ "valid", or "invalid: " and the reasons."""
        return "valid" if self.valid else "invalid: " + ", ".join(self.reasons)


def compute(q=None, map_path=MAP) -> ArmCheck:
    """The verdict on ``q`` (4,) [rad], by default the START of the map ``map_path``."""
    if q is not None:
        q = [float(v) for v in q]
        if not all(math.isfinite(v) for v in q):
            raise ValueError(f"joint angles must be finite numbers in radians, got {q}")
    env = MapEnvironment(map_path)
    if q is None:
        if env.start is None:
            raise ValueError(f"{map_path}: the map has no START; give the joint angles Q1..Q4")
        q = env.start.tolist()
    bb = BuildingBlocks2D(env)
    return ArmCheck(
        Path(map_path),
        q,
        bb.invalidity_reasons(q),
        bb.compute_forward_kinematics(q),
        bb,
        shown_configurations(bb, env, q),
    )


def shown_configurations(bb: BuildingBlocks2D, env: MapEnvironment, q: list) -> list[dict]:
    """The configurations of the picture (``ArmCheck.shown``) and their verdicts."""
    named = [(name, ends) for name, ends in (("START", env.start), ("GOAL", env.goal))]
    named = [(name, ends.tolist()) for name, ends in named if ends is not None]
    if not any(ends == q for _, ends in named):
        named.append(("checked", q))
    return [
        {
            "name": name + (" (checked)" if name != "checked" and ends == q else ""),
            "q_rad": ends,
            "valid": not (reasons := bb.invalidity_reasons(ends)),
            "reasons": reasons,
        }
        for name, ends in named
    ]


def to_json(check: ArmCheck) -> dict:
    """Content of ``arm.json``: the map, the configuration, the verdict, the joints, the PNG
    and the configurations it shows with their verdicts (``ArmCheck.shown``)."""
    return {
        "map": str(check.map_path),
        "q_rad": check.q,
        "valid": check.valid,
        "reasons": check.reasons,
        "joints": check.joints.tolist(),
        "file": "arm.png",
        "shown": check.shown,
    }


def draw(check: ArmCheck, out_dir) -> list[Path]:
    """arm.png in ``out_dir``: the map and the arm at each configuration of ``check.shown``
    (the map's START and GOAL, and the checked one), each named with its angles and verdict."""
    from twoD import visualizer

    def label(row):
        angles = ", ".join(f"{v:.2f}" for v in row["q_rad"])
        verdict = "valid" if row["valid"] else "invalid: " + ", ".join(row["reasons"])
        return f"{row['name']} [{angles}]: {verdict}"

    png = Path(out_dir) / "arm.png"
    bb = check.bb
    arms = [(label(row), row["q_rad"]) for row in check.shown]
    return [visualizer.plot_arms(bb.env, bb, arms, png)]


def save(check: ArmCheck, out_dir) -> list[Path]:
    """The figure of :func:`draw`, then arm.json (:func:`to_json`), in ``out_dir``."""
    return [*draw(check, out_dir), write_json(Path(out_dir) / "arm.json", to_json(check))]


# --- the command line (``exercises.registry``) ----------------------------------------


def arguments(parser, command: str) -> None:
    """The options of ``run.py arm``: four joint angles or none (the map's START)."""
    for i in range(1, 5):
        text = f"joint {i} angle, radians (none given: the map's START)"
        cli.option(parser, f"q{i}", float, None, text, nargs="?", metavar=f"Q{i}")
    cli.map_option(parser, MAP)


def main(args) -> int:
    """Validity of one planar-arm configuration and why not; PNG of the arm on the map."""
    q = [args.q1, args.q2, args.q3, args.q4]
    if any(v is None for v in q) and any(v is not None for v in q):
        missing = ", ".join(f"Q{i}" for i, v in enumerate(q, 1) if v is None)
        raise ValueError(
            f"give all four joint angles or none (the map's START); "
            f"the following arguments are required: {missing}"
        )
    check = compute(None if q[0] is None else q, args.map)
    print(f"arm: q = {check.q} rad on {args.map}: {check.verdict}")
    x, y = check.joints[-1]
    print(f"arm: end effector at ({x:.2f}, {y:.2f})")
    cli.done(*save(check, args.out))
    return 0
