"""The UR5e collision examples of spec 5.2.2c and 5.2.3: verdicts, what collides, snapshots.

``check`` gives the verdict of one configuration (colliding or not, within the joint limits or
not, and the contacts of ``BuildingBlocks3D.collision_report``); ``draw_verdict`` its PNG
snapshot (perspective and top views). The demo runs them on the spec's examples (``CASES``); the
``ur5e`` subcommand of run.py runs them on one configuration of the user's (``save_verdict``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import cli
from exercises import link_pairs
from outputs import write_json
from threeD.building_blocks import BuildingBlocks3D

# Snapshots of sections 5.2.2c, 5.2.3a and 5.2.3b: name, configuration [rad], env, inflation.
CASES = [
    ("inflation_1", [-0.694, -1.376, -2.212, -1.122, 1.570, -2.26], 0, 1.0),
    ("inflation_3", [-0.694, -1.376, -2.212, -1.122, 1.570, -2.26], 0, 3.0),
    ("self_free", [0.0, -1.5708, 0.0, -1.5708, 0.0, 0.0], 0, 1.0),
    ("self_collision", [0.0, -1.5708, 2.9, 0.6, 0.0, 0.0], 0, 1.0),
    # Reaching in front of the wall (+x side); the midpoint of 5.2.4's conf1 -> conf2, in it.
    ("env1_free", [1.9, -1.2, 1.4, -1.8, -1.5708, 0.0], 1, 1.0),
    ("env1_wall", [0.872665, -1.413717, 1.666789, -1.832596, -1.570796, -0.174533], 1, 1.0),
]
# The snapshots shown together, each pair drawn at one scale (one box of axis limits).
TOGETHER = (("inflation_1", "inflation_3"), ("self_free", "self_collision"),
            ("env1_free", "env1_wall"))  # fmt: skip


@dataclass
class Verdict:
    """The collision verdict of one configuration.

    Attributes
    ----------
    conf : ndarray (6,)
        Joint angles, radians.
    env : int
        Environment index, 0..3.
    inflation : float
        Sphere inflation factor of the arm's model.
    in_collision, within_limits : bool
        ``BuildingBlocks3D.is_in_collision`` and ``within_limits`` of ``conf``.
    collisions : dict
        ``BuildingBlocks3D.collision_report``: self, floor and obstacle contacts.
    name : str or None
        The example's name (its snapshot is ``collision_<name>.png``), None for the ``ur5e``
        subcommand's configuration (``ur5e.png``).
    bb : BuildingBlocks3D
        The building blocks that gave the verdict (for the snapshot).
    """

    conf: np.ndarray
    env: int
    inflation: float
    in_collision: bool
    within_limits: bool
    collisions: dict
    name: str | None = None
    bb: BuildingBlocks3D | None = field(default=None, repr=False, compare=False)

    @property
    def text(self) -> str:
        """ "in collision" or "collision free", and whether the joint limits are left."""
        text = "in collision" if self.in_collision else "collision free"
        if not self.within_limits:
            text += ", outside the joint limits [-pi, pi]"
        return text

    @property
    def title(self) -> str:
        """The snapshot's title: environment, inflation, verdict and what collides."""
        what = "; ".join(self.what())
        return f"env {self.env}, inflation {self.inflation:g}: {self.text}" + (
            f" ({what})" if what else ""
        )

    def what(self) -> list[str]:
        """What collides, shortly: link pairs, floor links, obstacle spheres by link."""

        def name(link):
            return link.removesuffix("_link").replace("_", " ")

        out = [f"{name(a)} - {name(b)}" for a, b in self.collisions["self"]]
        out += [f"{name(link)} - floor" for link in self.collisions["floor"]]
        hit = list(dict.fromkeys(name(h["link"]) for h in self.collisions["obstacles"]))
        if hit:
            out.append("obstacle - " + ", ".join(hit))
        return out

    @property
    def file(self) -> str:
        """File name of the snapshot."""
        return "ur5e.png" if self.name is None else f"collision_{self.name}.png"

    def contacts(self) -> list[str]:
        """One line per kind of contact: self pairs, floor links, obstacles by link."""
        lines = [f"self: {a} - {b}" for a, b in self.collisions["self"]]
        lines += [f"floor: {link}" for link in self.collisions["floor"]]
        by_link: dict[str, list[int]] = {}
        for hit in self.collisions["obstacles"]:
            by_link.setdefault(hit["link"], []).append(hit["obstacle"])
        lines += [f"obstacles: {link} - spheres {ids}" for link, ids in by_link.items()]
        return lines


