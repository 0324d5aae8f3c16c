"""The ``narrowgap`` command line: reproduce the paper, or evaluate the gap parameters.

Exit codes: 0 success; 1 the results could not be written (an operating system error
while writing); 2 bad input (one line ``narrowgap COMMAND: error: ...`` on stderr naming the
option, its unit and its valid range; also an ``--out`` directory that cannot be created,
checked before anything is computed); 3 ``narrowgap study`` finished but some points failed
(each named on stderr; the others are written, and a re-run computes only the failed ones);
130 interrupted (Ctrl-C: one line on stderr, no traceback).
"""

from __future__ import annotations

import argparse
import math
import os
import re
import sys
import tempfile
import warnings
from pathlib import Path

from . import __version__

#: Exit code of an interrupted command (128 + SIGINT), as shells report it.
EXIT_INTERRUPTED = 130

#: Exit code of ``narrowgap study`` when some points failed (the others are written).
EXIT_POINTS_FAILED = 3

#: The ambient state of ``narrowgap parameters`` when only one of --pressure and
#: --temperature is given: the defaults of :func:`skfem_narrowgap.physics.gas.air`.
DEFAULT_PRESSURE_PA = 101325.0
DEFAULT_TEMPERATURE_K = 288.15

#: The positive numbers of ``narrowgap parameters``: option, attribute, unit, meaning.
_POSITIVE_OPTIONS = (
    ("--frequency", "frequency", "Hz", "the frequency f"),
    ("--gap-mm", "gap_mm", "mm", "the mean gap width h0"),
    ("--half-length-mm", "half_length_mm", "mm", "the smallest panel half-length l_x"),
    ("--pressure", "pressure", "Pa", "the ambient pressure p0"),
    ("--temperature", "temperature", "K", "the absolute temperature T0"),
)


def _as_options(message: str) -> str:
    """A library message in the command line's words: ``rarefaction='transition'`` (a
    Python argument) as ``--rarefaction transition``, ``model='reynolds'`` as the model's
    name (``narrowgap parameters`` prints every model)."""
    message = re.sub(r"rarefaction='(\w+)'", r"--rarefaction \1", message)
    return re.sub(r"model='(\w+)'", r"the \1 model", message)


class UsageError(ValueError):
    """Bad command-line input; the message names the option (exit code 2)."""


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line: ``PROG: error: MESSAGE (see --help)``."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _check_positive_options(args: argparse.Namespace) -> None:
    for option, attr, unit, meaning in _POSITIVE_OPTIONS:
        value = getattr(args, attr)
        if value is None:
            continue
        if not math.isfinite(value) or value <= 0:
            raise UsageError(f"{option} must be a finite number > 0 {unit} ({meaning}; "
                             f"valid range (0, inf) {unit}), got {value:g}")


def _check_out(option: str, out: str | os.PathLike) -> None:
    """``--out``: a directory that exists or can be created, checked before anything is
    computed (a probe directory is made and removed in its nearest existing folder)."""
    path = Path(out).absolute()
    if path.exists() and not path.is_dir():
        raise UsageError(f"{option} {out} is a file, not a directory; choose a directory")
    parent = path
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise UsageError(f"{option} {out}: {parent} is a file, not a directory; choose a "
                         f"directory")
    try:
        probe = Path(tempfile.mkdtemp(prefix=".narrowgap-probe-", dir=parent))
    except OSError as exc:
        raise UsageError(f"{option} {out}: cannot create a directory in {parent} "
                         f"({exc.strerror or exc}); choose a directory you can write"
                         ) from None
    probe.rmdir()


