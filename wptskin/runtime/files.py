"""Files that several processes may write at once: temporary names, clean-up, a lock.

- :func:`temporary_beside` makes the temporary file of an atomic write, named
  ``.STEM-tmp-HOST-PID-XXXXXXXX.SUFFIX`` beside its target: the name says which process
  (``PID``, on the host whose name hashes to ``HOST``) is writing it.
- :func:`remove_stale_temporaries` removes the temporary files of one target that no
  running process can still be writing (:func:`is_stale`), so that a killed writer's
  leftovers go on the next write instead of staying forever; a live writer's file is kept.
- :func:`folder_lock` holds an exclusive lock on a folder (a sweep's checkpoint) for as
  long as a block runs, or refuses at once, naming the process that holds it.

A leaf module: it imports nothing of wptskin but :mod:`wptskin.errors`.
"""

from __future__ import annotations

import hashlib
import os
import re
import socket
import tempfile
import time
from contextlib import contextmanager, suppress
from functools import cache
from pathlib import Path

from wptskin.errors import InputError

__all__ = ["HOST", "STALE_AFTER", "LEGACY_STALE_AFTER", "LOCK_NAME", "temporary_beside",
           "remove_stale_temporaries", "is_stale", "process_alive", "process_started",
           "folder_lock"]

#: This host's tag in temporary names: 6 hex digits of the sha256 of its name.
HOST = hashlib.sha256(socket.gethostname().encode()).hexdigest()[:6]

#: Age [s] after which any temporary file is stale, whoever wrote it (no write of
#: wptskin's lasts a day; this also covers other hosts, whose processes cannot be seen).
STALE_AFTER = 24 * 3600.0

#: Age [s] after which a temporary file of the older naming, without a process in its
#: name (``.STEM-XXXXXXXX.SUFFIX``), is stale.
LEGACY_STALE_AFTER = 3600.0

#: The name of a locked folder's lock file.
LOCK_NAME = ".wptskin.lock"

# a process's start time is known to about a clock tick and the boot time to a second
_START_SLACK = 2.0
_RANDOM = "[a-z0-9_]{8}"  # tempfile's random part


def temporary_beside(target: str | os.PathLike, suffix: str | None = None
                     ) -> tuple[int, Path]:
    """Create the (empty) temporary file of a write of ``target``, in its folder.

    Parameters
    ----------
    target : str or path-like
        The file that will be written; its folder must exist.
    suffix : str, optional
        The temporary file's suffix; default the target's (writers that infer the format
        from the name need it).

    Returns
    -------
    fd : int
        An open descriptor of the new file (the caller closes it).
    path : pathlib.Path
        ``.STEM-tmp-HOST-PID-XXXXXXXX.SUFFIX`` beside ``target``.
    """
    target = Path(target)
    suffix = target.suffix if suffix is None else suffix
    fd, name = tempfile.mkstemp(prefix=f"{_prefix(target)}{HOST}-{os.getpid()}-",
                                suffix=suffix, dir=target.parent)
    return fd, Path(name)


def _prefix(target: Path) -> str:
    """``.STEM-tmp-``: one leading dot, none after it, so the suffix stays the target's."""
    return f".{target.stem.lstrip('.')}-tmp-"


def remove_stale_temporaries(target: str | os.PathLike, suffix: str | None = None,
                             legacy_prefix: str | None = None) -> list[Path]:
    """Remove the temporary files of ``target`` left by writers that were stopped.

    A temporary file named by :func:`temporary_beside` for ``target`` (with ``suffix``) is
    removed when :func:`is_stale` says so; one of the older naming (``legacy_prefix``,
    eight random characters, ``suffix``) when it is older than :data:`LEGACY_STALE_AFTER`.
    Files that vanish meanwhile or cannot be removed are left to the next write.

    Parameters
    ----------
    target : str or path-like
        The file whose temporaries are looked for, in its folder.
    suffix : str, optional
        As for :func:`temporary_beside`.
    legacy_prefix : str, optional
        The prefix of the older naming; default ``".STEM-"``.

    Returns
    -------
    list of pathlib.Path
        The files removed.
    """
    target = Path(target)
    suffix = target.suffix if suffix is None else suffix
    legacy_prefix = f".{target.stem}-" if legacy_prefix is None else legacy_prefix
    ours = re.compile(rf"{re.escape(_prefix(target))}([0-9a-f]{{6}})-(\d+)-{_RANDOM}"
                      rf"{re.escape(suffix)}")
    legacy = re.compile(rf"{re.escape(legacy_prefix)}{_RANDOM}{re.escape(suffix)}")
    removed = []
    now = time.time()
    starts = (_prefix(target), legacy_prefix)
    try:  # names first (cheap in a folder of many files), then only candidates' stat
        names = [n for n in os.listdir(target.parent) if n.startswith(starts)]
    except OSError:
        return removed
    for name in names:
        path = target.parent / name
        try:
            if match := ours.fullmatch(name):
                stale = is_stale(match.group(1), int(match.group(2)),
                                 path.lstat().st_mtime, now)
            elif legacy.fullmatch(name):
                stale = now - path.lstat().st_mtime > LEGACY_STALE_AFTER
            else:
                continue
            if stale and path.is_file() and not path.is_symlink():
                path.unlink()
                removed.append(path)
        except OSError:
            continue  # gone already, or not ours to remove
    return removed


