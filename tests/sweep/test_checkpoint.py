import dataclasses
import json
import os
import signal
import subprocess
import sys
import time

import pytest
import xarray as xr

from wptskin.errors import InputError, WptskinWarning
from wptskin.sweep import cartesian, evaluate_design, run_sweep


class Counting:
    """evaluate_design that counts its calls, and can fail (like a kill) at one."""

    def __init__(self, stop_at=None):
        self.calls = 0
        self.stop_at = stop_at

    def __call__(self, design):
        self.calls += 1
        if self.calls == self.stop_at:
            raise KeyboardInterrupt  # what Ctrl-C does mid-sweep
        return evaluate_design(design)


def case_files(folder):
    return sorted(p.name for p in folder.glob("case-*.npz"))


def test_resume_after_sigkill_is_identical_to_an_uninterrupted_run(
        tmp_path, design, grid8, serial8, kanada_path, grid8_text, root):
    folder = tmp_path / "ckpt"
    code = ("from wptskin.iotools import read_design\n"
            "from wptskin.sweep import cartesian, run_sweep\n"
            f"run_sweep(read_design({str(kanada_path)!r}), cartesian({grid8_text}),\n"
            f"          checkpoint={str(folder)!r}, workers=1, progress=False)\n")
    proc = subprocess.Popen([sys.executable, "-c", code], cwd=root)
    try:
        deadline = time.monotonic() + 60
        while len(case_files(folder)) < 4 and proc.poll() is None:
            assert time.monotonic() < deadline, "the sweep subprocess made no progress"
            time.sleep(0.002)
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait()
    assert proc.returncode == -signal.SIGKILL, "the sweep finished before it was killed"
    done = case_files(folder)
    assert 4 <= len(done) < 8
    manifest = json.loads((folder / "manifest.json").read_text())
    assert manifest["grid_digest"] == grid8.digest() and manifest["n_cases"] == 8
    resumed = run_sweep(design, grid8, checkpoint=folder, workers=1, progress=False)
    xr.testing.assert_identical(resumed, serial8)
    assert len(case_files(folder)) == 8
    assert not [p for p in folder.iterdir() if p.name.startswith(".")]


def test_resume_computes_only_the_missing_cases(tmp_path, design, grid8, serial8):
    folder = tmp_path / "ckpt"
    first = Counting(stop_at=4)
    with pytest.raises(KeyboardInterrupt):
        run_sweep(design, grid8, checkpoint=folder, workers=1, progress=False,
                  evaluate=first)
    assert case_files(folder) == [f"case-{i:06d}.npz" for i in range(3)]
    again = Counting()
    resumed = run_sweep(design, grid8, checkpoint=folder, workers=1, progress=False,
                        evaluate=again)
    assert again.calls == 5
    xr.testing.assert_identical(resumed.drop_attrs(), serial8.drop_attrs())
    finished = Counting()
    run_sweep(design, grid8, checkpoint=folder, workers=1, progress=False, evaluate=finished)
    assert finished.calls == 0


def test_failed_cases_are_checkpointed_too(tmp_path, design):
    g = cartesian({"tx_rx_distance": ["0.5 mm", "1 cm"]})
    with pytest.warns(WptskinWarning, match="1 of 2"):
        first = run_sweep(design, g, checkpoint=tmp_path, workers=1, progress=False)
    assert len(case_files(tmp_path)) == 2
    with pytest.warns(WptskinWarning, match="1 of 2.*wires touch"):
        again = run_sweep(design, g, checkpoint=tmp_path, workers=1, progress=False)
    xr.testing.assert_identical(first, again)


def test_parallel_run_writes_the_same_checkpoint(tmp_path, design, grid8, serial8):
    ds = run_sweep(design, grid8, checkpoint=tmp_path, workers=2, progress=False)
    xr.testing.assert_identical(ds, serial8)
    assert len(case_files(tmp_path)) == 8


@pytest.mark.parametrize(("change", "match"), [
    ({"grid": cartesian({"tx.width": [0.02, 0.03]})}, "made for a different grid"),
    ({"outputs": ["coupling"]}, "made for different outputs"),
    ({"evaluate": Counting()}, "made with a different evaluate function"),
    ({"design": "other"}, "made for a different design"),
])
def test_a_mismatching_manifest_is_refused(tmp_path, design, change, match):
    g = cartesian({"tx.width": [0.02]})
    run_sweep(design, g, checkpoint=tmp_path, workers=1, progress=False)
    args = {"design": design, "grid": g, "checkpoint": tmp_path, "workers": 1,
            "progress": False, **change}
    if change.get("design") == "other":
        args["design"] = dataclasses.replace(design, sha256="0" * 64)
    with pytest.raises(InputError, match=f"must belong to this sweep; it was {match}"):
        run_sweep(**args)


def test_changed_values_of_the_same_file_are_refused(tmp_path, design):
    g = cartesian({"tx.width": [0.02]})
    run_sweep(design, g, checkpoint=tmp_path, workers=1, progress=False)
    moved = dataclasses.replace(design, body_length=0.61)
    with pytest.raises(InputError, match=r"different design \(same file, changed values\)"):
        run_sweep(moved, g, checkpoint=tmp_path, workers=1, progress=False)


def test_case_files_without_a_manifest_are_refused(tmp_path, design):
    (tmp_path / "case-000000.npz").write_bytes(b"")
    with pytest.raises(InputError, match="must hold a manifest.json"):
        run_sweep(design, cartesian({"tx.width": [0.02]}), checkpoint=tmp_path,
                  progress=False)
    (tmp_path / "file").write_text("x")
    with pytest.raises(InputError, match="must be a directory"):
        run_sweep(design, cartesian({"tx.width": [0.02]}), checkpoint=tmp_path / "file",
                  progress=False)
