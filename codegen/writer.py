"""Writing a generated tree all-or-nothing.

The new tree is staged beside the output directory and swapped in with one atomic
``renameat2(RENAME_EXCHANGE)``, so a reader (or a crash) sees either the complete
old set or the complete new set. Files the generator does not own (build outputs,
caches) are carried over, hard-linked into the staged tree so that the live one stays
complete until the swap. ``MANIFEST`` lists the owned files and their hashes.
"""

from __future__ import annotations

import contextlib
import ctypes
import fcntl
import hashlib
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

from wallspec.spec.errors import Refusal

MANIFEST = "MANIFEST"
_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def manifest(files: dict[str, bytes], header: str) -> bytes:
    lines = [f"# {header}", "# sha256  path", *(f"{hashlib.sha256(files[p]).hexdigest()}  {p}" for p in sorted(files))]
    return ("\n".join(lines) + "\n").encode()


def owned(out: Path) -> set[str]:
    """The paths MANIFEST in ``out`` lists (empty without one)."""
    try:
        text = (out / MANIFEST).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return set()
    return {line.split("  ", 1)[1] for line in text.splitlines() if "  " in line and not line.startswith("#")}


def stale(out: Path, files: dict[str, bytes]) -> list[str]:
    """Owned paths whose content on disk differs from ``files`` (missing, changed or obsolete)."""
    wrong = []
    for rel, data in sorted(files.items()):
        try:
            if (out / rel).read_bytes() != data:
                wrong.append(rel)
        except OSError:
            wrong.append(rel)
    wrong += sorted(p for p in owned(out) - set(files) if (out / p).exists())
    return wrong


def _exchange(a: Path, b: Path) -> None:
    libc = ctypes.CDLL(None, use_errno=True)
    renameat2 = getattr(libc, "renameat2", None)
    if renameat2 is not None:
        if renameat2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
            return
        errno = ctypes.get_errno()
        if errno not in (22, 38, 95):  # EINVAL, ENOSYS, EOPNOTSUPP: no exchange here
            raise OSError(errno, os.strerror(errno), str(b))
    # Portable fallback: two renames. A crash between them leaves no `b` but its old tree
    # in `.<b>.previous`, which the next write_tree puts back before anything else.
    backup = _previous(b)
    os.rename(b, backup)
    os.rename(a, b)
    os.rename(backup, a)


def _previous(out: Path) -> Path:
    return out.with_name(f".{out.name}.previous")


@contextlib.contextmanager
def _locked(directory: Path) -> Iterator[None]:
    fd = os.open(directory, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)


def _foreign(out: Path, owned: set[str]) -> list[str]:
    """Top-most entries under ``out`` that hold no owned file (e.g. rust/target)."""
    ancestors = {str(Path(p).parents[i]) for p in owned for i in range(len(Path(p).parents) - 1)}
    found: list[str] = []
    for root, dirs, names in os.walk(out):
        rel_root = os.path.relpath(root, out)
        for name in [*dirs, *names]:
            rel = name if rel_root == "." else f"{rel_root}/{name}"
            if rel not in owned and rel not in ancestors:
                found.append(rel)
        dirs[:] = [d for d in dirs if (d if rel_root == "." else f"{rel_root}/{d}") in ancestors]
    return found


def _carry_over(source: Path, target: Path) -> None:
    """Give the staged tree the foreign entry ``source`` without taking it from the live one.

    Hard links rather than a move: until the exchange the live tree must stay complete, or
    a crash in between would lose its build outputs and caches. After the exchange the old
    names leave with the old tree and the files live on in the new one.
    """
    target.parent.mkdir(parents=True, exist_ok=True)
    try:
        if source.is_dir() and not source.is_symlink():
            shutil.copytree(source, target, symlinks=True, copy_function=os.link)
        else:
            os.link(source, target, follow_symlinks=False)
    except OSError:  # no hard links on this file system: move it, and a crash before the exchange loses it
        if target.is_dir() and not target.is_symlink():
            shutil.rmtree(target)
        else:
            target.unlink(missing_ok=True)
        os.rename(source, target)


