"""Time of the whole design report for the paper's design (issue 9 target: under 2 min on
2 cores).

Run with ``python benchmarks/bench_report.py``. It times every section of the report
(``wptskin.report.build``) once, then the whole report written to a temporary folder
(HTML and PDF), and prints a table of seconds and shares; the last line compares the
total with the target. A warm-up run of one small study loads the numba kernels first,
as a user's second report would find them.
"""

from __future__ import annotations

import sys
import tempfile
import time
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parents[1]))

from wptskin import studies  # noqa: E402
from wptskin.iotools import read_design  # noqa: E402
from wptskin.report.build import write_design_report  # noqa: E402

TARGET = 120.0


def main() -> None:
    design = read_design(Path(__file__).parents[1] / "coil_designs" / "kanada2025.toml")
    warnings.simplefilter("ignore")
    studies.power(design)  # warm-up
    rows = []
    for name, run in studies.STUDIES.items():
        start = time.perf_counter()
        run(design)
        rows.append((f"study {name}", time.perf_counter() - start))
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        write_design_report(design, folder, progress=False)
        total = time.perf_counter() - start
    print(f"{'step':<22} {'seconds':>8}")
    for name, seconds in rows:
        print(f"{name:<22} {seconds:8.2f}")
    print(f"{'whole report':<22} {total:8.2f}")
    print(f"target {TARGET:.0f} s: {'met' if total < TARGET else 'MISSED'} "
          f"({total / TARGET:.2f} of it)")


if __name__ == "__main__":
    main()