def is_stale(host: str, pid: int, modified: float, now: float | None = None) -> bool:
    """Whether a temporary file written by process ``pid`` on ``host`` is abandoned.

    It is when it is older than :data:`STALE_AFTER`; or, written on this host, when its
    process has ended, or when the process now holding that pid started after the file
    was last written (the pid was reused).

    Parameters
    ----------
    host : str
        The host tag of the file's name (:data:`HOST` for this host).
    pid : int
        The writer's process id.
    modified : float
        The file's modification time [s since the epoch].
    now : float, optional
        The current time [s since the epoch]; default :func:`time.time`.
    """
    now = time.time() if now is None else now
    if now - modified > STALE_AFTER:
        return True
    if host != HOST:
        return False  # another host's processes cannot be seen from here
    if not process_alive(pid):
        return True
    started = process_started(pid)
    return started is not None and modified < started - _START_SLACK


def process_alive(pid: int) -> bool:
    """Whether a process of this id runs on this host (a zombie does not; unknown: True)."""
    if pid <= 0:
        return False
    if os.name == "nt":  # pragma: no cover - Windows
        return _windows_alive(pid)
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True  # it exists, but belongs to another user
    try:
        state = _proc_stat(pid)[0]
    except (OSError, IndexError):
        return True  # no /proc (not Linux): the signal said it exists
    return state not in ("Z", "X")


def process_started(pid: int) -> float | None:
    """When process ``pid`` started [s since the epoch]; None where unknown (not Linux)."""
    try:
        ticks = int(_proc_stat(pid)[19])  # field 22 of /proc/PID/stat, counted from 3
        return _boot_time() + ticks / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError, AttributeError):
        return None


def _proc_stat(pid: int) -> list[str]:
    """The fields of ``/proc/PID/stat`` after the command name: state, ppid, ..."""
    text = Path(f"/proc/{pid}/stat").read_text(encoding="ascii", errors="replace")
    return text[text.rindex(")") + 2:].split()


@cache
def _boot_time() -> float:
    for line in Path("/proc/stat").read_text(encoding="ascii").splitlines():
        if line.startswith("btime "):
            return float(line.split()[1])
    raise ValueError("no btime in /proc/stat")


def _windows_alive(pid: int) -> bool:  # pragma: no cover - Windows
    import ctypes

    kernel32 = ctypes.WinDLL("kernel32", use_last_error=True)
    handle = kernel32.OpenProcess(0x1000, False, pid)  # PROCESS_QUERY_LIMITED_INFORMATION
    if not handle:
        return ctypes.get_last_error() == 5  # ERROR_ACCESS_DENIED: it exists
    try:
        code = ctypes.c_ulong()
        if not kernel32.GetExitCodeProcess(handle, ctypes.byref(code)):
            return True
        return code.value == 259  # STILL_ACTIVE
    finally:
        kernel32.CloseHandle(handle)


# ---------------------------------------------------------------------------------------
# the folder lock

_WINDOWS_BYTE = 1 << 20  # the byte locked on Windows, past the holder's record
_HELD: set[int] = set()  # descriptors of the locks this process holds


def _forget_locks_in_child() -> None:
    """After a fork: close the child's copies of our lock files, without unlocking.

    A flock belongs to the open file, which a forked child shares; closing the copies
    leaves the lock to the parent alone, so that it ends with the parent (a killed
    sweep's orphaned workers do not keep its folder locked).
    """
    for fd in _HELD:
        try:
            os.close(fd)
        except OSError:
            pass
    _HELD.clear()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_forget_locks_in_child)


def _lock_backend() -> str:
    """The system call that locks a lock file here: ``"msvcrt"`` or ``"fcntl"``.

    ``"msvcrt"`` on Windows (``msvcrt.locking`` of one byte), else ``"fcntl"``
    (``fcntl.flock`` of the whole file). One place, so that a test can take either path.
    """
    return "msvcrt" if os.name == "nt" else "fcntl"


