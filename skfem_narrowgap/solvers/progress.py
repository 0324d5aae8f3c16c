"""Progress of long calls: a tqdm bar on a terminal, plain lines in a log, or the user's callback.

Every long call of the package (frequency sweeps, eigenmode searches, the reproduction's
stages) takes ``progress``:

* ``None`` or ``False``: silent;
* ``True``: a :mod:`tqdm` bar on stderr when it is a terminal, else one plain line per step
  (``label: i/n, message, t s``), so that a log file keeps one line per step;
* a callable ``progress(i, n, value)``: called after every step (``value`` a float the
  caller documents, e.g. the frequency in Hz).

The clock starts when the :class:`Progress` is made, i.e. when the call starts.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable

__all__ = ["Progress", "ProgressLike"]

#: What a ``progress`` argument may be.
ProgressLike = bool | Callable[[int, int, float], object] | None


class Progress:
    """Report the steps of one long call (module docstring).

    Parameters
    ----------
    progress : None, bool or callable
        Silent, a bar or lines, or ``progress(i, n, value)`` after each step (module
        docstring).
    label : str
        What is running, e.g. ``"harmonic response"``.
    total : int, optional
        Number of steps, when known in advance (a bar needs it; lines show ``i/n``).
    unit : str
        Unit of the value shown after each step (e.g. ``"Hz"``).
    """

    def __init__(self, progress: ProgressLike, label: str, total: int | None = None,
                 unit: str = "") -> None:
        if progress is not None and not isinstance(progress, bool) and not callable(progress):
            raise TypeError(f"progress must be None, True or a callable(i, n, value) "
                            f"(False: silent), got {progress!r}")
        self.progress, self.label, self.total, self.unit = progress, label, total, unit
        self.t0 = time.perf_counter()
        self._bar = None
        if progress is True and sys.stderr is not None and sys.stderr.isatty():
            from tqdm import tqdm

            self._bar = tqdm(total=total, desc=label, unit="step", leave=True,
                             file=sys.stderr)

    @property
    def seconds(self) -> float:
        """Seconds since the call started."""
        return time.perf_counter() - self.t0

    def note(self, message: str) -> None:
        """A stage of the call (shown with ``progress=True``), e.g. "factorizing"."""
        if self.progress is not True:
            return
        if self._bar is not None:
            self._bar.set_postfix_str(message, refresh=True)
        else:
            print(f"{self.label}: {message} ({self.seconds:.1f} s)", file=sys.stderr,
                  flush=True)

    def __call__(self, i: int, n: int | None = None, value: float | None = None) -> None:
        """Step ``i`` of ``n`` done; ``value`` is shown with the unit."""
        n = self.total if n is None else n
        if callable(self.progress):
            self.progress(i, n, value)
        elif self.progress is True:
            shown = "" if value is None else f", {value:.4g} {self.unit}".rstrip()
            if self._bar is not None:
                if n is not None and self._bar.total != n:
                    self._bar.total = n
                self._bar.n = i
                self._bar.set_postfix_str(shown.lstrip(", "), refresh=True)
                if n is not None and i >= n:
                    self.close()
            else:
                of = f"/{n}" if n is not None else ""
                print(f"{self.label}: {i}{of}{shown}, {self.seconds:.1f} s", file=sys.stderr,
                      flush=True)

    def close(self) -> None:
        """End the bar (lines need no ending)."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None
