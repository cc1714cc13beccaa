"""Writing files and output directories so that a failed or interrupted run leaves nothing that
looks complete.

- :func:`atomic_file`: a file is written under a temporary name beside its target and renamed into
  place only when whole (``os.replace``: atomic on one file system).
- :func:`staged_directory`: a run's outputs are written into ``.<name>.incomplete-<pid>`` beside the
  target directory; when the run succeeds a manifest (:data:`MANIFEST`, written last) lists what it
  wrote, and the staged directory replaces the target as a whole, so a re-run leaves no stale file
  of the run before. A directory without the manifest (or still named ``*.incomplete-*``) is not a
  finished run. Only a directory that is empty or holds an earlier run's manifest is replaced.

>>> import pathlib, tempfile
>>> target = pathlib.Path(tempfile.mkdtemp()) / "run"
>>> with staged_directory(target) as staging:
...     _ = (staging / "table.csv").write_text("a,b\\n")
>>> sorted(p.name for p in target.iterdir())
['manifest.json', 'table.csv']
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import shutil
import tempfile
from pathlib import Path

from aseismic.errors import InputError

MANIFEST = "manifest.json"
INCOMPLETE = ".incomplete-"
LOCK_SUFFIX = ".lock"
_LOCKS: dict[Path, int] = {}  # directory → the open file descriptor holding its lock


@contextlib.contextmanager
def atomic_file(path, field: str = "path"):
    """Yield a temporary path beside ``path`` (same suffix); rename it to ``path`` if the block
    succeeds, remove it if not. File-system faults become an InputError on ``field`` naming the path."""
    path = Path(path)
    _check_file_target(path, field)
    temporary = path.with_name(f".{path.stem}{INCOMPLETE}{os.getpid()}{path.suffix}")
    try:
        yield temporary
        os.replace(temporary, path)
    except OSError as exc:
        raise InputError(f"cannot write {path}: {exc.strerror or exc}", field=field) from None
    finally:
        with contextlib.suppress(FileNotFoundError):
            temporary.unlink()


def write_text(path, text: str, field: str = "path") -> Path:
    """Write ``text`` to ``path`` atomically; returns the path."""
    with atomic_file(path, field) as temporary:
        temporary.write_text(text)
    return Path(path)


def check_writable_file(path, field: str) -> Path:
    """Refuse early, before any work, a file target that cannot be written: an empty name, a
    directory, or a missing or read-only parent directory."""
    path = Path(path)
    _check_file_target(path, field)
    if not os.access(path.parent, os.W_OK):
        raise InputError(f"cannot write into {path.parent}: permission denied", field=field)
    return path


def check_output_directory(directory, field: str) -> Path:
    """Refuse early an output directory that cannot be made or replaced (see :func:`staged_directory`)."""
    if directory is None or str(directory).strip() == "":
        raise InputError("must name a directory, got an empty path", field=field)
    directory = Path(directory)
    if directory.exists() and not directory.is_dir():
        raise InputError(f"{directory} exists and is not a directory", field=field)
    if directory.is_dir() and not _replaceable(directory):
        raise InputError(f"{directory} holds files that are not an aseismic run's (no {MANIFEST}); "
                         "choose another directory", field=field)
    parent = _existing_ancestor(directory, field)
    if not os.access(parent, os.W_OK):
        raise InputError(f"cannot write into {parent}: permission denied", field=field)
    return directory


def lock_directory(directory, field: str) -> Path:
    """Take the lock of output ``directory`` for this process, until :func:`release_directories` or
    the process ends: a second run on the same directory at the same time is refused, an InputError
    on ``field`` naming the directory and the process that holds it. The lock is the kernel's
    (``flock``) on a file named by the directory's real path in the temporary directory's
    ``aseismic-locks/``: nothing is written beside the directory (a run refused later leaves no
    trace), and a killed run leaves no lock behind. Where the platform has no ``flock`` nothing is
    locked."""
    try:
        import fcntl
    except ImportError:  # not POSIX
        return Path(directory)
    directory = _real(Path(directory))
    if directory in _LOCKS:
        return directory
    folder = Path(tempfile.gettempdir()) / "aseismic-locks"
    lock = folder / f"{hashlib.sha256(str(directory).encode()).hexdigest()[:32]}{LOCK_SUFFIX}"
    try:
        folder.mkdir(mode=0o1777, exist_ok=True)
        descriptor = os.open(lock, os.O_RDWR | os.O_CREAT, 0o666)
    except OSError as exc:
        raise InputError(f"cannot make the lock {lock} of {directory}: {exc.strerror or exc}", field=field) from None
    try:
        fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        holder = os.pread(descriptor, 32, 0).decode(errors="replace").strip() or "unknown"
        os.close(descriptor)
        raise InputError(f"{directory} is in use by another aseismic run (process {holder}); wait for it to "
                         "finish or choose another directory", field=field) from None
    os.ftruncate(descriptor, 0)
    os.pwrite(descriptor, str(os.getpid()).encode(), 0)
    _LOCKS[directory] = descriptor
    return directory


def _real(path: Path) -> Path:
    """``path`` absolute, with the symbolic links of its existing part resolved (the rest may not
    exist yet): one directory has one name however it is written."""
    path = path.absolute()
    existing, rest = path, []
    while not existing.exists() and existing != existing.parent:
        rest.append(existing.name)
        existing = existing.parent
    return existing.resolve().joinpath(*reversed(rest))


def release_directories() -> None:
    """Let go of every lock :func:`lock_directory` took."""
    while _LOCKS:
        _, descriptor = _LOCKS.popitem()
        os.close(descriptor)  # closing the descriptor releases its flock


@contextlib.contextmanager
def staged_directory(directory, field: str = "output.directory", manifest: dict | None = None):
    """Yield a staging directory; on success write the manifest and put the staging directory in
    place of ``directory``; on failure (or interrupt) remove it and leave ``directory`` as it was."""
    directory = check_output_directory(directory, field)
    staging = directory.with_name(f".{directory.name}{INCOMPLETE}{os.getpid()}")
    try:
        shutil.rmtree(staging, ignore_errors=True)
        staging.mkdir(parents=True)
        yield staging
        _write_manifest(staging, manifest or {})
        _swap_in(staging, directory)
    except OSError as exc:
        raise InputError(f"cannot write {exc.filename or directory}: {exc.strerror or exc}", field=field) from None
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def _check_file_target(path: Path, field: str) -> None:
    if str(path).strip() == "" or path.name == "":
        raise InputError("must name a file, got an empty path", field=field)
    if path.is_dir():
        raise InputError(f"{path} is a directory", field=field)
    if not path.parent.is_dir():
        raise InputError(f"directory {path.parent} does not exist", field=field)


def _replaceable(directory: Path) -> bool:
    return (directory / MANIFEST).is_file() or not any(directory.iterdir())


def _existing_ancestor(path: Path, field: str) -> Path:
    path = path.absolute()
    while not path.exists():
        path = path.parent
    if not path.is_dir():
        raise InputError(f"{path} is a file, not a directory", field=field)
    return path


def _write_manifest(staging: Path, details: dict) -> None:
    files = sorted(str(p.relative_to(staging)) for p in staging.rglob("*") if p.is_file())
    (staging / MANIFEST).write_text(json.dumps({"complete": True, "files": files, **details}, indent=2,
                                               default=str))


def _swap_in(staging: Path, directory: Path) -> None:
    previous = directory.with_name(f".{directory.name}.previous-{os.getpid()}")
    if directory.exists():
        os.replace(directory, previous)
    try:
        os.replace(staging, directory)
    except OSError:
        if previous.exists():
            os.replace(previous, directory)
        raise
    shutil.rmtree(previous, ignore_errors=True)
