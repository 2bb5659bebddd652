"""The design report's time: before and after, cold, warm and after one TX edit.

Run with ``python benchmarks/bench_report.py`` (about 7 minutes on 2 cores). Every run is
the real command, ``python -m wptskin.cli report DESIGN -o FOLDER`` (HTML and PDF), in a
fresh process, timed by wall clock and by CPU seconds (user + system of the process and
the children it waited for):

- ``before``: the code at ``--baseline`` (default: the commit issue 17 was filed
  against), checked out in a temporary git worktree and run once untimed first so that
  its numba kernels are compiled, as a user's second report would find them;
- ``cold``: this checkout with a new, empty disk cache (numba's own cache warm);
- ``warm``: again, with the cache the cold run filled;
- ``tx edit``: the same design file edited in place, its ``[tx] width`` changed (4 cm ->
  4.5 cm for the shipped design), with the warm cache: what a user waits for after
  editing one dimension. (Cold, warm and this run read a copy of the design in a
  scratch folder, so that the edit does not touch the repository.)

Each kind runs ``--repeat`` times (default 3; the TX edit each time from a copy of the
warm cache) and the fastest is reported, with every run's wall time: on a shared machine
one run of the same report varies by up to 30 %. It prints wall and CPU seconds, each
section's time (``--verbose``), and the ratios against ``before`` with the targets of
issue 17 (cold at least 3x, the TX edit at least 10x faster). ``--no-baseline`` skips the
old code.
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).parents[1]
BASELINE = "21135ca"  # main when issue 17 was filed (the README then said 68 s)
TARGETS = {"cold": 3.0, "tx edit": 10.0}


def run_report(source: Path, design: Path, cache: Path, output: Path,
               verbose: bool = True) -> dict:
    """One report in a fresh process: wall and CPU seconds and the section times.

    ``verbose``: ask for the section times (the baseline's report has no --verbose).
    """
    # Python's bytecode cache on, as in a user's install (a sandbox may turn it off with
    # PYTHONDONTWRITEBYTECODE: every run then compiles wptskin's 140 modules, 0.3-0.5 s).
    env = {key: value for key, value in os.environ.items()
           if key != "PYTHONDONTWRITEBYTECODE"}
    env |= {"PYTHONPATH": str(source), "WPTSKIN_CACHE_DIR": str(cache)}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "wptskin.cli", "report", str(design),
                           "-o", str(output), *["--verbose"] * verbose], env=env, cwd=source,
                          capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode not in (0, 1):  # 1: a section could not be built (said in it)
        raise SystemExit(f"the report failed:\n{done.stderr[-2000:]}")
    sections = {m[1]: float(m[2]) for m in re.finditer(
        r"^\s+(\w+)\s+(?:ok|failed)\s+([\d.]+) s$", done.stdout + done.stderr, re.M)}
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {"wall": wall, "cpu": cpu, "sections": sections}


def project_copy(design: Path, folder: Path) -> Path:
    """A copy of ``design`` in ``folder/<design's folder name>``, read as the original is.

    The copy sits beside links to the folders its relative paths reach
    (``../measurements``), so that it reads as the original does and nothing is written
    into the repository.
    """
    home = folder / design.parent.name
    home.mkdir(parents=True)
    for sibling in design.parent.parent.iterdir():
        if sibling.is_dir() and sibling != design.parent:
            (folder / sibling.name).symlink_to(sibling)
    copy = home / design.name
    shutil.copyfile(design, copy)
    return copy


def widen_tx(design: Path) -> None:
    """Edit the design file in place, its [tx] width 0.5 cm wider, as a user would."""
    text = design.read_text(encoding="utf-8")
    tx = text.index("[tx]")
    found = re.compile(r'^width = "([\d.]+) cm"', re.M).search(text, tx)
    if found is None:
        raise SystemExit(f"{design}: no [tx] width in cm to edit")
    wider = f'width = "{float(found[1]) + 0.5:g} cm"'
    design.write_text(text[:found.start()] + wider + text[found.end():], encoding="utf-8")


def best(runs: list[dict]) -> dict:
    """The fastest of repeated runs (by wall time), with each run's wall time kept."""
    fastest = min(runs, key=lambda r: r["wall"])
    return {**fastest, "walls": [r["wall"] for r in runs]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--design", type=Path, default=ROOT / "coil_designs" / "kanada2025.toml")
    parser.add_argument("--baseline", default=BASELINE, help="git revision of 'before'")
    parser.add_argument("--no-baseline", action="store_true", help="skip the old code")
    parser.add_argument("--repeat", type=int, default=3,
                        help="runs of each kind, the fastest reported (default 3)")
    args = parser.parse_args()
    design = args.design.resolve()
    repeat = range(max(1, args.repeat))
    runs = {}
    with tempfile.TemporaryDirectory() as scratch:
        scratch = Path(scratch)
        if not args.no_baseline:
            old = scratch / "before"
            subprocess.run(["git", "worktree", "add", "--detach", "-q", str(old),
                            args.baseline], cwd=ROOT, check=True)
            try:
                old_design = old / design.relative_to(ROOT)
                run_report(old, old_design, scratch / "c0", scratch / "r0", False)  # compile
                runs["before"] = best([run_report(old, old_design, scratch / f"c1-{k}",
                                                  scratch / "r1", False) for k in repeat])
            finally:
                subprocess.run(["git", "worktree", "remove", "--force", str(old)], cwd=ROOT,
                               check=False)
        run_report(ROOT, design, scratch / "warm-up", scratch / "r2")  # numba's cache
        cache = scratch / "cache"
        copy = project_copy(design, scratch / "project")
        cold = []
        for _ in repeat:  # each from an empty cache; the last one's is kept
            shutil.rmtree(cache, ignore_errors=True)
            cold.append(run_report(ROOT, copy, cache, scratch / "r3"))
        runs["cold"] = best(cold)
        runs["warm"] = best([run_report(ROOT, copy, cache, scratch / "r4") for _ in repeat])
        widen_tx(copy)
        edits = []
        for k in repeat:  # each from the cache as the warm runs left it
            edited = scratch / f"cache-edit-{k}"
            shutil.copytree(cache, edited)
            edits.append(run_report(ROOT, copy, edited, scratch / "r5"))
        runs["tx edit"] = best(edits)
        shutil.rmtree(scratch / "warm-up", ignore_errors=True)
    names = list(dict.fromkeys(n for r in runs.values() for n in r["sections"]))
    print(f"report of {design.name} (each run a new process; CPU includes its children)")
    print(f"{'':<14}" + "".join(f"{name:>10}" for name in runs))
    for name in names:
        print(f"{name:<14}" + "".join(f"{r['sections'].get(name, float('nan')):10.1f}"
                                      for r in runs.values()))
    print(f"{'wall [s]':<14}" + "".join(f"{r['wall']:10.1f}" for r in runs.values()))
    print(f"{'CPU [s]':<14}" + "".join(f"{r['cpu']:10.1f}" for r in runs.values()))
    for name, r in runs.items():
        print(f"{name}: the fastest of {len(r['walls'])} runs; their walls "
              + ", ".join(f"{w:.1f}" for w in r["walls"]) + " s")
    if "before" in runs:
        base = runs["before"]
        for name, target in TARGETS.items():
            wall = base["wall"] / runs[name]["wall"]
            cpu = base["cpu"] / runs[name]["cpu"]
            print(f"{name}: {wall:.1f}x faster by wall time, {cpu:.1f}x by CPU time "
                  f"(target {target:g}x: {'met' if wall >= target else 'MISSED'})")


if __name__ == "__main__":
    main()
