"""The folder lock's Windows branch (``msvcrt.locking``), run on any system with a fake
``msvcrt`` that keeps Windows' rules: a byte range locked through one descriptor refuses
``LK_NBLCK`` through any other (``OSError``, EACCES, as the C runtime's ``_locking``
fails), and ``LK_UNLCK`` must name a byte its descriptor holds."""

import errno
import os
import re
import types

import pytest

from wptskin.errors import InputError
from wptskin.runtime import files
from wptskin.runtime.files import LOCK_NAME, folder_lock


class FakeMsvcrt(types.ModuleType):
    """``msvcrt.locking`` and its modes, recording every call."""

    LK_UNLCK, LK_LOCK, LK_NBLCK, LK_RLCK, LK_NBRLCK = range(5)  # the C runtime's values

    def __init__(self):
        super().__init__("msvcrt")
        self.calls = []  # (fd, mode, file position, bytes, refused)
        self.held = {}  # (device, inode, first byte) -> the descriptor that locked it

    def locking(self, fd, mode, nbytes):
        assert nbytes == 1 and mode in (self.LK_NBLCK, self.LK_UNLCK), (mode, nbytes)
        stat, where = os.fstat(fd), os.lseek(fd, 0, os.SEEK_CUR)
        key = (stat.st_dev, stat.st_ino, where)
        refused = (key in self.held) if mode == self.LK_NBLCK else self.held.get(key) != fd
        self.calls.append((fd, mode, where, nbytes, refused))
        if refused:
            raise OSError(errno.EACCES, "Permission denied")
        if mode == self.LK_NBLCK:
            self.held[key] = fd
        else:
            del self.held[key]


def as_on_windows(monkeypatch) -> FakeMsvcrt:
    """Lock as on Windows from now on: the fake ``msvcrt`` imported, no ``flock`` allowed."""
    fcntl = pytest.importorskip("fcntl")  # POSIX: the guard that flock is never called
    fake = FakeMsvcrt()
    monkeypatch.setitem(__import__("sys").modules, "msvcrt", fake)
    monkeypatch.setattr(files, "_lock_backend", lambda: "msvcrt")
    monkeypatch.setattr(fcntl, "flock", lambda *a: pytest.fail("flock on Windows"))
    return fake


@pytest.fixture()
def windows(monkeypatch):
    """The lock as on Windows (:func:`as_on_windows`) for the whole test."""
    return as_on_windows(monkeypatch)


def refusal(folder) -> str:
    """The message of a second lock of ``folder`` while this process holds it, with its
    folder and time written as placeholders."""
    with folder_lock(folder, "`checkpoint`", "sweep"):
        with pytest.raises(InputError) as info:
            with folder_lock(folder, "`checkpoint`", "sweep"):
                pytest.fail("locked twice")
    message = str(info.value).replace(repr(str(folder)), "FOLDER")
    return re.sub(r"\d{4}-\d\d-\d\d \d\d:\d\d:\d\d UTC", "TIME", message)


def test_the_backend_is_chosen_by_the_platform(monkeypatch):
    assert files._lock_backend() == ("msvcrt" if os.name == "nt" else "fcntl")
    with monkeypatch.context() as patch:  # os.name only for the call: pathlib reads it
        patch.setattr(os, "name", "nt")
        chosen = files._lock_backend()
    assert chosen == "msvcrt"


def test_a_second_holder_is_refused_as_on_posix(tmp_path, monkeypatch):
    posix_folder, windows_folder = tmp_path / "posix", tmp_path / "windows"
    posix_folder.mkdir()
    windows_folder.mkdir()
    monkeypatch.setattr(files, "_lock_backend", lambda: "fcntl")  # the reference: flock
    posix = refusal(posix_folder)
    windows = as_on_windows(monkeypatch)
    windows_message = refusal(windows_folder)
    assert windows_message == posix  # the same one line, word for word
    assert windows_message == (
        f"`checkpoint` FOLDER must not be in use by another sweep; its lock file {LOCK_NAME} "
        f"is held by pid {os.getpid()} (this process; since TIME). Wait for that to end, or "
        "use another folder.")
    # one byte past the record (which stays readable), locked, refused, unlocked
    (first, lock, at, n, ok), (second, again, at2, n2, no), (fd, unlock, at3, n3, ok3) = (
        windows.calls)
    assert (lock, again, unlock) == (windows.LK_NBLCK, windows.LK_NBLCK, windows.LK_UNLCK)
    assert at == at2 == at3 == files._WINDOWS_BYTE and n == n2 == n3 == 1
    assert fd == first != second and (ok, no, ok3) == (False, True, False)
    assert windows.held == {}
    # both paths leave the folder as they found it: the lock file removed on release
    assert sorted(os.listdir(windows_folder)) == sorted(os.listdir(posix_folder)) == []


def test_the_record_is_written_and_the_lock_is_free_after(tmp_path, windows):
    with pytest.raises(KeyboardInterrupt), folder_lock(tmp_path, "`x`") as lock:
        record = lock.read_text()
        assert record.startswith(f"pid={os.getpid()}\nhost=") and "\nsince=" in record
        assert len(windows.held) == 1
        raise KeyboardInterrupt  # released however the block ends
    assert windows.held == {} and not (tmp_path / LOCK_NAME).exists()
    with folder_lock(tmp_path, "`x`"):  # and free again
        assert len(windows.held) == 1
    assert [c[1] for c in windows.calls] == [windows.LK_NBLCK, windows.LK_UNLCK] * 2
