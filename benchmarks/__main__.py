"""``python -m benchmarks [name ...]``: run the speed benchmarks and print their figures.

Each ``benchmarks/bench_<name>.py`` module exposes ``main()``, which prints its own figures.
With no names, every benchmark runs in alphabetical order.
"""

import importlib
import pkgutil
import sys
from pathlib import Path


def main(argv: list[str]) -> int:
    here = Path(__file__).resolve().parent
    available = sorted(
        m.name.removeprefix("bench_")
        for m in pkgutil.iter_modules([str(here)])
        if m.name.startswith("bench_")
    )
    names = argv or available
    unknown = [n for n in names if n not in available]
    if unknown:
        print(f"benchmarks: unknown {unknown}; choose from {available}", file=sys.stderr)
        return 2
    for name in names:
        print(f"## {name}", flush=True)
        importlib.import_module(f"benchmarks.bench_{name}").main()
        print()
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
    import run  # noqa: E402  (the package root, first on the path above)

    run.one_blas_thread()  # as the command line runs the planners
    sys.exit(main(sys.argv[1:]))