def _gas(args: argparse.Namespace):
    """The gas of ``narrowgap parameters`` and a line describing it.

    Neither --pressure nor --temperature: the paper's air (eq. 21, p0 = 98 928 Pa,
    T0 = 290 K). Either or both: dry air from physical laws
    (:func:`~skfem_narrowgap.physics.gas.air`), the missing one at its default
    (101 325 Pa, 288.15 K).
    """
    from .physics.gas import PAPER_AIR, air

    if args.pressure is None and args.temperature is None:
        gas = PAPER_AIR
        return gas, (f"gas: the paper's air (eq. 21), p0 = {gas.mean_pressure:.6g} Pa, "
                     f"T0 = {gas.temperature:g} K")
    p = DEFAULT_PRESSURE_PA if args.pressure is None else args.pressure
    t = DEFAULT_TEMPERATURE_K if args.temperature is None else args.temperature
    gas = air(p, t)
    return gas, (f"gas: dry air (ideal gas, Sutherland's law), p0 = {gas.mean_pressure:.6g} "
                 f"Pa, T0 = {gas.temperature:g} K")


def _parameters(args: argparse.Namespace) -> int:
    from .physics.narrow_gap import gap_coefficients
    from .physics.parameters import check_validity, dimensionless_parameters

    _check_positive_options(args)
    gas, gas_line = _gas(args)
    omega = 2 * math.pi * args.frequency
    h0, lx = args.gap_mm * 1e-3, args.half_length_mm * 1e-3
    p = dimensionless_parameters(omega, h0, lx, None, gas)
    print(f"f = {args.frequency:g} Hz, h0 = {args.gap_mm:g} mm, l_x = {args.half_length_mm:g} mm")
    print(gas_line)
    print(f"shear wave number s = {p.s:.6g}")
    print(f"reduced frequency k = {p.k:.6g}")
    print(f"narrowness        g = {p.g:.6g}")
    print(f"sqrt(Prandtl) sigma = {p.sigma:.6g}, gamma = {p.gamma:.6g}, Knudsen = {p.knudsen:.3g}")
    rarefaction = args.rarefaction
    if rarefaction is not None:
        print(f"rarefaction: {rarefaction}")
    for model in ("viscothermal", "isothermal", "adiabatic", "inviscid", "reynolds"):
        if rarefaction == "transition" and model != "reynolds":
            print(f"{model:>13}: (the transition model applies to the Reynolds model only)")
            continue
        b, n = gap_coefficients(omega, h0, gas, model, rarefaction=rarefaction, warn=False)
        print(f"{model:>13}: B = {b:.6g}, n = {n:.6g}")
    for m in check_validity(omega, h0, lx, gas, warn=False, rarefaction=rarefaction):
        print(f"warning: {_as_options(m)}")
    return 0


def _reproduce(args: argparse.Namespace) -> int:
    from .paper.output_directory import OutputDirectoryError
    from .paper.reproduce import run

    if args.n_sweep < 2:
        raise UsageError(f"--n-sweep must be an integer >= 2 (gap widths in the model curves "
                         f"of figures 5, 6, 8, 9), got {args.n_sweep}")
    if not args.out.strip():
        raise UsageError(f"--out must name a directory (for the current one: --out .), got "
                         f"{args.out!r}")
    _check_out("--out", args.out)
    _steady_allocator()
    try:
        run(args.out, progress=not args.quiet, n_sweep=args.n_sweep, overwrite=args.overwrite,
            workers=args.workers)
    except OutputDirectoryError as exc:
        raise UsageError(exc.describe("--out", "--overwrite")) from None
    return 0


