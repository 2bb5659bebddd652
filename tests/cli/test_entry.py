"""The console entry point: leaves with the command's code, its objects frozen for gc."""

import gc
import subprocess
import sys

import pytest

import wptskin.cli


def test_entry_leaves_with_the_commands_code_and_freezes_the_run(monkeypatch):
    monkeypatch.setattr(wptskin.cli, "main", lambda: 3)
    try:
        with pytest.raises(SystemExit) as left:
            wptskin.cli.entry()
        assert left.value.code == 3
        assert gc.get_freeze_count() > 0  # the last collections skip the run's objects
    finally:
        gc.unfreeze()


def test_a_command_run_as_a_module_writes_its_output_and_code(tmp_path, root):
    """python -m wptskin.cli: the output is complete and the code is the command's."""
    out = tmp_path / "coils.cir"
    done = subprocess.run([sys.executable, "-m", "wptskin.cli", "link",
                           str(root / "coil_designs" / "kanada2025.toml"), "--spice",
                           str(out)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.endswith(f"wrote {out}\n") and "link at 6.78 MHz" in done.stdout
    assert out.read_text().rstrip().endswith(".ENDS kanada2025")
    bad = subprocess.run([sys.executable, "-m", "wptskin.cli", "check", str(tmp_path)],
                         capture_output=True, text=True)
    assert bad.returncode == 1 and bad.stderr.startswith("wptskin: error:")
