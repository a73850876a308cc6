"""The child process of ``run.py grade``: a submission's answers on the inputs the parent sends.

Run as ``python -I -B grade_child.py PLAN`` with the submission's copy as working directory.
Isolated mode keeps this file's folder and the environment's PYTHONPATH off ``sys.path``; the
copy goes first, so ``twoD``, ``threeD`` and ``RRTTree`` are the submission's own. This file
imports the standard library and numpy only, never the grading package: it calls the course's
interface (skeleton_api.md, keyword names included) and nothing else.

PLAN is a JSON file: ``copy`` (the submission's folder), ``inputs`` (an .npz of arrays named
``<check>__<name>``), ``results`` (a file of JSON lines) and ``checks``, each with ``id``,
``task`` (a function ``task_<task>`` below), ``params`` and ``timeout`` [s]. For each check the
child writes ``{"event": "start", "id": ...}``, then ``{"event": "done", "id": ..., "result":
{...}}`` or ``{"event": "error", "id": ..., "error": "<one line>"}``. Loops over many inputs stop
at ``params["budget"]`` seconds and report how many they did (``done``).
"""

import faulthandler
import json
import math
import os
import sys
import time
import traceback

import numpy as np

COPY = None  # the submission's folder, set by main


def first_error_line(exc: BaseException) -> str:
    """``Type: message`` of an exception, with the innermost place in the submission."""
    message = str(exc).strip().splitlines()
    line = f"{type(exc).__name__}: {message[0]}" if message else type(exc).__name__
    frames = traceback.extract_tb(exc.__traceback__)
    inside = [f for f in frames if COPY and os.path.abspath(f.filename).startswith(COPY + os.sep)]
    if inside:
        frame = inside[-1]
        where = os.path.relpath(frame.filename, COPY)
        line += f" ({where}:{frame.lineno} in {frame.name})"
    return line


def as_bool(value, what: str) -> bool:
    """A verdict as a bool: a bool, numpy bool, 0 or 1, or one such element of an array."""
    if isinstance(value, np.ndarray) and value.size == 1:
        value = value.reshape(()).item()
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)) and value in (0, 1):
        return bool(value)
    raise TypeError(f"{what} returned {type(value).__name__} {value!r}, expected a bool")


def as_floats(value) -> list:
    """An answer as nested lists of floats (NaN for what is not a number)."""
    try:
        return np.asarray(value, dtype=float).tolist()
    except (TypeError, ValueError):
        return [math.nan]


def each(rows, budget: float, answer) -> dict:
    """``answer(row)`` for the rows until done or ``budget`` seconds have passed."""
    out, t0 = [], time.monotonic()
    for row in rows:
        if out and time.monotonic() - t0 > budget:
            break
        out.append(answer(row))
    return {"values": out, "done": len(out), "seconds": time.monotonic() - t0}


# --- the planar arm (section 4) ---------------------------------------------------------------

_CACHE = {}


def planar(params):
    """The submission's BuildingBlocks2D on the map the parent wrote."""
    if "bb2d" not in _CACHE:
        from twoD.building_blocks import BuildingBlocks2D
        from twoD.environment import MapEnvironment

        _CACHE["bb2d"] = BuildingBlocks2D(MapEnvironment(json_file=params["map"]))
    return _CACHE["bb2d"]


def task_distance(params, inputs):
    """compute_distance of the pairs (a, b)."""
    bb = planar(params)
    rows = zip(inputs["a"], inputs["b"], strict=True)
    return each(
        rows,
        params["budget"],
        lambda r: float(bb.compute_distance(prev_config=r[0], next_config=r[1])),
    )


def task_fk(params, inputs):
    """compute_forward_kinematics of the configurations q."""
    bb = planar(params)
    return each(
        inputs["q"],
        params["budget"],
        lambda q: as_floats(bb.compute_forward_kinematics(given_config=q)),
    )


def task_validate_robot(params, inputs):
    """validate_robot on exact positions (N, 5, 2), base first; given as the submission's own
    forward kinematics answers (without the base, as the course's driver passes it, unless its
    forward kinematics includes the base)."""
    bb = planar(params)
    try:
        rows = np.shape(bb.compute_forward_kinematics(given_config=np.zeros(4)))[0]
    except Exception:
        rows = 4
    positions = inputs["positions"] if rows == 5 else inputs["positions"][:, 1:]
    return each(
        positions,
        params["budget"],
        lambda p: as_bool(bb.validate_robot(robot_positions=p), "validate_robot"),
    )


def task_validity(params, inputs):
    """config_validity_checker of the configurations q."""
    bb = planar(params)
    return each(
        inputs["q"],
        params["budget"],
        lambda q: as_bool(bb.config_validity_checker(config=q), "config_validity_checker"),
    )


def task_edges(params, inputs):
    """edge_validity_checker of the edges (a, b)."""
    bb = planar(params)
    rows = zip(inputs["a"], inputs["b"], strict=True)
    return each(
        rows,
        params["budget"],
        lambda r: as_bool(
            bb.edge_validity_checker(config1=r[0], config2=r[1]), "edge_validity_checker"
        ),
    )


