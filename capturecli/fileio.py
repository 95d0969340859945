"""Atomic file output: write under a temporary name in the same directory, rename when complete.

A crash or a kill never leaves a half-written file under the final name (the old file, if any, stays).
Output locations are checked first, so a bad `-o` is bad input (exit 2), not an internal error:
- a directory, a missing or unwritable parent, a name longer than the file system allows;
- an existing target that is not a regular file (a FIFO, a device such as /dev/null, a socket): renaming a
  finished file over it would replace it, so it is refused;
- a target that is one of the command's inputs (compared by device and inode, so `x/../x/post.mcap`,
  symlinks and hard links are caught): writing it would destroy the input.

Inputs are known in two ways: passed to `check_output_path(path, inputs=...)`, or recorded by the readers
(`note_input`, called by the scenario and artifact readers) while a `guard_inputs()` scope is open (the CLI
opens one around every command).

Temporary names are `.NAME.XXXXXXXX.partial` beside the output; a run killed with SIGKILL leaves one, and
the next write of the same output removes those whose writer process is gone (`remove_stale_partials`).
"""

from __future__ import annotations

import errno
import fcntl
import os
import stat
import tempfile
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from pathlib import Path
from typing import IO, Any

from capturecli import interrupts
from capturecli.errors import BadInput, CaptureError, NoSpace, StageFailed

FileId = tuple[int, int]  # (st_dev, st_ino)

# Inputs read in the current guard scope, by identity -> the path as given (None: no scope open).
_INPUTS: ContextVar[dict[FileId, str] | None] = ContextVar("capture_inputs", default=None)
_WRITTEN: ContextVar[list[Path] | None] = ContextVar("capture_written", default=None)  # published outputs
PARTIAL_SUFFIX = ".partial"
LEGACY_SUFFIX = ".tmp"  # `.NAME.PID.tmp`, what replay wrote before it used `.partial` names
# errors of writing itself (the disk, the quota, the file system), reported against the output path
WRITE_ERRNOS = (errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EFBIG, errno.EIO)


def file_id(path: str | Path) -> FileId | None:
    """(device, inode) of the file `path` names (symlinks followed), or None if there is none."""
    try:
        st = os.stat(path)
    except (OSError, ValueError):
        return None
    return st.st_dev, st.st_ino


def note_input(path: str | Path) -> None:
    """Record that the current command reads `path` (no effect outside a guard_inputs() scope)."""
    inputs = _INPUTS.get()
    if inputs is None:
        return
    fid = file_id(path)
    if fid is not None:
        inputs.setdefault(fid, str(path))


@contextmanager
def guard_inputs() -> Iterator[None]:
    """A scope in which every output path is refused if it names a file read as an input in the scope."""
    token, token_written = _INPUTS.set({}), _WRITTEN.set([])
    try:
        yield
    finally:
        _INPUTS.reset(token)
        _WRITTEN.reset(token_written)


