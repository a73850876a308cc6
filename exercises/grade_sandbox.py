"""Running a submission's code for ``run.py grade``: a copy, a child process, limits, timeouts.

``Sandbox(submission, work)`` copies the submission's folder into ``work`` (the original is never
written; ``work`` is a temporary folder of the caller's, removed by it) and runs groups of
``Task``s in child processes (``exercises/grade_child.py``), one per group:

- ``python -I -B``: isolated mode, so neither this package's folder nor PYTHONPATH is on the
  child's import path; the child puts the copy first, so the submission's ``twoD`` and
  ``threeD`` are imported, from the copy, and this package's modules are not importable;
- working directory the copy, a clean environment (``MPLBACKEND=Agg``, one BLAS thread, HOME
  and matplotlib's folder inside ``work``), no standard input;
- limits set in the child before it starts (``resource.setrlimit``): address space
  (``memory_mb``), size of a file written (``file_mb``), no core files;
- a wall-clock timeout per task: a task still running then is stopped (the process group is
  killed) and is that task's error, with the place it was stuck (the child's faulthandler
  prints its stack just before); a process that dies is the error of the task it was running.
  Either way a new child runs the group's remaining tasks.

What it does not do: isolate the network or the file system beyond the copy and working
directory (the code runs as the same user and can read and write what that user can), nor limit
processes the code starts once it has detached them from the process group.
"""

from __future__ import annotations

import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

CHILD = Path(__file__).resolve().with_name("grade_child.py")
# The files of the course's interface that grade calls: a folder without them is not a
# submission laid out as the course's skeleton.
REQUIRED = (
    "twoD/building_blocks.py",
    "twoD/environment.py",
    "twoD/prm.py",
    "threeD/building_blocks.py",
    "threeD/environment.py",
    "threeD/kinematics.py",
)
SKIPPED = {".git", "__pycache__", ".partial", ".pytest_cache", ".mypy_cache", ".ruff_cache"}
POLL_S = 0.02  # how often the parent looks at the child's results


def check_layout(folder) -> Path:
    """``folder`` as a Path when it holds the course's skeleton layout (``REQUIRED``).

    Raises
    ------
    FileNotFoundError
        When there is no such folder.
    ValueError
        When it is a file, or lacks files of the skeleton (naming the first missing).
    """
    path = Path(folder)
    if not path.exists():
        raise FileNotFoundError(f"no submission folder {path}")
    if not path.is_dir():
        raise ValueError(f"{path} is a file; expected a submission folder")
    missing = [name for name in REQUIRED if not (path / name).is_file()]
    if missing:
        raise ValueError(
            f"{path} is not laid out as the course's skeleton: {missing[0]} is missing "
            f"({len(missing)} of the {len(REQUIRED)} files of twoD/ and threeD/ that grade calls)"
        )
    return path


@dataclass
class Task:
    """One call of the child: ``task_<task>(params, inputs)`` of ``grade_child``.

    ``id`` names it within a run; ``inputs`` are arrays; ``timeout`` is the wall-clock limit of
    the task in seconds (loops also get ``params["budget"]``, the time they may use).
    """

    id: str
    task: str
    params: dict
    inputs: dict[str, np.ndarray] = field(default_factory=dict)
    timeout: float = 30.0


@dataclass
class Outcome:
    """What became of a task: its result (a dict from the child) or a one-line error."""

    result: dict | None = None
    error: str | None = None
    seconds: float = 0.0


@dataclass
class Limits:
    """Resource limits of a child: address space and largest file written, MiB."""

    memory_mb: int = 3072
    file_mb: int = 256

    def apply(self) -> None:
        """Set the limits in the calling process (a child, just before it starts)."""
        for what, mib in (
            (resource.RLIMIT_AS, self.memory_mb),
            (resource.RLIMIT_FSIZE, self.file_mb),
        ):
            _, hard = resource.getrlimit(what)
            limit = mib * 2**20 if hard == resource.RLIM_INFINITY else min(mib * 2**20, hard)
            resource.setrlimit(what, (limit, limit))  # never above the parent's own hard limit
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


def _ignore(skip: list[Path]):
    """A copytree filter: the folders of ``SKIPPED`` and any of the paths ``skip`` (the work
    and output folders, when they lie inside the submission)."""

    def ignore(folder, names):
        out = {n for n in names if n in SKIPPED}
        here = Path(folder)
        out |= {n for n in names if (here / n).resolve() in skip}
        return out

    return ignore


