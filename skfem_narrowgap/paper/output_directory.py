"""The output directory of ``narrowgap reproduce`` and its safe install: outputs are never
lost or mixed.

A run writes into a temporary directory beside the target (:func:`make_tmp`) and moves the
files into place only when the whole run has succeeded (:func:`install`), with a manifest
(:data:`MANIFEST`) listing the files written, by which a later run recognises them as a
previous reproduction's and replaces them as a whole (:func:`previous_outputs`). A directory
holding files that no reproduction wrote is refused (:class:`OutputDirectoryError`) unless
``overwrite``.

:class:`OutputDirectoryError` and :data:`MANIFEST` are importable from
:mod:`skfem_narrowgap.paper.reproduce` as well.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import shutil
import signal
import socket
import tempfile
import threading
from collections.abc import Callable
from pathlib import Path

from .. import __version__

__all__ = ["OutputDirectoryError", "MANIFEST", "DATA_FILES", "target_path", "previous_outputs",
           "make_tmp", "remove_stale_tmp", "manifest_text", "install"]

#: The manifest a reproduction writes into its directory: the names of the files it wrote.
MANIFEST = "narrowgap-manifest.json"
#: What the manifest's ``written_by`` starts with.
_WRITER = "skfem-narrowgap reproduce"
#: Prefix of a temporary directory made inside the target (see :func:`make_tmp`).
_TMP_INSIDE = ".narrowgap-tmp-"
#: Data files of every reproduction (figures come on top, when matplotlib is installed).
DATA_FILES = ("results.json", "report.md", "table1.csv", "table2.csv", "table3.csv",
              "flexible_panel.csv", "validation_translating.csv", "validation_rotating.csv")


class OutputDirectoryError(ValueError):
    """The output directory holds files that no reproduction wrote (and ``overwrite`` is off).

    Attributes
    ----------
    out : Path
        The directory.
    foreign : list of str
        The names of the entries that no reproduction wrote.
    """

    def __init__(self, out: Path, foreign: list[str]):
        self.out, self.foreign = out, sorted(foreign)
        super().__init__(self.describe())

    def describe(self, out_name: str = "out", overwrite_name: str = "overwrite=True") -> str:
        """The message, naming the options as ``out_name`` and ``overwrite_name``."""
        shown = ", ".join(self.foreign[:4])
        if len(self.foreign) > 4:
            shown += f" and {len(self.foreign) - 4} more"
        return (f"{out_name} {str(self.out)!r} holds files that no reproduction wrote "
                f"({shown}): choose a new or empty directory (or one holding a previous "
                f"reproduction), or pass {overwrite_name} to write into it anyway (files of "
                "the same names are replaced, the others kept)")


def target_path(out) -> Path:
    """``out`` as an absolute path; the empty string and a file are errors."""
    if isinstance(out, bytes):
        out = os.fsdecode(out)
    if not isinstance(out, str | os.PathLike):
        raise TypeError(f"out must be a str or path-like, got {type(out).__name__}")
    text = os.fspath(out)
    if not text.strip():
        raise ValueError(f"out must name a directory (for the current one: '.'), got {text!r}")
    p = Path(os.path.realpath(text))  # a symbolic link: its directory, and beside that
    if p.exists() and not p.is_dir():
        raise ValueError(f"out {text!r} is a file, not a directory")
    return p


def _read_manifest(d: Path) -> set[str] | None:
    """The files listed by the manifest in ``d``, or None if it has none (or a broken one)."""
    try:
        data = json.loads((d / MANIFEST).read_text())
    except (OSError, ValueError):
        return None
    if (not isinstance(data, dict) or not str(data.get("written_by", "")).startswith(_WRITER)
            or not isinstance(data.get("files"), list)):
        return None
    return {f for f in data["files"] if isinstance(f, str) and "/" not in f}


def previous_outputs(d: Path, overwrite: bool) -> set[str]:
    """Names of a previous reproduction's files in ``d`` (to be replaced as a whole).

    Raises :class:`OutputDirectoryError` if ``d`` holds anything else, unless ``overwrite``.
    """
    if not d.is_dir():
        return set()
    entries = {e.name for e in d.iterdir() if not e.name.startswith(_TMP_INSIDE)}
    listed = _read_manifest(d) or set()
    foreign = entries - listed - {MANIFEST}
    if foreign and not overwrite:
        raise OutputDirectoryError(d, sorted(foreign))
    return listed & entries


def make_tmp(target: Path) -> Path:
    """The temporary directory of a run: beside ``target`` (on the same filesystem, so that
    the final moves are renames); inside an existing ``target`` when beside it is another
    filesystem (``target`` a mount point) or cannot be written.

    Its name carries this host and process (``.<target>.tmp-<host>-<pid>-<random>``): the
    temporary directories of runs on this host whose process is gone (killed with SIGKILL,
    which no clean-up survives) are removed first (:func:`remove_stale_tmp`)."""
    remove_stale_tmp(target)
    tag = f"{_host()}-{os.getpid()}-"
    try:
        tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.tmp-{tag}", dir=target.parent))
    except OSError:
        if not target.is_dir():
            raise
        return Path(tempfile.mkdtemp(prefix=_TMP_INSIDE + tag, dir=target))
    if target.is_dir() and tmp.stat().st_dev != target.stat().st_dev:
        tmp.rmdir()
        return Path(tempfile.mkdtemp(prefix=_TMP_INSIDE + tag, dir=target))
    return tmp


def _host() -> str:
    """This host's name as it goes into a temporary directory's name (letters, digits, _)."""
    return re.sub(r"[^A-Za-z0-9_]", "_", socket.gethostname()) or "host"


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True


def remove_stale_tmp(target: Path) -> list[Path]:
    """Remove the temporary directories of earlier runs into ``target`` (beside it and inside
    it) that were made on this host by a process no longer running; those of other hosts
    and of running processes are left alone. Returns the directories removed."""
    pattern = re.compile(rf"-?{re.escape(_host())}-(\d+)-")
    places = [(target.parent, f".{target.name}.tmp-"), (target, _TMP_INSIDE)]
    removed = []
    for folder, prefix in places:
        if not folder.is_dir():
            continue
        for entry in folder.iterdir():
            if not (entry.name.startswith(prefix) and entry.is_dir()):
                continue
            m = pattern.match(entry.name[len(prefix) - 1:])
            if m and not _alive(int(m.group(1))):
                shutil.rmtree(entry, ignore_errors=True)
                removed.append(entry)
    return removed


def manifest_text(files) -> str:
    """The content of the manifest (:data:`MANIFEST`) listing ``files``."""
    return json.dumps({"written_by": f"{_WRITER} {__version__}",
                       "files": sorted(files)}, indent=1) + "\n"


@contextlib.contextmanager
def _sigint_held(say: Callable[[str], None]):
    """Hold Ctrl-C off (main thread only) while the outputs are moved into place: the moves
    take milliseconds, and an interrupt between two of them would mix two runs."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught = []
    old = signal.signal(signal.SIGINT, lambda signum, frame: caught.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old if old is not None else signal.SIG_DFL)
        if caught:
            say("Ctrl-C held off while the outputs were moved into place: they are complete")


def install(tmp: Path, target: Path, names: list[str], overwrite: bool,
             say: Callable[[str], None]) -> None:
    """Move the outputs written in ``tmp`` into ``target``.

    A new target: ``tmp`` is renamed to it (one atomic step). An existing one: the manifest
    first becomes the union of the old and new file lists (so that an interrupted move still
    leaves a directory recognised as a reproduction), each file is moved with an atomic
    rename, the previous reproduction's files not written again are removed, and the new
    manifest comes last.
    """
    previous = previous_outputs(target, overwrite)  # again: the directory may have changed
    if not target.exists():
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o777 & ~umask)  # mkdtemp makes it private
        os.rename(tmp, target)
        return
    with _sigint_held(say):
        union = tmp / (MANIFEST + ".union")
        union.write_text(manifest_text(previous | set(names)))
        os.replace(union, target / MANIFEST)
        for name in names:
            os.replace(tmp / name, target / name)
        for name in sorted(previous - set(names) - {MANIFEST}):
            (target / name).unlink(missing_ok=True)
        os.replace(tmp / MANIFEST, target / MANIFEST)
    shutil.rmtree(tmp, ignore_errors=True)
