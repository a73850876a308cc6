"""The command lines' conventions (``run.py``, ``threeD/exercise_5_graph.py``): an error is one
line on stderr and exit status 2, an interrupt one line and 130 (SIGTERM: 143), never a
traceback; files are cleaned up on the way out because every writer uses ``outputs``."""

from __future__ import annotations

import argparse
import signal
import sys
from collections.abc import Callable


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose errors are a single line on stderr and exit status 2."""

    def error(self, message: str):
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(2)


class Terminated(BaseException):
    """SIGTERM, raised in the main thread so that ``finally`` blocks clean up."""


def _terminate(signum, frame):
    raise Terminated


def install_signal_handlers() -> None:
    """Interrupts end a run cleanly: SIGINT raises KeyboardInterrupt even when the shell started
    the process with SIGINT ignored, SIGTERM raises ``Terminated``."""
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, _terminate)


def one_line(exc: BaseException) -> str:
    """An error's message on one line."""
    return " ".join(str(exc).split())


def guarded(body: Callable[[], int], name: Callable[[], str]) -> int:
    """``body()``'s exit status, or the status of the error it raised, reported in one line
    prefixed by ``name()`` (the program and, once parsed, its subcommand)."""
    try:
        return body()
    except KeyboardInterrupt:
        print(f"{name()}: interrupted; no file was left half-written", file=sys.stderr)
        return 130
    except Terminated:
        print(f"{name()}: terminated; no file was left half-written", file=sys.stderr)
        return 143
    except MemoryError:
        print(f"{name()}: error: out of memory; ask for less work (see --help)", file=sys.stderr)
        return 2
    except RecursionError:
        print(f"{name()}: error: the input is nested too deeply", file=sys.stderr)
        return 2
    except (ValueError, FileNotFoundError) as exc:
        print(f"{name()}: error: {one_line(exc)}", file=sys.stderr)
        return 2
    except OSError as exc:  # a folder that cannot be written, a full disk, ...
        where = f": {exc.filename}" if exc.filename else ""
        print(f"{name()}: error: {exc.strerror or one_line(exc)}{where}", file=sys.stderr)
        return 2
