"""The code passes ruff (configured in pyproject.toml); ruff comes with the test extras."""

import shutil
import subprocess
import sys
from pathlib import Path


def test_ruff_is_clean(root):
    exe = shutil.which("ruff", path=str(Path(sys.executable).parent)) or shutil.which("ruff")
    assert exe is not None, "ruff is part of the test extras; install with .[test]"
    run = subprocess.run([exe, "check", "wptskin", "tests", "benchmarks"], cwd=root,
                         capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stdout + run.stderr
