"""Let ``threeD``'s modules be imported without the package prefix, from inside ``threeD/``.

The course's templates run from inside ``threeD/`` and import ``kinematics``, ``environment``,
``building_blocks``, ``visualizer`` and ``inverse_kinematics`` as plain modules. Those modules
import each other as ``threeD.<name>``; ``adopt`` puts the repository root on ``sys.path`` so
that they can, and makes the plain module the package's own (one class per name, so that a
``Transform`` made by ``kinematics`` is a ``threeD.kinematics.Transform``).
"""

import importlib
import sys
from pathlib import Path

ROOT = str(Path(__file__).resolve().parent.parent)


def adopt(name: str) -> None:
    """Called by module ``name`` when imported without its package: the repository root goes
    on ``sys.path`` and ``sys.modules[name]`` becomes ``threeD.<name>`` (a script run as
    ``__main__`` only gets the path)."""
    if ROOT not in sys.path:
        sys.path.insert(0, ROOT)
    if name != "__main__":
        sys.modules[name] = importlib.import_module(f"threeD.{name}")
