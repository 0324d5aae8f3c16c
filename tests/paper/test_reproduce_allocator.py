"""``narrowgap reproduce`` fixes glibc malloc's thresholds for itself and its worker processes,
unless the user set them; without glibc's ``mallopt`` it leaves everything as it is."""

import ctypes
import os
import subprocess
import sys

import pytest

from skfem_narrowgap import cli
from skfem_narrowgap.cli import _steady_allocator


class _FakeLibc:
    def __init__(self):
        self.calls = []

    def mallopt(self, param, value):
        self.calls.append((param, value))
        return 1


@pytest.fixture
def clean_env(monkeypatch):
    for name in (*cli.MALLOC_THRESHOLDS, "GLIBC_TUNABLES"):
        monkeypatch.delenv(name, raising=False)
    return monkeypatch


def test_thresholds_set_here_and_for_the_workers(clean_env):
    libc = _FakeLibc()
    clean_env.setattr(ctypes, "CDLL", lambda name: libc)
    _steady_allocator()
    assert libc.calls == [(-3, 32 << 20), (-1, 64 << 20)]  # M_MMAP_THRESHOLD, M_TRIM_THRESHOLD
    assert os.environ["MALLOC_MMAP_THRESHOLD_"] == str(32 << 20)
    assert os.environ["MALLOC_TRIM_THRESHOLD_"] == str(64 << 20)


@pytest.mark.parametrize("name", ["MALLOC_TRIM_THRESHOLD_", "GLIBC_TUNABLES"])
def test_the_users_setting_is_kept(clean_env, name):
    libc = _FakeLibc()
    clean_env.setattr(ctypes, "CDLL", lambda _: libc)
    clean_env.setenv(name, "123")
    _steady_allocator()
    assert libc.calls == []
    assert os.environ[name] == "123"
    others = set(cli.MALLOC_THRESHOLDS) - {name}
    assert not others & set(os.environ)


def test_no_mallopt_changes_nothing(clean_env):
    class NoMallopt:
        pass

    clean_env.setattr(ctypes, "CDLL", lambda _: NoMallopt())
    _steady_allocator()
    assert not set(cli.MALLOC_THRESHOLDS) & set(os.environ)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's mallopt (Linux)")
def test_glibc_takes_the_thresholds():
    """In a fresh process on glibc: mallopt accepts both (returns 1) and a spawned child sees
    the variables."""
    code = ("import os, ctypes; from skfem_narrowgap import cli; cli._steady_allocator(); "
            "import subprocess, sys; print(subprocess.run([sys.executable, '-c', "
            "'import os; print(os.environ.get(\"MALLOC_MMAP_THRESHOLD_\"))'], "
            "capture_output=True, text=True).stdout.strip())")
    env = {k: v for k, v in os.environ.items()
           if k not in (*cli.MALLOC_THRESHOLDS, "GLIBC_TUNABLES")}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == str(32 << 20)