def check(conf, env: int = 0, inflation: float = 1.0, name: str | None = None) -> Verdict:
    """The verdict of ``conf`` (6,) [rad] in environment ``env`` at sphere ``inflation``."""
    bb = BuildingBlocks3D.for_env(env, inflation)
    conf = np.asarray(conf, dtype=float)
    return Verdict(
        conf=conf,
        env=env,
        inflation=inflation,
        in_collision=bb.is_in_collision(conf),
        within_limits=bb.within_limits(conf),
        collisions=bb.collision_report(conf),
        name=name,
        bb=bb,
    )


def verdict_json(verdict: Verdict) -> dict:
    """Content of ``ur5e.json``: the configuration, its verdict, its contacts, its snapshot."""
    return {
        "configuration_rad": verdict.conf.tolist(),
        "env": verdict.env,
        "inflation": verdict.inflation,
        "in_collision": verdict.in_collision,
        "within_limits": verdict.within_limits,
        "collisions": verdict.collisions,
        "file": verdict.file,
    }


def contacts(verdict: Verdict) -> dict:
    """``threeD.contacts.sphere_contacts`` of the verdict's configuration: the spheres in
    collision and the least gap to the obstacles, by the building blocks' rules."""
    from threeD.contacts import sphere_contacts

    bb = verdict.bb
    return sphere_contacts(bb.transform, bb.checker, bb.possible_link_collisions, verdict.conf)


def scene(verdict: Verdict):
    """The verdict's ``threeD.scene.Scene``: its colliding spheres marked, its least gap to
    the obstacles drawn when it clears them."""
    from threeD.scene import arm_scene

    bb = verdict.bb
    return arm_scene(bb.transform, bb.env, verdict.conf, contacts(verdict))


def draw_verdict(verdict: Verdict, out_dir, limits=None) -> Path:
    """The snapshot of the verdict's configuration, ``out_dir / verdict.file``, its colliding
    spheres marked (``contacts``); ``limits`` ((x0, x1), (y0, y1), (z0, z1)) [m] sets the
    drawn box, by default the one that fits the arm and obstacles."""
    from threeD import visualizer

    bb = verdict.bb
    path = Path(out_dir) / verdict.file
    return visualizer.save_snapshot(
        path, bb.transform, bb.env, verdict.conf, verdict.title, limits=limits,
        contacts=contacts(verdict),
    )  # fmt: skip


def shared_limits(verdicts: list[Verdict]) -> tuple:
    """One box of axis limits [m] that holds the scenes of all ``verdicts`` (``scene``)."""
    from threeD.scene import Scene, scene_limits

    together = Scene()
    for verdict in verdicts:
        shown = scene(verdict)
        for centres, radii in zip(shown.centres, shown.radii, strict=True):
            together.add_spheres(centres, radii, "gray")
    return scene_limits(together)


def save_verdict(verdict: Verdict, out_dir) -> list[Path]:
    """The snapshot (``draw_verdict``), then ur5e.json (``verdict_json``), in ``out_dir``."""
    png = draw_verdict(verdict, out_dir)
    return [png, write_json(Path(out_dir) / "ur5e.json", verdict_json(verdict))]


@dataclass
class CollisionDemo:
    """The verdicts of the spec's examples, in the order of ``CASES``, and the analysis of the
    link pairs of the self-collision check (``exercises.link_pairs.analysis``)."""

    snapshots: list[Verdict]
    link_pairs: dict = field(default_factory=dict)


