"""Table III of the paper: vacuum eigenfrequencies of the flexible solar panel (eq. 37).

The finite element plate (:class:`~skfem_narrowgap.fe.plates.kirchhoff.Plate`, BFS elements) beside
the exact Levy solution (:mod:`skfem_narrowgap.reference.levy`) and the paper's Blevins and B2000
values. Frequencies in Hz.
"""

from __future__ import annotations

from ..fe.meshes.rectangle import rectangle_mesh
from ..fe.plates.kirchhoff import Plate
from ..fe.plates.material import PlateMaterial
from ..fe.plates.vacuum import vacuum_modes
from ..reference.levy import levy_ss_free_frequencies
from .data import FLEXIBLE_PANEL, TABLE_III

__all__ = ["table3"]


def table3(n_elements=(16, 32, 64)) -> list[dict]:
    """Reproduce Table III: vacuum eigenfrequencies of the solar panel of eq. (37).

    The panel (1.675 m x 1.25 m, centred at the origin) is simply supported on the short
    sides x = +-l_x and free on the long sides y = +-l_y; BFS meshes of n x n elements.

    Parameters
    ----------
    n_elements : sequence of int
        Elements per side; ``n_elements[0]`` (16, as in the paper) gives ``fe_hz`` and
        ``n_elements[-1]`` gives ``fe_fine_hz``.

    Returns
    -------
    list of dict
        One per mode 1..4 with keys ``mode``, ``label`` ((m, symmetry, n) of the Levy
        solution), ``blevins_hz``, ``b2000_hz``, ``fe_hz``, ``fe_fine_hz``, ``fe_hz_by_mesh``
        (dict n -> Hz) and ``exact_hz`` (Levy solution), frequencies in Hz.
    """
    p = FLEXIBLE_PANEL
    E, nu, t, rho = p["youngs_modulus"], p["poisson_ratio"], p["thickness"], p["density"]
    material = PlateMaterial.isotropic(E, nu, t, rho)
    bcs = {"left": "simply_supported", "right": "simply_supported"}  # short sides x = +-l_x
    n_paper = len(TABLE_III)
    fe = {}
    for n in n_elements:
        plate = Plate(rectangle_mesh(p["lx"], p["ly"], int(n), int(n)), material)
        fe[int(n)] = vacuum_modes(plate, bcs, n_paper)[0]
    exact, labels = levy_ss_free_frequencies(2 * p["lx"], 2 * p["ly"], E, nu, t, rho, n_paper)
    first, last = int(n_elements[0]), int(n_elements[-1])
    return [
        {
            "mode": mode,
            "label": labels[i],
            "blevins_hz": blevins,
            "b2000_hz": b2000,
            "fe_hz": float(fe[first][i]),
            "fe_fine_hz": float(fe[last][i]),
            "fe_hz_by_mesh": {n: float(f[i]) for n, f in fe.items()},
            "exact_hz": float(exact[i]),
        }
        for i, (mode, blevins, b2000) in enumerate(TABLE_III)
    ]
