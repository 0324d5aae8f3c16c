"""Build functions for the study tests (a module, so that spawned processes and Dask
workers import them by name).

``MarkedBuild`` counts its builds with one file per build in ``marker_dir`` and misbehaves at
the marked gap width on the first attempt only (a marker file records the attempt): it raises
(``fail``) or ends its worker process at once (``exit``, ``os._exit``: no exception, no
clean-up, as a crash or an out-of-memory kill). Its ``request()`` leaves the marker folder and
the misbehaviour out, so that the study keys are those of the well-behaved build.
"""

from __future__ import annotations

import os
import uuid
from dataclasses import dataclass
from pathlib import Path

import paper_panels

from skfem_narrowgap import PAPER_AIR, RigidPanel, translating_panel_force
from skfem_narrowgap.paper.data import TRANSLATING_PANEL

N_ELEMENTS = 6  # plate and gap elements per side: small, for speed


def build_flexible(params: dict):
    """The flexible panel of section 4.4 on 6 x 6 elements (``paper_panels.panel``)."""
    return paper_panels.panel(params["h0_m"], N_ELEMENTS,
                              model=params.get("model", "viscothermal"))


def build_rigid(params: dict):
    """The translating panel of section 3.1 (eq. 22; the series gap load of the paper's air)."""
    e, h0, model = TRANSLATING_PANEL, params["h0_m"], params.get("model", "viscothermal")

    def load(omega: complex) -> complex:
        return translating_panel_force(omega, h0, e.lx, e.ly, PAPER_AIR, model)

    return RigidPanel(e.mass, e.stiffness, load)


def builds(marker_dir: str | Path, h0_m: float | None = None) -> int:
    """Builds made so far (of the gap width ``h0_m``, or all)."""
    tag = "built-" if h0_m is None else f"built-{h0_m!r}-"
    return sum(1 for p in Path(marker_dir).iterdir() if p.name.startswith(tag))


@dataclass(frozen=True)
class MarkedBuild:
    marker_dir: str
    bad_h0_m: float | None = None
    how: str = "fail"             # "fail": raise; "exit": os._exit(1)
    always: bool = False          # misbehave at every attempt, not only the first

    def request(self) -> dict:
        return {"build": "flexible panel, 6 x 6"}

    def __call__(self, params: dict):
        h0 = params["h0_m"]
        marker = Path(self.marker_dir)
        if h0 == self.bad_h0_m:
            first = marker / f"attempted-{h0!r}"
            if self.always or not first.exists():
                first.touch()
                if self.how == "exit":
                    os._exit(1)
                raise RuntimeError(f"deliberate failure at h0 = {h0!r} m")
        (marker / f"built-{h0!r}-{uuid.uuid4().hex}").touch()
        return build_flexible(params)
