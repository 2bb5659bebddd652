"""numba's kernel cache falls back to a user folder when the package cannot be written."""

import os
import shutil
import stat
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from wptskin.runtime import numba_cache
from wptskin.runtime.numba_cache import use_writable_cache, writable_folder


@pytest.fixture
def no_numba_dir(monkeypatch):
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    numba_config = sys.modules.get("numba.core.config")
    if numba_config is not None:
        monkeypatch.setattr(numba_config, "CACHE_DIR", numba_config.CACHE_DIR)


def test_numbas_own_choice_stands_when_it_can_write(tmp_path, monkeypatch, no_numba_dir):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "given"))
    assert use_writable_cache(tmp_path / "a_file" / "src") is None  # the user's folder
    monkeypatch.delenv("NUMBA_CACHE_DIR")
    assert use_writable_cache(tmp_path / "src") is None  # __pycache__ can be written
    assert (tmp_path / "src" / "__pycache__").is_dir() and "NUMBA_CACHE_DIR" not in os.environ


def test_an_unwritable_source_folder_sends_the_cache_to_wptskins_folder(
        tmp_path, monkeypatch, no_numba_dir):
    (tmp_path / "a_file").write_text("x")
    source = tmp_path / "a_file" / "src"  # under a file: unwritable for root too
    assert not writable_folder(source / "__pycache__")
    monkeypatch.setenv("WPTSKIN_CACHE_DIR", str(tmp_path / "cache"))
    assert use_writable_cache(source) == tmp_path / "cache" / "numba"
    assert os.environ["NUMBA_CACHE_DIR"] == str(tmp_path / "cache" / "numba")
    if "numba.core.config" in sys.modules:  # numba already loaded reads its config
        assert sys.modules["numba.core.config"].CACHE_DIR == str(tmp_path / "cache" / "numba")


def test_without_a_writable_user_folder_a_private_temporary_one(tmp_path, monkeypatch,
                                                                 no_numba_dir):
    (tmp_path / "a_file").write_text("x")
    monkeypatch.setenv("WPTSKIN_CACHE_DIR", str(tmp_path / "a_file" / "cache"))
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path / "tmp"))
    (tmp_path / "tmp").mkdir()
    folder = use_writable_cache(tmp_path / "a_file" / "src")
    uid = os.getuid()
    assert folder == tmp_path / "tmp" / f"wptskin-{uid}-numba"
    assert stat.S_IMODE(folder.stat().st_mode) == 0o700
    # a folder of that name that others may write is never used (numba's cache is code)
    os.chmod(folder, 0o777)
    monkeypatch.delenv("NUMBA_CACHE_DIR")
    other = use_writable_cache(tmp_path / "a_file" / "src")
    assert other != folder and other.parent == tmp_path / "tmp"
    assert stat.S_IMODE(other.stat().st_mode) == 0o700
    assert numba_cache.writable_folder(other)


def test_a_read_only_installation_still_runs_check_and_compiles(tmp_path, root,
                                                                 make_read_only):
    """issue 19 point 6: numba refused ('no locator available') when nothing was writable."""
    package = tmp_path / "site"
    shutil.copytree(root / "wptskin", package / "wptskin",
                    ignore=shutil.ignore_patterns("__pycache__"))
    # a kernel of the read-only installation's own, quick to compile
    (package / "probe.py").write_text("import numba\n\n\n@numba.njit(cache=True)\n"
                                      "def twice(x):\n    return 2 * x\n")
    (tmp_path / "a_file").write_text("x")
    if not make_read_only(package):
        pytest.skip("running as root without chattr +i: nothing here makes a folder "
                    "read-only for this process")
    prefix = [sys.executable]
    env = {k: v for k, v in os.environ.items()
           if k not in ("NUMBA_CACHE_DIR", "XDG_CACHE_HOME", "WPTSKIN_CACHE_DIR")}
    env.update(HOME=str(tmp_path / "a_file" / "home"),  # numba's own user folder fails
               WPTSKIN_CACHE_DIR=str(tmp_path / "cache"), PYTHONPATH=str(package))

    def run(*argv):
        return subprocess.run([*prefix, *argv], cwd=package, env=env, capture_output=True,
                              text=True)

    alone = run("-c", "import probe")  # numba alone: the failure of the issue
    assert alone.returncode != 0 and "no locator available" in alone.stderr
    check = run("-m", "wptskin.cli", "check", str(root / "coil_designs" / "kanada2025.toml"))
    assert check.returncode == 0, check.stderr
    assert "DC resistance" in check.stdout
    done = run("-c", "import wptskin.em as em, wptskin.em.inductance, wptskin.em.metal, "
               "probe; print(em.__file__, probe.twice(21))")
    assert done.returncode == 0, done.stderr
    where, value = done.stdout.split()
    assert Path(where).is_relative_to(package) and value == "42"  # the read-only copy ran
    assert [p.name.split("-")[0] for p in (tmp_path / "cache" / "numba").rglob("*.nbi")
            ] == ["probe.twice"]  # numba cached it in wptskin's folder
    assert not list(package.rglob("*.nbi"))