def _try_lock(fd: int) -> bool:
    if _lock_backend() == "msvcrt":
        import msvcrt

        os.lseek(fd, _WINDOWS_BYTE, os.SEEK_SET)
        try:
            msvcrt.locking(fd, msvcrt.LK_NBLCK, 1)
        except OSError:
            return False
        return True
    import errno
    import fcntl

    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as err:
        if err.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
            return False
        raise
    return True


def _unlock(fd: int) -> None:
    if _lock_backend() == "msvcrt":
        import msvcrt

        os.lseek(fd, _WINDOWS_BYTE, os.SEEK_SET)
        msvcrt.locking(fd, msvcrt.LK_UNLCK, 1)
        return
    import fcntl

    fcntl.flock(fd, fcntl.LOCK_UN)


def _holder(path: Path) -> str:
    """Who holds the lock at ``path``, from its record (waiting briefly for it)."""
    record: dict[str, str] = {}
    for _ in range(20):  # the holder writes its record just after locking
        try:
            text = path.read_text(encoding="utf-8", errors="replace")
        except OSError:
            text = ""
        record = dict(line.split("=", 1) for line in text.splitlines() if "=" in line)
        if "pid" in record:
            break
        time.sleep(0.025)
    pid = record.get("pid", "")
    if not pid.isdigit():
        return "another process (its pid unknown)"
    notes = [f"since {record['since']}"] if "since" in record else []
    if int(pid) == os.getpid():
        notes.insert(0, "this process")
    elif record.get("host") not in (None, socket.gethostname()):
        notes.insert(0, f"on host {record['host']!r}")
    elif not process_alive(int(pid)):
        notes.append("it has ended, but worker processes it started still run")
    return f"pid {pid}" + (f" ({'; '.join(notes)})" if notes else "")


@contextmanager
def folder_lock(folder: str | os.PathLike, argument: str, user: str = "process"):
    """Hold an exclusive lock on an existing folder while the block runs, or refuse.

    The lock is the operating system's (``flock`` on POSIX, ``msvcrt.locking`` on
    Windows) on the file :data:`LOCK_NAME` in the folder, which records the holder's pid,
    host and start time. The system releases it when its process ends, however it ends,
    so a killed holder leaves no lock to break. The lock file is removed on release.

    Parameters
    ----------
    folder : str or path-like
        The folder to lock (it must exist).
    argument : str
        How the message names the folder's argument (``"`checkpoint`"``).
    user : str, optional
        What kind of process uses such folders (``"sweep"``), for the message.

    Raises
    ------
    InputError
        At once, if another process (or another lock of this one) holds the folder: the
        message names the folder and the holder's pid.
    """
    folder = Path(folder)
    path = folder / LOCK_NAME
    for _ in range(100):
        try:
            fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
        except OSError as err:
            raise InputError(f"{argument} {str(folder)!r} must be a folder this process can "
                             f"write, to hold its lock file {LOCK_NAME}; got "
                             f"{err.strerror or err}.") from err
        if not _try_lock(fd):
            os.close(fd)
            raise InputError(f"{argument} {str(folder)!r} must not be in use by another "
                             f"{user}; its lock file {LOCK_NAME} is held by {_holder(path)}. "
                             f"Wait for that to end, or use another folder.")
        try:  # a holder that was releasing may have removed the file we opened
            if os.path.samestat(os.fstat(fd), os.stat(path)):
                break
        except FileNotFoundError:
            pass
        _unlock(fd)
        os.close(fd)
    else:  # pragma: no cover - a hundred releases in a row
        raise InputError(f"{argument} {str(folder)!r} must be lockable; its lock file "
                         f"{LOCK_NAME} kept being replaced.")
    _HELD.add(fd)
    try:
        since = time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime())
        record = f"pid={os.getpid()}\nhost={socket.gethostname()}\nsince={since}\n"
        os.ftruncate(fd, 0)
        os.lseek(fd, 0, os.SEEK_SET)
        os.write(fd, record.encode())
        yield path
    finally:
        # POSIX: removed while still locked, so that a waiter then finds a new file.
        # Windows removes no open file: after closing it, unless a waiter has opened it
        # meanwhile (then it stays, and is theirs).
        while_open = _lock_backend() != "msvcrt"
        if while_open:
            with suppress(OSError):
                os.unlink(path)
        _HELD.discard(fd)
        try:
            _unlock(fd)
        finally:
            os.close(fd)
        if not while_open:
            with suppress(OSError):
                os.unlink(path)