def _fsync_write(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())


class Refused(Refusal):
    """The output directory is not one this writer may replace; nothing was written."""


def _check_target(out: Path, manifest_owner: bool) -> None:
    if out.exists() and not out.is_dir():
        raise Refused(f"{out} exists and is not a directory", "choose a directory")
    if not out.is_dir() or not any(out.iterdir()):
        return
    has_manifest = (out / MANIFEST).is_file()
    if manifest_owner and not has_manifest:
        raise Refused(
            f"{out} holds files but no {MANIFEST}: it is not a generated tree", "choose a new or empty directory"
        )
    if not manifest_owner and has_manifest:
        raise Refused(f"{out} is a generated tree ({MANIFEST})", "choose another directory")


def _target(out: Path) -> Path:
    """The directory to replace: a symlink is followed (its target is swapped, the link stays)."""
    out = out.absolute()
    if out.is_symlink():
        try:
            out = out.resolve(strict=True)
        except (OSError, RuntimeError):  # dangling, or a loop (RuntimeError before Python 3.13)
            raise Refused(
                f"{out} is a symlink to nothing that exists", "point it at a directory, or remove it"
            ) from None
    if out.parent == out:
        raise Refused(f"{out} is a file system root", "choose a directory below it")
    if os.path.ismount(out):
        raise Refused(f"{out} is a mount point, which cannot be swapped for the new tree", "give a directory inside it")
    return out


def check_replaceable(out: Path) -> Path:
    """Raise Refused, as write_tree would at the end, for an ``out`` it can never replace (a
    dangling symlink, a file system root, a mount point): a long job checks this first.
    Returns the directory write_tree would replace (a symlink's target)."""
    return _target(out)


def _remove(entry: Path) -> None:
    """A leftover staging entry, whatever it is (a directory, or a link a crash left there)."""
    if entry.is_dir() and not entry.is_symlink():
        shutil.rmtree(entry, ignore_errors=True)
    else:
        entry.unlink(missing_ok=True)


def write_tree(out: Path, files: dict[str, bytes], *, keep_foreign: bool = True) -> list[str]:
    """Make ``out`` hold exactly ``files`` (plus foreign entries, unless ``keep_foreign`` is
    off); returns the changed paths. When ``out`` is a symlink its target is replaced.

    A tree with a MANIFEST among its files is a generated tree: it only replaces an empty
    directory or another generated tree. Any other tree (a report) never replaces one."""
    out = _target(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    prefix = f".{out.name}.staging-"
    with _locked(out.parent):
        previous = _previous(out)
        if previous.is_dir() and not out.exists():  # a fallback swap was cut short
            os.rename(previous, out)
        _check_target(out, MANIFEST in files)
        for leftover in out.parent.glob(prefix + "*"):  # from a killed run; we hold the lock
            _remove(leftover)
        changed = stale(out, files) if out.exists() else sorted(files)
        if out.exists() and not keep_foreign:
            changed += sorted(set(_foreign(out, set(files))) - set(changed))
        if not changed:
            return []
        staging = Path(tempfile.mkdtemp(prefix=prefix, dir=out.parent))
        # mkdtemp makes it private; the tree gets the mode a new directory would get.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(staging, (out.stat().st_mode & 0o7777) if out.exists() else 0o777 & ~umask)
        try:
            for rel, data in files.items():
                _fsync_write(staging / rel, data)
            if out.exists():
                for rel in _foreign(out, owned(out) | set(files)) if keep_foreign else ():
                    _carry_over(out / rel, staging / rel)
                _exchange(staging, out)
            else:
                os.rename(staging, out)
            dir_fd = os.open(out.parent, os.O_RDONLY)
            try:
                os.fsync(dir_fd)
            finally:
                os.close(dir_fd)
        finally:
            shutil.rmtree(staging, ignore_errors=True)
        return changed
