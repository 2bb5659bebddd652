"""Cases per second of a sweep, serial against all local cores, and the speed-up.

Run with ``python benchmarks/bench_sweep.py``. It sweeps the TX width (7 values, 2-8 cm)
against the TX-RX distance (4 values, 0.5-2 cm) of ``coil_designs/kanada2025.toml``:
28 cases, and then the 240-case grid tx.width (12) x tx_rx_distance (5) x tx.turns (4)
serially. The serial run is in-process (``workers=1``); the parallel one uses a process
pool on every core (``workers=None``), its time including the pool's start. Both results
are checked identical; each time is the best of three (the machine may be busy). A first
small run warms the numba kernels, so that neither timed run pays for compilation.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parents[1]))

import xarray as xr  # noqa: E402

from wptskin.iotools import read_design  # noqa: E402
from wptskin.sweep import cartesian, run_sweep  # noqa: E402

ROOT = Path(__file__).parents[1]


def main() -> None:
    design = read_design(ROOT / "coil_designs" / "kanada2025.toml")
    grid = cartesian({"tx.width": {"start": "2 cm", "stop": "8 cm", "num": 7},
                      "tx_rx_distance": {"start": "0.5 cm", "stop": "2 cm", "num": 4}})
    run_sweep(design, cartesian({"tx.width": [0.03]}), workers=1, progress=False)  # warm-up
    cores = os.cpu_count() or 1
    rows = []
    results = []
    for label, workers in (("serial", 1), (f"{cores} cores", None)):
        best = float("inf")
        for _ in range(3):  # best of three: the machine may be busy with other work
            start = time.perf_counter()
            result = run_sweep(design, grid, workers=workers, progress=False)
            best = min(best, time.perf_counter() - start)
        results.append(result)
        rows.append((label, best))
    xr.testing.assert_identical(results[0], results[1])
    n = len(grid)
    print(f"{n} cases (tx.width x tx_rx_distance), {cores} cores")
    print(f"{'run':>10s} {'time':>8s} {'cases/s':>8s} {'speed-up':>9s}")
    for label, t in rows:
        print(f"{label:>10s} {t:7.2f}s {n / t:8.2f} {rows[0][1] / t:9.2f}")
    big = cartesian({"tx.width": {"start": "2 cm", "stop": "8 cm", "num": 12},
                     "tx_rx_distance": {"start": "0.5 cm", "stop": "2.5 cm", "num": 5},
                     "tx.turns": [1, 2, 3, 4]})
    wall, cpu = time.perf_counter(), time.process_time()
    run_sweep(design, big, workers=1, progress=False)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    print(f"{len(big)} cases (tx.width 12 x tx_rx_distance 5 x tx.turns 4), serial: {wall:.2f} s "
          f"wall, {cpu:.2f} s CPU, {len(big) / wall:.1f} cases/s, "
          f"{1e3 * cpu / len(big):.1f} ms CPU per case")


if __name__ == "__main__":
    main()
