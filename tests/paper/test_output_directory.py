"""The temporary directories of ``narrowgap reproduce`` (paper/output_directory.py): a run
killed with SIGKILL leaves its temporary directory; the next run removes it."""

import os
import subprocess
import sys

from skfem_narrowgap.paper.output_directory import _host, make_tmp, remove_stale_tmp


def _dead_pid() -> int:
    """The pid of a process that has ended (waited for)."""
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    return p.pid


def test_a_killed_runs_temporary_directory_is_removed_by_the_next(tmp_path):
    target = tmp_path / "out"
    dead, alive = _dead_pid(), os.getpid()
    stale = tmp_path / f".out.tmp-{_host()}-{dead}-abc123"
    running = tmp_path / f".out.tmp-{_host()}-{alive}-def456"
    elsewhere = tmp_path / f".out.tmp-otherhost-{dead}-ghi789"  # another host's: unknown
    foreign = tmp_path / ".out.tmp-notours"  # no host and pid in the name
    for d in (stale, running, elsewhere, foreign):
        (d / "sub").mkdir(parents=True)
    tmp = make_tmp(target)
    assert not stale.exists()
    assert running.exists() and elsewhere.exists() and foreign.exists()
    assert tmp.parent == tmp_path and tmp.name.startswith(f".out.tmp-{_host()}-{alive}-")


def test_inside_the_target_too(tmp_path):
    target = tmp_path / "out"
    target.mkdir()
    stale = target / f".narrowgap-tmp-{_host()}-{_dead_pid()}-x1"
    stale.mkdir()
    assert remove_stale_tmp(target) == [stale] and not stale.exists()