def _kind_of(mode: int) -> str:
    for test, name in ((stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"), (stat.S_ISDIR, "a directory")):
        if test(mode):
            return name
    return "not a regular file"


def check_output_path(path: str | Path, *, inputs: Iterable[str | Path] = ()) -> Path:
    """The output path, if a file can be written there without destroying anything else; else BadInput
    naming what is wrong (see the module docstring for the checks)."""
    p = Path(path)
    try:
        st = os.stat(p)
    except FileNotFoundError:
        st = None
    except NotADirectoryError:
        raise BadInput(f"{p}: cannot write here; a part of this path is a file, not a directory.") from None
    except OSError as e:
        if e.errno == errno.ENAMETOOLONG:
            raise BadInput(f"{p}: a name in this path is too long for the file system (a file name is "
                           f"{len(os.fsencode(p.name))} bytes long; at most 255 are allowed).") from None
        raise BadInput(f"{p}: cannot write here ({e.strerror}).") from None
    if st is not None and stat.S_ISDIR(st.st_mode):
        raise BadInput(f"{p}: this is a directory; give a file name to write.")
    if st is not None and not stat.S_ISREG(st.st_mode):
        raise BadInput(f"{p}: this is {_kind_of(st.st_mode)}, not a regular file; capture writes a complete "
                       "file and renames it into place, which would replace it. Give a regular file name.")
    if st is not None:
        fid = (st.st_dev, st.st_ino)
        given = {file_id(i): str(i) for i in inputs}
        same = given.get(fid) or (_INPUTS.get() or {}).get(fid)
        if same is not None:
            raise BadInput(f"{p}: this is an input of the command (the same file as {same}); writing the "
                           "output there would overwrite it. Give another output name.")
    parent = p.parent
    if parent.exists() and not parent.is_dir():
        raise BadInput(f"{p}: cannot write here; {parent} is a file, not a directory.")
    if not parent.is_dir():
        raise BadInput(f"{p}: cannot write here; the directory {parent} does not exist.")
    name_max = _name_max(parent)
    if len(os.fsencode(p.name)) > name_max:
        raise BadInput(f"{p}: the file name is {len(os.fsencode(p.name))} bytes long; this file system allows "
                       f"{name_max}. Give a shorter name.")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise BadInput(f"{p}: cannot write here; the directory {parent} is not writable.")
    return p


def ensure_output_dir(path: str | Path, *, create: bool = True) -> Path:
    """Create (if needed) a directory to write outputs into; BadInput naming the path if it is a file, lies
    under a file, has a name too long for its file system, or cannot be created or written. With
    create=False only the checks that need no directory run (before the inputs are read)."""
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise BadInput(f"{p}: this is a file, not a directory; give a directory to write into.")
    for parent in p.parents:
        if parent.exists():
            if not parent.is_dir():
                raise BadInput(f"{p}: cannot create this directory; {parent} is a file, not a directory.")
            break
    for part in p.parts:
        if len(os.fsencode(part)) > 255:
            raise BadInput(f"{p}: the name {part[:40]!r}... is {len(os.fsencode(part))} bytes long; file systems "
                           "allow 255. Give a shorter name.")
    if not create:
        return p
    try:
        p.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise os_error(p, e) from None
    if not os.access(p, os.W_OK | os.X_OK):
        raise BadInput(f"{p}: cannot write into this directory (no permission, or a read-only file system).")
    return p


LOCK_FILE = ".capture.lock"


@contextmanager
def locked_dir(directory: Path, what: str) -> Iterator[None]:
    """Hold an exclusive lock on an output directory (flock on DIR/.capture.lock, released when the process
    ends, however it ends) for the block; if another process holds it, BadInput naming it."""
    path = directory / LOCK_FILE
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
    except OSError as e:
        raise os_error(path, e) from None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 64, 0).decode(errors="replace").strip() or "?"
            raise BadInput(f"{directory}: another {what} is writing into this directory (process {holder}); wait "
                           "for it to finish or give another output directory.") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, str(os.getpid()).encode(), 0)
        yield
    finally:
        os.close(fd)  # releases the lock


def _name_max(directory: Path) -> int:
    """The longest file name (bytes) the directory's file system allows; room is kept for the temporary
    name `.NAME.XXXXXXXX.partial` (19 bytes more)."""
    try:
        limit = os.pathconf(directory, "PC_NAME_MAX")
    except (OSError, ValueError):
        limit = 255
    return max(1, limit - 19)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def os_error(path: str | Path, e: OSError) -> BadInput | NoSpace:
    """The user-facing error of an OSError while writing `path`: NoSpace for a full disk or quota, else
    BadInput (a read-only file system, permissions, a name too long, ...)."""
    if e.errno in (errno.ENOSPC, errno.EDQUOT):
        return NoSpace(f"no space left on {path} ({e.strerror}); free some space or write elsewhere. "
                       "Nothing was written under the final name.")
    if e.errno == errno.EROFS:
        return BadInput(f"{path}: cannot write here; the file system is read-only.")
    if e.errno == errno.EFBIG:
        return BadInput(f"{path}: the file is larger than this file system allows ({e.strerror}).")
    return BadInput(f"{path}: cannot write here ({e.strerror or e}).")