def _study(args: argparse.Namespace) -> int:
    from .study.files.read import read_study
    from .study.report import write_outputs
    from .study.result import StudyWarning
    from .study.run import SchedulerError

    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers must be an integer >= 1 (local worker processes), got "
                         f"{args.workers}")
    path = Path(args.file)
    if not path.is_file():
        raise UsageError(f"study file not found: {path} (give the path of a .toml study "
                         f"file)")
    spec = read_study(path)
    if args.out is not None and not args.out.strip():
        raise UsageError(f"--out must name a directory (for the current one: --out .), got "
                         f"{args.out!r}")
    out = Path(args.out) if args.out is not None else (
        spec.out if spec.out is not None else Path(f"{path.stem}_results"))
    _check_out("--out" if args.out is not None else "the results directory", out)
    workers, scheduler = args.workers, args.scheduler
    if workers is None and scheduler is None:
        workers, scheduler = spec.workers, spec.scheduler
    n = len(spec.study.points)
    where = (f"on {workers} local worker process{'es' if workers != 1 else ''}" if workers
             else f"on the Dask scheduler {scheduler}" if scheduler else "in this process")
    print(f"study {spec.study.name!r}: {n} point{'s' if n != 1 else ''} "
          f"({', '.join(spec.swept) or 'nothing'} swept) {where}; results in {out}")
    try:
        with warnings.catch_warnings():  # failed points are listed below, one line each
            warnings.simplefilter("ignore", StudyWarning)
            result = spec.study.run(out, workers=workers, scheduler=scheduler,
                                    progress=not args.quiet)
    except (ImportError, SchedulerError) as exc:
        raise UsageError(str(exc)) from None
    files = write_outputs(result, fixed=spec.fixed, plots=not args.no_plots)
    print(f"{result.computed} computed, {result.skipped} from an earlier run, "
          f"{len(result.failures)} failed ({result.seconds:.3g} s)")
    print(f"table: {files['table_csv']} and {files['table_json'].name}; report: "
          f"{files['report']}")
    warned = sum(bool(r.get("warnings")) for r in result.records)
    if warned:
        print(f"{warned} point{'s' if warned != 1 else ''} gave warnings (e.g. the model's "
              f"validity), listed in the report")
    if files["plots"]:
        print(f"plots: {', '.join(p.name for p in files['plots'])}")
    elif files["plot_note"]:
        print(files["plot_note"])
    for f in result.failures:
        print(f"narrowgap study: point {f['point']} {f['params']} failed: {f['error_type']}: "
              f"{f['error']} (traceback: {out / 'failed' / (f['key'] + '.json')})",
              file=sys.stderr)
    if result.failures:
        print(f"narrowgap study: {len(result.failures)} of {n} points failed; run the same "
              f"command again to compute them (the others are kept)", file=sys.stderr)
        return EXIT_POINTS_FAILED
    return 0


def _interrupted(args: argparse.Namespace) -> str:
    if args.command == "study":
        return ("narrowgap study: interrupted; the points finished so far are kept, and the "
                "same command computes the rest")
    if args.command == "reproduce":
        return (f"narrowgap reproduce: interrupted; nothing written to {args.out} (what it "
                f"held before is unchanged)")
    return f"narrowgap {args.command}: interrupted"


#: BLAS thread variables the command sets to 1 unless the user set them: the work is sparse
#: LU (single-threaded SuperLU) with small dense blocks, for which BLAS threads only compete
#: for the cores (factorizations 2-10x slower on a shared 2-core machine).
BLAS_THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def _limit_blas_threads() -> None:
    """Set the BLAS thread variables to 1 unless the user set them (before numpy loads)."""
    if "numpy" not in sys.modules:  # only effective before numpy loads its BLAS
        for name in BLAS_THREAD_VARIABLES:
            os.environ.setdefault(name, "1")


#: glibc malloc's thresholds (bytes) that ``narrowgap reproduce`` fixes unless the user set
#: them: by default glibc raises its mmap threshold to the largest block freed and trims the
#: heap's top above twice that, so that a run alternating large and small temporary arrays
#: (the series on 81 frequencies at once, then on one) returns memory to the system and
#: faults it back in: 310 000 page faults and 1.8 s of system time in a run, 130 000 and
#: 0.9 s with these. The environment variables reach the worker processes (read as they
#: start), the ``mallopt`` calls this process.
MALLOC_THRESHOLDS = {"MALLOC_MMAP_THRESHOLD_": (-3, 32 << 20),
                     "MALLOC_TRIM_THRESHOLD_": (-1, 64 << 20)}


