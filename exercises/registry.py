"""The list of the command line's subcommands: one entry each, the one place that names them.

``run.py`` builds its parser and ``run.py all`` its steps from it, ``report.extract`` its readers
of the result files, and ``exercises.bounds`` finds each subcommand's work bounds through it.
An entry names the module that holds the subcommand's command line (``arguments(parser,
command)`` adds its options, ``main(args)`` runs it and returns its exit status, ``BOUNDS`` its
work bounds), the result files it writes, the function of ``report`` that reads its result file
for the writeup, and its step in ``run.py all``. Plain data: importing it imports nothing else,
so that the command line stays quick to start and the writeup imports no robot module.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Command:
    """One subcommand of ``run.py``.

    Attributes
    ----------
    name : str
        The subcommand, e.g. "prm-study".
    module : str
        The module of its command line (``arguments``, ``main``, optional ``BOUNDS``).
    help : str
        One line for ``run.py --help``.
    step : str or None
        Its options in ``run.py all`` ("" for none; None: not a step of ``all``).
    result : str or None
        The result file (JSON, in ``--out``) the writeup reads, if any.
    extractor : str or None
        "module:function" of ``report`` reading that file into the writeup's values.
    prefix : str
        The prefix of those values (``\\val{prefix.<key>}`` in the text).
    """

    name: str
    module: str
    help: str
    step: str | None = None
    result: str | None = None
    extractor: str | None = None
    prefix: str = ""

    @property
    def rerun(self) -> str:
        """The command line that writes ``result``: the subcommand with its step's options."""
        return f"{self.name} {self.step}".strip() if self.step else self.name


# In the homework's order: the steps of ``run.py all`` run in this order, the report last.
COMMANDS: tuple[Command, ...] = (
    Command(
        "ball-volume", "exercises.ball_volume",
        "volume of a d-ball near its surface (section 2)",
        "", "ball_volume.json", "report.extract:_ball_volume", "ball",
    ),
    Command(
        "tether", "exercises.tether_study",
        "tethered robot: G_h, shortest tethered path (section 3)",
        "", "tether.json", "report.extract:_tether", "tether",
    ),
    Command(
        "arm", "exercises.arm_check",
        "is a planar-arm configuration valid, and why not; PNG (4.2)",
        "", "arm.json", "report.extract:_arm", "arm",
    ),
    Command(
        "prm", "exercises.planar_prm",
        "PRM path of the planar arm, with PNG and GIF (section 4.3)",
        "--shortcut", "prm.json", "report.extract:_prm_path", "path",
    ),
    Command(
        "prm-study", "exercises.prm_study",
        "P1/P2: PRM cost vs n and vs runtime (section 4.3)",
        "", "prm_study.json", "report.extract:_prm_study", "prm",
    ),
    Command(
        "sphere-cover", "exercises.sphere_cover",
        "cover a cylindrical link with k spheres (5.2.2)",
        "", "sphere_cover.json", "report.ur5e_values:sphere_cover", "cover",
    ),
    Command(
        "ur5e", "exercises.collision_demo",
        "UR5e collision verdict and snapshot of one configuration",
    ),
    Command(
        "collision-demo", "exercises.collision_demo",
        "UR5e collision snapshots (5.2.2c, 5.2.3)",
        "", "collision_demo.json", "report.ur5e_values:collision_demo", "demo",
    ),
    Command(
        "local-planner", "exercises.local_planner_study",
        "UR5e local planner over resolutions (5.2.4)",
        "--gif", "local_planner.json", "report.ur5e_values:local_planner", "lp",
    ),
    Command(
        "inflation-study", "exercises.inflation_study",
        "inflation factor vs time and errors (5.2.5)",
        "", "inflation_study.json", "report.ur5e_values:inflation", "inflation",
    ),
    Command(
        "ur5e-prm", "exercises.ur5e_planning",
        "UR5e PRM path, conf1 -> conf2 of 5.2.4 by default; JSON, PNG, GIF",
        "--shortcut", "ur5e_prm.json", "report.ur5e_values:ur5e_prm", "urprm",
    ),
    Command(
        "ur5e-rrt", "exercises.ur5e_planning",
        "UR5e goal-biased RRT path, conf1 -> conf2 of 5.2.4 by default; JSON, PNG, GIF",
        "--shortcut", "ur5e_rrt.json", "report.ur5e_values:ur5e_rrt", "urrrt",
    ),
    Command(
        "report", "report.build",
        "the LaTeX writeup from the results in --out (report.pdf)",
        "",
    ),
    Command("submission", "report.submission", "zip of the tracked code and report.pdf"),
    Command(
        "grade", "exercises.grade",
        "check a submission's building blocks against exact answers",
    ),
)  # fmt: skip

BY_NAME = {c.name: c for c in COMMANDS}
# The steps of ``run.py all``, in order.
ALL_STEPS = tuple(c for c in COMMANDS if c.step is not None)
# The commands whose result file the writeup reads.
WRITEUP = tuple(c for c in COMMANDS if c.extractor is not None)