def write_failure(path: str | Path, detail: str) -> CaptureError:
    """The error for a library that failed to write `path` without an OSError (e.g. Rerun's writer thread):
    NoSpace when the file system is full, else StageFailed quoting the library."""
    directory = Path(path).parent
    try:
        st = os.statvfs(directory)
        full = st.f_bavail * st.f_frsize < 1024 * 1024
    except OSError:
        full = False
    if full:
        return NoSpace(f"no space left on {path} (the file system of {directory} is full); free some space or "
                       "write elsewhere. Nothing was written under the final name.")
    return StageFailed(f"{path}: could not be written ({detail}). Nothing was written under the final name.")


def partial_prefix(final: Path) -> str:
    """The prefix of the temporary names of `final`'s writers."""
    return f".{final.name}."


def remove_stale_partials(final: Path) -> list[Path]:
    """Remove the temporary files a killed writer of `final` left (`.NAME.*.partial` whose owner process,
    whose number is the first part of the random middle, is gone). Returns what was removed."""
    removed: list[Path] = []
    prefix = partial_prefix(final)
    try:
        names = os.listdir(final.parent)
    except OSError:
        return removed
    for name in names:
        suffix = next((x for x in (PARTIAL_SUFFIX, LEGACY_SUFFIX) if name.endswith(x)), None)
        if not name.startswith(prefix) or suffix is None:
            continue
        middle = name[len(prefix):-len(suffix)]
        if suffix == LEGACY_SUFFIX and not middle.isdigit():
            continue
        pid_text = middle.split("-", 1)[0]
        if pid_text.isdigit() and _alive(int(pid_text)):
            continue  # another writer is at work on it
        try:
            (final.parent / name).unlink()
            removed.append(final.parent / name)
        except OSError:
            pass
    return removed


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _temporary(final: Path) -> tuple[int, str]:
    """A new temporary file beside `final`: (fd, path), named `.NAME.PID-RANDOM.partial`."""
    remove_stale_partials(final)
    try:
        return tempfile.mkstemp(prefix=f"{partial_prefix(final)}{os.getpid()}-", suffix=PARTIAL_SUFFIX,
                                dir=final.parent)
    except OSError as e:
        raise os_error(final, e) from None


def _publish(tmp: str, final: Path) -> None:
    """Give the finished temporary file the usual permissions and rename it to `final` (unless the command
    was interrupted meanwhile: an interrupted command publishes nothing more)."""
    os.chmod(tmp, 0o666 & ~_umask())
    check_output_path(final)  # the target may have changed (into a directory, a FIFO, ...) meanwhile
    interrupts.check()
    os.replace(tmp, final)
    written = _WRITTEN.get()
    if written is not None:
        written.append(final)


def written_files() -> list[Path]:
    """The files published (renamed into place, complete) in the current guard_inputs() scope."""
    return list(_WRITTEN.get() or [])


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A temporary path beside `path` to write (by name: Rerun, matplotlib, or atomic_file); when the block
    ends without an exception it is fsynced and renamed to `path`, otherwise deleted."""
    final = check_output_path(path)
    fd, tmp = _temporary(final)
    os.close(fd)
    try:
        try:
            yield Path(tmp)
            fd = os.open(tmp, os.O_RDONLY)
            try:
                os.fsync(fd)
            finally:
                os.close(fd)
            _publish(tmp, final)
        except OSError as e:
            if e.errno in WRITE_ERRNOS:
                raise os_error(final, e) from None
            raise
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


@contextmanager
def atomic_file(path: str | Path, mode: str = "wb") -> Iterator[IO[Any]]:
    """Open a temporary file next to `path` for writing; on success flush, fsync, give it the usual
    permissions and rename it to `path`; on any exception (or interrupt) delete it."""
    with atomic_path(path) as tmp, open(tmp, mode) as f:
        yield f
        f.flush()


def write_text_atomic(path: str | Path, text: str) -> None:
    """Write a text file atomically."""
    with atomic_file(path, "w") as f:
        f.write(text)