def _steady_allocator() -> None:
    """Fix glibc malloc's thresholds (:data:`MALLOC_THRESHOLDS`) for this process and its
    workers, unless the user set one (or ``GLIBC_TUNABLES``); nothing where the C library
    has no ``mallopt`` (not glibc). Speed only: no number changes."""
    if "GLIBC_TUNABLES" in os.environ or any(n in os.environ for n in MALLOC_THRESHOLDS):
        return
    import ctypes

    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return
    for name, (param, value) in MALLOC_THRESHOLDS.items():
        os.environ[name] = str(value)
        mallopt(param, value)


def _add_reproduce_command(sub) -> None:
    """The ``narrowgap reproduce`` subcommand and its options."""
    rep = sub.add_parser(
        "reproduce", help="reproduce the paper's tables and figures",
        description="Compute every table and figure of the paper that the model reproduces "
                    "(Tables I-III, figures 3, 5, 6, 8, 9, 11, 12, 13 and the added masses quoted"
                    " in the text) and the validation against the experiments (each rig "
                    "calibrated at its widest gap, the other gaps predicted), and write "
                    "DIR/report.md (summary table first: the paper's value, ours, the "
                    "difference), DIR/results.json, CSV files and PNG figures "
                    "(PNGs need matplotlib: pip install 'skfem-narrowgap[figures]'), with "
                    "DIR/narrowgap-manifest.json listing them. Takes about 12 s on two idle "
                    "cores (the sweeps on a worker process). Everything is written to a "
                    "temporary directory beside DIR and moved into place only when the run has "
                    "succeeded: a failure or Ctrl-C leaves DIR as it was. A previous reproduction"
                    " in DIR is replaced as a whole; a directory holding other files is refused "
                    "unless --overwrite.")
    rep.add_argument("--out", default="reproduction", metavar="DIR",
                     help="output directory, new, empty or holding a previous reproduction "
                          "(default: ./reproduction)")
    rep.add_argument("--overwrite", action="store_true",
                     help="write into DIR although it holds files that no reproduction wrote "
                          "(those are kept; files of the same names are replaced)")
    rep.add_argument("--quiet", action="store_true", help="no progress lines")
    rep.add_argument("--n-sweep", type=int, default=30, metavar="N",
                     help="gap widths in the model curves of figures 5, 6, 8, 9 (default 30)")
    rep.add_argument("--workers", type=int, default=None, choices=(1, 2), metavar="{1,2}",
                     help="processes: 2 runs the sweeps (the flexible panel, the model "
                          "curves) on a worker process while this one computes the tables, "
                          "the same numbers (default 2 on two cores or more, else 1)")
    rep.set_defaults(func=_reproduce)


def _add_parameters_command(sub) -> None:
    """The ``narrowgap parameters`` subcommand and its options."""
    par = sub.add_parser(
        "parameters", help="dimensionless parameters and B, n for one gap",
        description="Print the shear wave number, reduced frequency, narrowness, B(s) and n for "
                    "a gap, with validity warnings. The gas: without --pressure and "
                    "--temperature the paper's air (eq. 21: p0 = 98 928 Pa, T0 = 290 K); with "
                    "either or both, dry air from the ideal-gas and Sutherland laws, the "
                    f"missing one at {DEFAULT_PRESSURE_PA:g} Pa or {DEFAULT_TEMPERATURE_K:g} K.")
    par.add_argument("--frequency", type=float, required=True, help="frequency f > 0, Hz")
    par.add_argument("--gap-mm", type=float, required=True, help="mean gap width h0 > 0, mm")
    par.add_argument("--half-length-mm", type=float, default=500.0,
                     help="smallest panel half-length l_x > 0, mm (default 500)")
    par.add_argument("--pressure", type=float, default=None,
                     help=f"ambient pressure p0 > 0, Pa (dry air; default: the paper's air, "
                          f"or {DEFAULT_PRESSURE_PA:g} Pa with --temperature)")
    par.add_argument("--temperature", type=float, default=None,
                     help=f"absolute temperature T0 > 0, K (dry air; default: the paper's air, "
                          f"or {DEFAULT_TEMPERATURE_K:g} K with --pressure)")
    par.add_argument("--rarefaction", choices=("slip", "transition"), default=None,
                     help="wall slip and temperature jump (slip, Kn up to 0.1) or the "
                          "transition-regime effective viscosity (transition, Reynolds model, "
                          "Kn up to 10); default none")
    par.set_defaults(func=_parameters)