def task_prm(params, inputs):
    """run_PRM from start to goal after np.random.seed; the path and its compute_path_cost."""
    import random

    from twoD.prm import PRMController

    bb = planar(params)
    random.seed(params["seed"])
    np.random.seed(params["seed"])  # noqa: NPY002  (the course's drivers seed this way)
    prm = PRMController(inputs["start"], inputs["goal"], bb)
    t0 = time.monotonic()
    path = prm.run_PRM(num_coords=params["n"], k=params["k"])
    seconds = time.monotonic() - t0
    if path is None or len(path) == 0:
        return {"path": None, "kind": "None" if path is None else "[]", "seconds": seconds}
    return {
        "path": as_floats([np.asarray(q, dtype=float).reshape(-1) for q in path]),
        "cost": float(bb.compute_path_cost(path)),
        "seconds": seconds,
    }


# --- the UR5e (section 5) ---------------------------------------------------------------------


def ur5e(env_idx, inflation=1.0, resolution=0.1, p_bias=0.05, obstacles=None, radius=None):
    """The submission's BuildingBlocks3D in Environment(env_idx), optionally with the obstacle
    spheres replaced (centres (M, 3), ``radius``) before the building blocks are made."""
    from threeD.building_blocks import BuildingBlocks3D
    from threeD.environment import Environment
    from threeD.kinematics import Transform, UR5e_PARAMS

    ur_params = UR5e_PARAMS(inflation_factor=inflation)
    env = Environment(env_idx=env_idx)
    if obstacles is not None:
        env.obstacles = np.asarray(obstacles, dtype=float)
        env.radius = float(radius)
    transform = Transform(ur_params)
    return BuildingBlocks3D(
        transform=transform, ur_params=ur_params, env=env, resolution=resolution, p_bias=p_bias
    )


def task_sample(params, inputs):
    """``n`` calls of sample after np.random.seed, goal bias ``p_bias``, env 0."""
    import random

    bb = ur5e(0, p_bias=params["p_bias"])
    random.seed(params["seed"])
    np.random.seed(params["seed"])  # noqa: NPY002  (the course's drivers seed this way)
    goal = inputs["goal"]
    return each(
        range(params["n"]), params["budget"], lambda _: as_floats(bb.sample(goal_conf=goal))
    )


def task_collision(params, inputs):
    """is_in_collision of the configurations q in ``env`` at ``inflation``."""
    bb = ur5e(params["env"], inflation=params["inflation"])
    return each(
        inputs["q"],
        params["budget"],
        lambda q: as_bool(bb.is_in_collision(conf=q), "is_in_collision"),
    )


def task_local_verdict(params, inputs):
    """local_planner(conf1, conf2) in env ``params["env"]`` at each resolution."""
    out = []
    for resolution in params["resolutions"]:
        bb = ur5e(params["env"], resolution=resolution)
        verdict = bb.local_planner(prev_conf=inputs["conf1"], current_conf=inputs["conf2"])
        out.append(as_bool(verdict, "local_planner"))
    return {"values": out, "done": len(out)}


def task_local_probe(params, inputs):
    """local_planner(conf1, conf2) in env 0 with one small probe obstacle, per probe: at
    resolution ``resolutions[i]`` with the obstacle at ``centres[i]``."""
    out = []
    radius = params["radius"]
    for resolution, centre in zip(params["resolutions"], inputs["centres"], strict=True):
        bb = ur5e(0, resolution=resolution, obstacles=centre[None], radius=radius)
        verdict = bb.local_planner(prev_conf=inputs["conf1"], current_conf=inputs["conf2"])
        out.append(as_bool(verdict, "local_planner"))
    return {"values": out, "done": len(out)}


def task_sandbox(params, inputs):
    """What the child sees: its path, folder, limits and which modules it can import."""
    import importlib.util
    import resource

    found = {name: importlib.util.find_spec(name) is not None for name in params["modules"]}
    origins = {}
    for name in params["modules"]:
        spec = importlib.util.find_spec(name) if found[name] else None
        origins[name] = getattr(spec, "origin", None) if spec else None
    return {
        "sys_path": sys.path,
        "cwd": os.getcwd(),
        "importable": found,
        "origins": origins,
        "mplbackend": os.environ.get("MPLBACKEND"),
        "memory_limit": resource.getrlimit(resource.RLIMIT_AS)[0],
    }


# --- the protocol -----------------------------------------------------------------------------


def main(plan_path: str) -> None:
    global COPY
    with open(plan_path, encoding="utf-8") as handle:
        plan = json.load(handle)
    COPY = os.path.realpath(plan["copy"])
    sys.path.insert(0, COPY)
    data = np.load(plan["inputs"], allow_pickle=False)
    with open(plan["results"], "a", encoding="utf-8", buffering=1) as results:

        def say(**event):
            results.write(json.dumps(event) + "\n")
            results.flush()

        for check in plan["checks"]:
            prefix = check["id"] + "__"
            inputs = {k[len(prefix) :]: data[k] for k in data.files if k.startswith(prefix)}
            say(event="start", id=check["id"])
            # Where a hang is stuck: the stacks go to stderr shortly before the parent's timeout.
            faulthandler.dump_traceback_later(max(check["timeout"] - 0.5, 0.1), exit=False)
            try:
                result = globals()["task_" + check["task"]](check["params"], inputs)
            except BaseException as exc:  # noqa: BLE001  every failure is the check's verdict
                if isinstance(exc, KeyboardInterrupt):
                    raise
                say(event="error", id=check["id"], error=first_error_line(exc))
            else:
                say(event="done", id=check["id"], result=result)
            finally:
                faulthandler.cancel_dump_traceback_later()


if __name__ == "__main__":
    main(sys.argv[1])
