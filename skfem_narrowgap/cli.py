"""The ``narrowgap`` command line: reproduce the paper, or evaluate the gap parameters."""

from __future__ import annotations

import argparse
import math
import sys

from . import __version__


def _parameters(args: argparse.Namespace) -> int:
    from .physics.gas import PAPER_AIR, air
    from .physics.narrow_gap import gap_coefficients
    from .physics.parameters import check_validity, dimensionless_parameters

    gas = PAPER_AIR if args.pressure is None else air(args.pressure, args.temperature)
    omega = 2 * math.pi * args.frequency
    h0 = args.gap_mm * 1e-3
    p = dimensionless_parameters(omega, h0, args.half_length, None, gas)
    print(f"f = {args.frequency:g} Hz, h0 = {args.gap_mm:g} mm, l_x = {args.half_length:g} m, "
          f"p0 = {gas.mean_pressure:.6g} Pa")
    print(f"shear wave number s = {p.s:.6g}")
    print(f"reduced frequency k = {p.k:.6g}")
    print(f"narrowness        g = {p.g:.6g}")
    print(f"sqrt(Prandtl) sigma = {p.sigma:.6g}, gamma = {p.gamma:.6g}, Knudsen = {p.knudsen:.3g}")
    for model in ("viscothermal", "isothermal", "adiabatic", "inviscid", "reynolds"):
        b, n = gap_coefficients(omega, h0, gas, model)
        print(f"{model:>13}: B = {b:.6g}, n = {n:.6g}")
    for m in check_validity(omega, h0, args.half_length, gas, warn=False):
        print(f"warning: {m}")
    return 0


def _reproduce(args: argparse.Namespace) -> int:
    from .paper.reproduce import run

    if args.n_sweep < 2:
        raise ValueError(f"--n-sweep must be >= 2 (gap widths in the model curves), got "
                         f"{args.n_sweep}")
    run(args.out, progress=not args.quiet, n_sweep=args.n_sweep)
    return 0


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``narrowgap`` console script."""
    parser = argparse.ArgumentParser(
        prog="narrowgap",
        description="Viscothermal narrow-gap air layers (Beltman et al., 'Air loads on solar "
                    "panels during launch') for scikit-fem. SI units, exp(i omega t).",
        epilog="examples:\n"
               "  narrowgap reproduce --out reproduction   # the paper's tables and figures\n"
               "  narrowgap parameters --frequency 5 --gap-mm 3 --half-length 0.49\n"
               "  narrowgap parameters --frequency 20 --gap-mm 10 --pressure 1000\n"
               "For your own panels, use the Python API (see README.md and the user guide).",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    rep = sub.add_parser(
        "reproduce", help="reproduce the paper's tables and figures",
        description="Compute every table and figure of the paper that the model reproduces "
                    "(Tables I-III, figures 3, 5, 6, 8, 9, 11, 12, 13 and the added masses "
                    "quoted in the text) and write DIR/report.md (summary table first: the "
                    "paper's value, ours, the difference), DIR/results.json, CSV files and PNG "
                    "figures (PNGs need matplotlib: pip install 'skfem-narrowgap[figures]'). "
                    "Takes about half a minute on two cores.")
    rep.add_argument("--out", default="reproduction", metavar="DIR",
                     help="output directory (default: ./reproduction)")
    rep.add_argument("--quiet", action="store_true", help="no progress lines")
    rep.add_argument("--n-sweep", type=int, default=30, metavar="N",
                     help="gap widths in the model curves of figures 5, 6, 8, 9 (default 30)")
    rep.set_defaults(func=_reproduce)
    par = sub.add_parser(
        "parameters", help="dimensionless parameters and B, n for one gap",
        description="Print the shear wave number, reduced frequency, narrowness, B(s) and n for "
                    "a gap, with validity warnings.")
    par.add_argument("--frequency", type=float, required=True, help="frequency f > 0, Hz")
    par.add_argument("--gap-mm", type=float, required=True, help="mean gap width h0 > 0, mm")
    par.add_argument("--half-length", type=float, default=0.5,
                     help="smallest panel half-length l_x, m (default 0.5)")
    par.add_argument("--pressure", type=float, default=None,
                     help="ambient pressure, Pa (default: the paper's air, eq. 21)")
    par.add_argument("--temperature", type=float, default=288.15,
                     help="temperature with --pressure, K (default 288.15)")
    par.set_defaults(func=_parameters)
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    try:
        return args.func(args)
    except (ValueError, TypeError) as exc:
        print(f"narrowgap {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"narrowgap {args.command}: error: cannot write the results ({exc}); choose "
              f"another directory with --out", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