def _add_study_command(sub) -> None:
    """The ``narrowgap study`` subcommand and its options."""
    stu = sub.add_parser(
        "study", help="run a parameter study from a TOML file",
        description="Run the parameter study a TOML file describes (mesh, plate, supports, "
                    "gap widths, gas, models, what to compute; see the user guide, "
                    "'Parameter studies'). Each finished point is written to DIR/points/ as "
                    "it completes; a re-run into the same DIR computes only the points not "
                    "done yet (failed ones included). At the end: DIR/table.csv, "
                    "DIR/table.json (one row per point and mode or frequency), DIR/report.md "
                    "and PNG plots of the first mode against each swept parameter (PNGs need "
                    "matplotlib: pip install 'skfem-narrowgap[figures]'). Exit code 3 when "
                    "some points failed.")
    stu.add_argument("file", help="the study file (.toml); relative mesh paths are read "
                                  "from its folder")
    where = stu.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=None, metavar="N",
                       help="run on N local worker processes (default: [run] workers of "
                            "the file, else in this process)")
    where.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="run on the Dask cluster of this scheduler, e.g. "
                            "tcp://10.0.0.1:8786 (pip install 'skfem-narrowgap[dask]')")
    stu.add_argument("--out", default=None, metavar="DIR",
                     help="results directory (default: [run] out of the file, else "
                          "./<file name>_results)")
    stu.add_argument("--no-plots", action="store_true", help="write no PNG plots")
    stu.add_argument("--quiet", action="store_true", help="no progress lines")
    stu.set_defaults(func=_study)


def _build_parser() -> _Parser:
    """The ``narrowgap`` argument parser with its three subcommands."""
    parser = _Parser(
        prog="narrowgap",
        description="Viscothermal narrow-gap air layers (Beltman et al., 'Air loads on solar "
                    "panels during launch') for scikit-fem. SI units, exp(i omega t).",
        epilog="examples:\n"
               "  narrowgap reproduce --out reproduction   # the paper's tables and figures\n"
               "  narrowgap parameters --frequency 5 --gap-mm 3 --half-length-mm 490\n"
               "  narrowgap parameters --frequency 20 --gap-mm 10 --pressure 1000\n"
               "  narrowgap study panel.toml --workers 2   # a parameter study from a file\n"
               "For your own panels, use the Python API (see README.md and the user guide).",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    _add_reproduce_command(sub)
    _add_parameters_command(sub)
    _add_study_command(sub)
    return parser


def _run_command(args: argparse.Namespace) -> int:
    """Run the chosen subcommand; its errors and Ctrl-C become one stderr line and an exit code."""
    try:
        return args.func(args)
    except KeyboardInterrupt:
        print(_interrupted(args), file=sys.stderr)
        return EXIT_INTERRUPTED
    except (ValueError, TypeError) as exc:
        print(f"narrowgap {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"narrowgap {args.command}: error: cannot write the results ({exc}); choose "
              f"another directory with --out", file=sys.stderr)
        return 1


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``narrowgap`` console script; returns the exit code."""
    _limit_blas_threads()
    parser = _build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    return _run_command(args)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
