"""Tables I and II: the rigid-panel experiments of sections 3.1 and 3.2 beside the model.

The translating panel (0.98 x 0.98 m, 2.516 kg on 8 springs of 1178 N/m) and the rotating
panel (1.67 x 1.29 m, 1.53 kg m^2, vacuum frequency 2.96 Hz) over gaps of 3-50 mm of the air
of eq. (21). For each measured gap the script prints the measured phase-resonance frequency and
damping beside the model's (full viscothermal, and inviscid for contrast) and the differences.
Definitions of every quantity: ``skfem_narrowgap.reference.rigid``.

Run: ``python benchmarks/rigid_panel_tables.py``
"""

import os

# BLAS threads set to 1 before numpy is imported: a factorization is 2-10x slower with unset
# BLAS threads on a shared 2-core machine
os.environ["OMP_NUM_THREADS"] = "1"
os.environ["OPENBLAS_NUM_THREADS"] = "1"
os.environ["MKL_NUM_THREADS"] = "1"

from skfem_narrowgap.paper.experiments import table1, table2


def show(title: str, rows: list[dict], mass_key: str, mass_unit: str) -> None:
    print(title)
    print(f"{'h0 mm':>6} {'f meas':>7} {'f_phase':>8} {'df %':>6} {'f_eig':>7} {'f_inv':>7} "
          f"{'xi meas':>8} {'xi_eig':>7} {'dxi %':>6} {'s':>6} {mass_unit:>9}")
    for r in rows:
        xi = "—" if r["xi_eig_pct"] is None else f"{r['xi_eig_pct']:.2f}"
        dxi = "—" if r["xi_eig_diff_pct"] is None else f"{r['xi_eig_diff_pct']:+.0f}"
        feig = "—" if r["f_eig_hz"] is None else f"{r['f_eig_hz']:.3f}"
        print(f"{r['h0_mm']:6.0f} {r['f_measured_hz']:7.3f} {r['f_phase_hz']:8.3f} "
              f"{r['f_phase_diff_pct']:+6.1f} {feig:>7} {r['f_inviscid_hz']:7.3f} "
              f"{r['xi_measured_pct']:8.2f} {xi:>7} {dxi:>6} {r['shear_wave_number']:6.1f} "
              f"{r[mass_key]:9.2f}")
    print()


if __name__ == "__main__":
    show("Table I: translating panel (section 3.1)", table1(), "added_mass_kg", "m_a kg")
    show("Table II: rotating panel (section 3.2, vacuum frequency 2.96 Hz as stated)", table2(),
         "added_inertia_kgm2", "I_a kgm2")
