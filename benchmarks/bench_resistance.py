"""What the exact proximity model costs against Ferreira's, per coil and per link.

Run with ``python benchmarks/bench_resistance.py``. For the shipped design's TX and RX it
prints the time of ``ac_resistance`` with each proximity model: the first call on a new
filament (the field sampling, the cross-section search and, for ``"exact"``, the solves of
cross-sections not seen before), a first call on a new filament whose cross-sections are
already solved (a sweep point with another width or length), and a repeated call; then a
multipole solve of the RX cross-section alone, and ``Link.resistance`` over 201
frequencies in the ISM band. Ratios within one run are what count: the machine is shared.
The cross-section solves limit BLAS to one thread themselves
(:func:`wptskin.em.multipole.one_blas_thread`: their small dense solves lose to thread
start-up and spin-waiting), so OPENBLAS_NUM_THREADS need not be set by hand.
"""

from __future__ import annotations

import dataclasses
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parents[1]))

from wptskin.em import ac_resistance  # noqa: E402
from wptskin.em import resistance as resistance_module  # noqa: E402
from wptskin.em.multipole import parallel_wire_resistance  # noqa: E402
from wptskin.iotools import read_design  # noqa: E402
from wptskin.link import Link  # noqa: E402

DESIGN = Path(__file__).parents[1] / "coil_designs" / "kanada2025.toml"


def median_time(fn, repeat=5, setup=None):
    """Median seconds of fn(*setup()) over ``repeat`` calls (setup untimed)."""
    times = []
    for _ in range(repeat):
        args = () if setup is None else setup()
        start = time.perf_counter()
        fn(*args)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    design = read_design(DESIGN)
    f0 = design.frequency
    rows = []
    for role, winding in (("TX", design.tx), ("RX", design.rx)):
        for model in ("none", "ferreira", "exact"):
            def new_coil(winding=winding, name=role):  # untimed: a fresh filament
                return (winding.filament(name),)

            def cold(coil, model=model):
                resistance_module._cross_section_forms.cache_clear()
                ac_resistance(coil, f0, model)

            coil = winding.filament(role)
            ac_resistance(coil, f0, model)
            rows.append((role, model, median_time(cold, setup=new_coil),
                         median_time(lambda c, m=model: ac_resistance(c, f0, m),
                                     setup=new_coil),
                         median_time(lambda c=coil, m=model: ac_resistance(c, f0, m), 50),
                         ac_resistance(coil, f0, model)))
    print(f"{'coil':4} {'model':9} {'new, cold [ms]':>15} {'new, cached [ms]':>17} "
          f"{'repeat [ms]':>12} {'R [ohm]':>9}")
    for role, model, cold, warm, again, r in rows:
        print(f"{role:4} {model:9} {cold * 1e3:15.2f} {warm * 1e3:17.2f} {again * 1e3:12.3f} "
              f"{r:9.4f}")
    rx = design.rx
    centres = [[k * rx.pitch, 0.0] for k in range(4)]
    solve = median_time(lambda: parallel_wire_resistance(
        centres, rx.wire_radius, rx.conductor.conductivity, f0), 20)
    print(f"\nRX cross-section alone (4 wires, parallel_wire_resistance): {solve * 1e3:.2f} ms")
    band = np.linspace(6.765e6, 6.795e6, 201)
    for model in ("ferreira", "exact"):
        d = dataclasses.replace(design, proximity=model)

        def new_link(d=d):  # untimed: the coils and their inductances
            resistance_module._cross_section_forms.cache_clear()
            return (Link.from_design(d),)

        link = Link.from_design(d)
        link.resistance(band)
        print(f"Link.resistance, 201 frequencies, {model:8}: new link, cold cache "
              f"{median_time(lambda k: k.resistance(band), 3, new_link) * 1e3:7.1f} ms, "
              f"repeated {median_time(lambda k=link: k.resistance(band), 20) * 1e3:.2f} ms")


if __name__ == "__main__":
    main()
