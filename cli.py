"""The command lines' conventions (``run.py``, ``threeD/exercise_5_graph.py``): an error is one
line on stderr and exit status 2, an interrupt one line and 130 (SIGTERM: 143), never a
traceback; files are cleaned up on the way out because every writer uses ``outputs``."""

from __future__ import annotations

import argparse
import os
import signal
import sys
from collections.abc import Callable
from contextlib import suppress
from typing import NoReturn


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose errors are a single line on stderr and exit status 2."""

    def error(self, message: str):
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(2)


class Terminated(BaseException):
    """SIGTERM, raised in the main thread so that ``finally`` blocks clean up."""


# The signals that end a run. The first one raises (KeyboardInterrupt or Terminated); one that
# comes while that one's cleanup and line run, or once the run is over, is only noted, so that
# neither is interrupted in turn and the status is the one the line announces.
ENDING = (signal.SIGINT, signal.SIGTERM)
_installed = False
_over = False  # the run's work is over: it only reports and exits
_ended: list[int] = []  # the signals received; the first one ends the run


def _on_signal(signum, frame):
    """SIGINT or SIGTERM: the first one, during the run, raises KeyboardInterrupt or
    ``Terminated``; any other is noted."""
    _ended.append(signum)
    if len(_ended) == 1 and not _over:
        raise KeyboardInterrupt if signum == signal.SIGINT else Terminated


def install_signal_handlers() -> None:
    """Interrupts end a run cleanly: SIGINT raises KeyboardInterrupt even when the shell started
    the process with SIGINT ignored, SIGTERM raises ``Terminated``. The first one wins: two in
    quick succession give one line and the status of the first."""
    global _installed
    _installed = True
    for signum in ENDING:
        signal.signal(signum, _on_signal)


def _hold_signals() -> None:
    """From here the run only reports and exits: interrupts are noted, not raised (when the
    handlers are ours; a test calling ``guarded`` keeps its own)."""
    global _over
    if _installed:
        _over = True


def run(main: Callable[[], int]) -> NoReturn:
    """The program's entry point: the signal handlers, then ``main()``, then exit with its
    status. The exit skips the interpreter's shutdown, which would give SIGINT and SIGTERM
    back their default action (a signal arriving then would kill the process and change its
    status); every file was closed and every temporary removed by the run itself."""
    install_signal_handlers()
    try:
        status = main()
    except SystemExit as exc:  # the parser: --help, or a usage error already printed
        status = exc.code if isinstance(exc.code, int) else 0 if exc.code is None else 2
        if isinstance(exc.code, str):
            print(exc.code, file=sys.stderr)
    _hold_signals()
    for stream in (sys.stdout, sys.stderr):
        with suppress(OSError, ValueError):  # a closed pipe
            stream.flush()
    os._exit(status)


# The longest error line printed (a message quoting a huge value is cut).
MAX_LINE = 600


def one_line(exc: BaseException) -> str:
    """An error's message on one line, cut to ``MAX_LINE`` characters."""
    text = " ".join(str(exc).split())
    return text if len(text) <= MAX_LINE else text[: MAX_LINE - 3] + "..."


def guarded(body: Callable[[], int], name: Callable[[], str]) -> int:
    """``body()``'s exit status, or the status of the error it raised, reported in one line
    prefixed by ``name()`` (the program and, once parsed, its subcommand). Once ``body`` is
    over, interrupts wait until the process has exited (``_hold_signals``)."""
    try:
        status = body()
        _hold_signals()
    except BaseException as exc:
        _hold_signals()
        return _report(exc, name)
    return status


def _report(exc: BaseException, name: Callable[[], str]) -> int:
    """Print the one line of ``exc`` and return its exit status; other exceptions (a parser's
    SystemExit, a bug) go on. After a signal its exception may come back as another (an
    ImportError when it interrupted a compiled module's loading): the signal decides."""
    if _ended and not _over and not isinstance(exc, SystemExit):
        exc = KeyboardInterrupt() if _ended[0] == signal.SIGINT else Terminated()
    if isinstance(exc, KeyboardInterrupt):
        print(f"{name()}: interrupted; no file was left half-written", file=sys.stderr)
        return 130
    if isinstance(exc, Terminated):
        print(f"{name()}: terminated; no file was left half-written", file=sys.stderr)
        return 143
    if isinstance(exc, MemoryError):
        print(f"{name()}: error: out of memory; ask for less work (see --help)", file=sys.stderr)
        return 2
    if isinstance(exc, RecursionError):
        print(f"{name()}: error: the input is nested too deeply", file=sys.stderr)
        return 2
    if isinstance(exc, (ValueError, FileNotFoundError)):
        print(f"{name()}: error: {one_line(exc)}", file=sys.stderr)
        return 2
    if isinstance(exc, OSError):  # a folder that cannot be written, a full disk, ...
        where = f": {exc.filename}" if exc.filename else ""
        print(f"{name()}: error: {exc.strerror or one_line(exc)}{where}", file=sys.stderr)
        return 2
    raise exc


# --- what every subcommand's options and output share (``exercises.registry``'s modules) ---


def done(*paths) -> None:
    """Print each file written, one ``wrote <path>`` line each."""
    for path in paths:
        print(f"wrote {path}")


def progress(command: str) -> Callable[[str], None]:
    """A progress callback printing ``<command>: <line>`` at once."""
    return lambda line: print(f"{command}: {line}", flush=True)


def option(parser, flag: str, kind, default, text: str, **kwargs) -> None:
    """``parser.add_argument(flag, type=kind, default=default, help=text, ...)``."""
    parser.add_argument(flag, type=kind, default=default, help=text, **kwargs)


def file_path(text: str):
    """A file argument as a Path; an empty one is refused (Path('') would be the folder '.')."""
    from pathlib import Path

    if not text.strip():
        raise argparse.ArgumentTypeError("must name a file, got an empty path")
    return Path(text)


def map_option(parser, default, text: str = "map JSON") -> None:
    """``--map``: a map file of twoD/ (``default``, a path)."""
    option(parser, "--map", file_path, default, text)


def shortcut_option(parser) -> None:
    """``--shortcut``: shorten the planned path by certified shortcuts too."""
    text = "also shorten the path by certified shortcuts (cost, time, dense re-check in JSON)"
    parser.add_argument("--shortcut", action="store_true", help=text)


def k_option(parser, default: str) -> None:
    """``--k``: a number of neighbours or a k rule (``twoD.k_rules``)."""
    text = f"neighbours: a number or 5, 10, logn, 10logn, n/10, kprm (default {default}; "
    option(parser, "--k", str, default, text + "logarithms natural, rounded up)")
