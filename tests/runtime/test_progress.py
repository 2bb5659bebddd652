"""Progress bars show on a terminal, never in a pipe, never under --quiet."""

import io
import sys

import numpy as np

from wptskin.cli import main
from wptskin.runtime.progress import progress, quiet


def test_a_bar_on_a_terminal_none_in_a_pipe_none_when_quiet(monkeypatch, terminal):
    shown = terminal()
    assert list(progress(range(3), "bending", "radius")) == [0, 1, 2]
    assert "bending" in shown.getvalue()
    pipe = io.StringIO()
    monkeypatch.setattr(sys, "stderr", pipe)
    assert list(progress(range(3), "bending", "radius")) == [0, 1, 2]
    assert pipe.getvalue() == ""
    shown = terminal()
    with quiet():
        assert list(progress(range(3), "bending", "radius")) == [0, 1, 2]
    assert list(progress(range(3), "bending", "radius", enabled=False)) == [0, 1, 2]
    assert shown.getvalue() == ""
    with quiet(False):  # not quiet: the bar shows
        list(progress(range(3), "gait", "posture"))
    assert "gait" in shown.getvalue()


def test_commands_show_their_loops_and_quiet_silences_them(terminal, kanada_path):
    shown = terminal()
    assert main(["posture", str(kanada_path), "--study", "fitting"]) == 0
    assert "serpenoid fit" in shown.getvalue()
    silent = terminal()
    assert main(["--quiet", "posture", str(kanada_path), "--study", "fitting"]) == 0
    assert silent.getvalue() == ""


def test_the_report_shows_its_sections_on_a_terminal_only(monkeypatch, terminal, tmp_path,
                                                          kanada_path):
    args = ["report", str(kanada_path), "--sections", "coils", "--no-pdf"]
    shown = terminal()
    assert main([*args, "-o", str(tmp_path / "a")]) == 0
    assert "report" in shown.getvalue() and "coils" in shown.getvalue()
    for argv in ([*args, "--quiet"], ["--quiet", *args]):
        silent = terminal()
        assert main([*argv, "-o", str(tmp_path / str(len(argv)))]) == 0
        assert silent.getvalue() == ""
    pipe = io.StringIO()
    monkeypatch.setattr(sys, "stderr", pipe)
    assert main([*args, "-o", str(tmp_path / "b")]) == 0
    assert "section/s" not in pipe.getvalue()


def test_a_large_metal_mesh_shows_its_assembly(monkeypatch, terminal):
    import wptskin.em.metal as metal
    from wptskin.geometry.bodies import plate

    body = plate(0.04, 0.04, 1e-3, center=(0, 0, 0), cells=12)
    monkeypatch.setattr(metal, "_ROWS", 64)
    monkeypatch.setattr(metal, "_PROGRESS_BRANCHES", 100)
    shown = terminal()
    full = metal.branch_inductance(body.segments, 0.2 * body.widths)
    assert "metal mesh" in shown.getvalue()
    monkeypatch.setattr(metal, "_ROWS", len(full))  # one block: the same matrix
    assert np.array_equal(metal.branch_inductance(body.segments, 0.2 * body.widths), full)


def test_the_first_run_compiles_the_kernels_ahead_with_a_bar(monkeypatch, terminal, tmp_path,
                                                              kanada_path):
    import wptskin.em.kernel_cache as kernel_cache

    ran = []
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))  # the note goes beside it
    monkeypatch.setattr(kernel_cache, "GROUPS", {"a": lambda: ran.append("a"),
                                                 "b": lambda: ran.append("b")})
    assert not kernel_cache.kernels_cached()
    shown = terminal()
    import wptskin.runtime.pool

    monkeypatch.setattr(wptskin.runtime.pool, "pool_context", lambda preload=(): _no_processes())
    assert main(["link", str(kanada_path)]) == 0
    assert sorted(ran) == ["a", "b"] and kernel_cache.kernels_cached()
    assert "compiling the inductance kernels" in shown.getvalue()
    assert "compiling kernels (first run)" in shown.getvalue()
    assert main(["link", str(kanada_path)]) == 0 and len(ran) == 2  # noted: not again
    (tmp_path / "wptskin-kernels.json").write_text('{"stamp": "other source"}')
    assert not kernel_cache.kernels_cached()  # the kernels' source changed
    assert main(["check", str(kanada_path)]) == 0 and len(ran) == 2  # check needs none


def _no_processes():
    raise OSError("no processes in this sandbox")


def test_the_kernels_compile_in_worker_processes(tmp_path, root):
    # A new process with a new numba cache, as on a fresh install: the two groups
    # compile in two workers, numba writes both modules' kernels, and the note says so.
    import os
    import subprocess

    from wptskin.em.kernel_cache import KERNEL_MODULES

    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    code = ("from wptskin.em.kernel_cache import compile_kernels, kernels_cached; "
            "compile_kernels(progress=False); print(kernels_cached())")
    done = subprocess.run([sys.executable, "-c", code], env=env, cwd=root,
                          capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "True"
    written = {p.name.split(".")[0] for p in tmp_path.rglob("*.nbi")}
    assert set(KERNEL_MODULES) <= written