class Sandbox:
    """A copy of a submission in ``work`` and the child processes that run its code.

    Parameters
    ----------
    submission : path of the submission's folder (``check_layout``).
    work : an empty temporary folder; the caller removes it.
    limits : the children's resource limits.
    avoid : folders not to copy when they lie inside the submission (the output folder).
    """

    def __init__(self, submission, work, limits: Limits | None = None, avoid=()):
        self.submission = check_layout(submission).resolve()
        self.work = Path(work).resolve()
        self.limits = limits or Limits()
        self.copy = self.work / "submission"
        skip = [self.work, *(Path(p).resolve() for p in avoid)]
        shutil.copytree(self.submission, self.copy, symlinks=True, ignore=_ignore(skip))
        (self.work / "home").mkdir()
        self.runs = 0
        self._last_error = None  # why the last child ran no task, if it ran none

    def environment(self) -> dict[str, str]:
        """The child's environment: nothing of the parent's but PATH and the locale."""
        env = {k: os.environ[k] for k in ("PATH", "LANG", "LC_ALL") if k in os.environ}
        home = str(self.work / "home")
        env.update(
            HOME=home,
            MPLBACKEND="Agg",
            MPLCONFIGDIR=home,
            OMP_NUM_THREADS="1",
            OPENBLAS_NUM_THREADS="1",
            MKL_NUM_THREADS="1",
        )
        return env

    def run(self, tasks: list[Task], progress: Callable[[str, Outcome], None] | None = None):
        """Run ``tasks`` in order in child processes; returns {task id: Outcome}.

        ``progress(id, outcome)`` is called as each task ends.
        """
        data = {f"{t.id}__{k}": np.asarray(v) for t in tasks for k, v in t.inputs.items()}
        inputs = self.work / "inputs.npz"
        np.savez(inputs, **data)
        outcomes: dict[str, Outcome] = {}
        pending = list(tasks)
        while pending:
            ran = self._one_child(pending, inputs, outcomes, progress)
            pending = [t for t in pending if t.id not in outcomes]
            if not ran:  # the child failed before it started a task: it will not do better
                break
        for task in pending:
            outcomes[task.id] = Outcome(error=self._last_error or "the child process did not run")
            if progress:
                progress(task.id, outcomes[task.id])
        return outcomes

    def _one_child(self, tasks, inputs, outcomes, progress) -> bool:
        """One child for ``tasks``; fills ``outcomes``; whether it started any task."""
        self.runs += 1
        results = self.work / f"results-{self.runs}.jsonl"
        stderr_path = self.work / f"stderr-{self.runs}.txt"
        plan = {
            "copy": str(self.copy),
            "inputs": str(inputs),
            "results": str(results),
            "checks": [
                {"id": t.id, "task": t.task, "params": t.params, "timeout": t.timeout}
                for t in tasks
            ],
        }
        plan_path = self.work / f"plan-{self.runs}.json"
        plan_path.write_text(json.dumps(plan), encoding="utf-8")
        results.touch()
        by_id = {t.id: t for t in tasks}
        with (
            open(self.work / f"stdout-{self.runs}.txt", "wb") as out,
            open(stderr_path, "wb") as err,
        ):
            proc = subprocess.Popen(
                [sys.executable, "-I", "-B", str(CHILD), str(plan_path)],
                cwd=self.copy,
                env=self.environment(),
                stdin=subprocess.DEVNULL,
                stdout=out,
                stderr=err,
                start_new_session=True,  # its own process group, killed whole on a timeout
                preexec_fn=self.limits.apply,
            )
            try:
                return self._watch(proc, results, stderr_path, by_id, outcomes, progress)
            finally:
                if proc.poll() is None:
                    _kill(proc)

    def _watch(self, proc, results, stderr_path, by_id, outcomes, progress) -> bool:
        """Follow the child's results until it ends or its current task times out."""
        offset, current, started, any_started = 0, None, 0.0, False

        def finish(task_id, outcome):
            outcome.seconds = time.monotonic() - started
            outcomes[task_id] = outcome
            if progress:
                progress(task_id, outcome)

        while True:
            ended = proc.poll() is not None
            with open(results, "rb") as handle:
                handle.seek(offset)
                chunk = handle.read()
            lines = chunk.split(b"\n")[:-1]  # only whole lines
            offset += sum(len(line) + 1 for line in lines)
            for line in lines:
                try:
                    event = json.loads(line)
                except ValueError:  # not the child's: the submission wrote into the file
                    continue
                if not isinstance(event, dict) or event.get("id") not in by_id:
                    continue
                if event["event"] == "start":
                    current, started, any_started = event["id"], time.monotonic(), True
                elif event["event"] == "done":
                    finish(event["id"], Outcome(result=event["result"]))
                    current = None
                else:
                    finish(event["id"], Outcome(error=event["error"]))
                    current = None
            if ended:
                if current is not None:
                    finish(current, Outcome(error=_death(proc.returncode, stderr_path)))
                elif not any_started:
                    self._last_error = "the child process failed to start: " + _death(
                        proc.returncode, stderr_path
                    )
                return any_started
            if current is not None and time.monotonic() - started > by_id[current].timeout:
                _kill(proc)
                timeout = by_id[current].timeout
                where = _stuck_at(stderr_path, self.copy)
                finish(current, Outcome(error=f"timed out after {timeout:g} s{where}"))
                return True
            time.sleep(POLL_S)


def _kill(proc: subprocess.Popen) -> None:
    """Kill the child's whole process group and reap it."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        proc.kill()
    proc.wait()


def _last_line(path: Path) -> str:
    try:
        lines = [x.strip() for x in path.read_text(errors="replace").splitlines() if x.strip()]
    except OSError:
        return ""
    return lines[-1] if lines else ""


def _death(code: int, stderr_path: Path) -> str:
    """One line on a child that ended while running a task."""
    if code is not None and code < 0:
        try:
            how = f"was killed by {signal.Signals(-code).name}"
        except ValueError:
            how = f"was killed by signal {-code}"
    else:
        how = f"exited with status {code}"
    last = _last_line(stderr_path)
    return f"the process {how}" + (f": {last}" if last else "")


def _stuck_at(stderr_path: Path, copy: Path) -> str:
    """', in FILE:LINE (function)' of the innermost submission frame of the child's last stack
    dump (faulthandler: most recent call first), or ''."""
    try:
        text = stderr_path.read_text(errors="replace")
    except OSError:
        return ""
    dump = text.rsplit("Timeout (", 1)
    if len(dump) < 2:
        return ""
    prefix = str(copy) + os.sep
    for line in dump[1].splitlines():
        line = line.strip()
        if line.startswith('File "') and '", line ' in line:
            name, rest = line[len('File "') :].split('", line ', 1)
            if os.path.realpath(name).startswith(prefix) or name.startswith(prefix):
                lineno, _, func = rest.partition(" in ")
                return f", in {os.path.relpath(name, copy)}:{lineno} ({func})"
    return ""
