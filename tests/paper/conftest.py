"""Fixtures of the paper's tests: an executor that records what a sweep submits."""

from __future__ import annotations

from concurrent.futures import Executor, Future

import pytest


class Recording(Executor):
    """An executor that runs each submitted call at once, here, and keeps its arguments."""

    def __init__(self):
        self.calls = []

    def submit(self, fn, /, *args, **kwargs):
        self.calls.append(args)
        future = Future()
        future.set_result(fn(*args, **kwargs))
        return future


@pytest.fixture
def recording():
    """``recording()``: a new :class:`Recording` executor."""
    return Recording