def compute(cases=CASES, progress: Callable[[str], None] | None = None) -> CollisionDemo:
    """``check`` every (name, configuration [rad], env, inflation) of ``cases``.

    ``progress`` is called with the verdict of each and a line per kind of contact.
    """
    snapshots = []
    for name, conf, env, inflation in cases:
        verdict = check(conf, env, inflation, name)
        if progress:
            progress(f"{name}: env {env}, inflation {inflation:g}: {verdict.text}")
            for line in verdict.contacts():
                progress(f"  {line}")
        snapshots.append(verdict)
    pairs = link_pairs.analysis()
    if progress:
        for row in pairs["one_link_apart"]:
            a, b = row["pair"]
            progress(
                f"{a} - {b} ({'checked' if row['checked'] else 'not checked'}): gap "
                f"{row['gap_min_m']:.4f} to {row['gap_max_m']:.4f} m at factor 1, always "
                f"overlapping from factor {row['always_overlap_from']}"
            )
    return CollisionDemo(snapshots, pairs)


def to_json(demo: CollisionDemo) -> dict:
    """Content of ``collision_demo.json``: per example its name and ``verdict_json``, whose
    ``within_limits`` it leaves out (the spec's examples all lie within the limits), and the
    link pairs (``link_pairs``)."""
    rows = []
    for verdict in demo.snapshots:
        row = {"name": verdict.name, **verdict_json(verdict)}
        del row["within_limits"]
        rows.append(row)
    return {"snapshots": rows, "link_pairs": demo.link_pairs}


def draw(demo: CollisionDemo, out_dir) -> list[Path]:
    """The snapshot of every example, ``collision_<name>.png`` in ``out_dir``; the examples of
    one group of ``TOGETHER`` share one box of axis limits (``shared_limits``)."""
    by_name = {v.name: v for v in demo.snapshots}
    limits = {}
    for group in TOGETHER:
        present = [by_name[name] for name in group if name in by_name]
        if present:
            box = shared_limits(present)
            limits.update({v.name: box for v in present})
    return [draw_verdict(v, out_dir, limits.get(v.name)) for v in demo.snapshots]


def save(demo: CollisionDemo, out_dir) -> list[Path]:
    """The snapshots of :func:`draw`, then collision_demo.json (:func:`to_json`)."""
    return [*draw(demo, out_dir), write_json(Path(out_dir) / "collision_demo.json", to_json(demo))]


# --- the command line (``exercises.registry``) ----------------------------------------


def arguments(parser, command: str) -> None:
    """The options of ``run.py ur5e`` (one configuration); ``collision-demo`` has none."""
    if command != "ur5e":
        return
    parser.add_argument("q", type=float, nargs=6, metavar="Q", help="six joint angles (radians)")
    parser.add_argument("--deg", action="store_true", help="the angles are in degrees")
    cli.option(parser, "--env", int, 0, "environment 0..3 (default 0)")
    cli.option(parser, "--inflation", float, 1.0, "sphere inflation (default 1)")


def main(args) -> int:
    """``ur5e``: the collision verdict of one configuration, what collides, and a snapshot;
    ``collision-demo``: the snapshots of the spec's examples, verdicts in
    collision_demo.json."""
    if args.command == "collision-demo":
        cli.done(*save(compute(progress=cli.progress("collision-demo")), args.out))
        return 0
    conf = np.deg2rad(args.q) if args.deg else args.q
    verdict = check(conf, args.env, args.inflation)
    shown = "[" + ", ".join(f"{x:.4g}" for x in verdict.conf) + "]"
    print(f"ur5e: {shown} rad, env {args.env}, inflation {args.inflation:g}:")
    for line in [verdict.text, *(f"  {contact}" for contact in verdict.contacts())]:
        print(f"ur5e: {line}")
    cli.done(*save_verdict(verdict, args.out))
    return 0
