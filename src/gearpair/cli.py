"""The ``gearpair`` command line: a thin layer over the public API.

Only argparse is imported at start-up, so ``gearpair --help`` is instant; numba and the
kernels load when a command runs. Bad input ends with one line on stderr and exit status
2; a solver that stops early, with its message and exit status 1.
"""

from __future__ import annotations

import argparse
import sys

# Model parameters in the paper's form (eq. 4) and the simulate options, by flag.
PAPER_FLAGS = ("eps", "mu", "zeta", "f0", "f1", "theta", "omega")
SIMULATE_FLAGS = ("u0", "v0", "transient", "periods", "phase", "samples_per_period", "rtol", "atol", "max_steps")
# Keys of a config file's [simulate] table that the simulate() keyword spells differently.
_CONFIG_ALIASES = {"poincare_phase": "phase"}


class UsageError(Exception):
    """Bad command-line input: reported in one line, exit status 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(f"{self.prog}: {message}")


def _add_model_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("model (paper eq. 4; default: the preset's values)")
    group.add_argument("--preset", help="a parameter set of the paper, by figure (default fig5); see `gearpair presets`")
    group.add_argument("--config", metavar="FILE", help="TOML file with a [paper], [model] or [physical] table")
    group.add_argument("--eps", type=float, help="stiffness variation ε: w = 1 + 2ε cos Ωt")
    group.add_argument("--mu", type=float, help="damping as ζ = εμ")
    group.add_argument("--zeta", type=float, help="damping ratio ζ directly (instead of --mu)")
    group.add_argument("--f0", type=float, help="mean load f0")
    group.add_argument("--f1", type=float, help="forcing amplitude: f = f0 + ε f1 cos(Ωt + θ)")
    group.add_argument("--theta", type=float, help="forcing phase θ (rad)")
    group.add_argument("--omega", type=float, help="mesh frequency Ω")


def _add_simulate_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("integration")
    group.add_argument("--u0", type=float, help="u at t = 0 (default 0)")
    group.add_argument("--v0", type=float, help="u' at t = 0 (default 0)")
    group.add_argument("--transient", type=int, help="forcing periods discarded first (default 400)")
    group.add_argument("--periods", type=int, help="forcing periods sampled (default 64)")
    group.add_argument("--phase", type=float, help="Poincaré phase Ωt mod 2π in rad (default 0)")
    group.add_argument("--samples-per-period", type=int, help="dense samples per period (default 64)")
    group.add_argument("--rtol", type=float, help="relative tolerance (default 1e-10)")
    group.add_argument("--atol", type=float, help="absolute tolerance (default 1e-12)")
    group.add_argument("--max-steps", type=int, help="bound on attempted steps")
    group.add_argument("--tol", type=float, default=1e-6,
                       help="relative tolerance for calling the Poincaré sequence periodic (default 1e-6)")


def _add_output_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("output")
    group.add_argument("--json", action="store_true", help="print a JSON document on stdout")
    group.add_argument("--out", metavar="FILE", help="data file: .csv or .nc (NetCDF)")
    group.add_argument("--plot", metavar="FILE", help="figure: .png, .pdf or .svg")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="gearpair",
        description="Nonlinear dynamics of a gear pair with backlash and periodic mesh stiffness "
        "(Theodossiades & Natsiavas, J. Sound Vib. 229(2), 2000).",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sim = sub.add_parser(
        "simulate",
        help="integrate eq. 2 and report the steady state",
        description="Integrate u'' + 2ζu' + w(t)g(u) = f(t), restarting exactly at every u = ±1, "
        "then report the period, motion type and extremes of the sampled window.",
    )
    _add_model_options(sim)
    _add_simulate_options(sim)
    _add_output_options(sim)
    sub.add_parser("presets", help="list the paper's parameter sets")
    return parser


def _model(args):
    """The model from --config or --preset, with the command line's parameters applied."""
    from .config import load_config
    from .presets import DEFAULT_PRESET, preset

    given = {name: getattr(args, name) for name in PAPER_FLAGS if getattr(args, name) is not None}
    if args.config is not None:
        if args.preset is not None:
            raise UsageError("gearpair: --config and --preset cannot be combined")
        model, options = load_config(args.config)
        extra = sorted(set(given) - {"omega"})
        if extra:
            raise UsageError(f"gearpair: --{extra[0]} cannot be combined with --config (edit the file; only --omega may override it)")
        if "omega" in given:
            model = model.replace(omega=given["omega"])
        return model, {_CONFIG_ALIASES.get(k, k): v for k, v in options.items()}
    try:
        return preset(args.preset or DEFAULT_PRESET, **given), {}
    except TypeError as exc:  # an override the preset's form does not take
        raise UsageError(f"gearpair: {exc}") from exc


def _simulate(args) -> int:
    import json

    from .integrate import simulate
    from .io import check_data_path, save_trajectory, simulation_document
    from .plotting import check_plot_path
    from .steady_state import steady_state

    if args.out is not None:
        check_data_path(args.out)
    if args.plot is not None:
        check_plot_path(args.plot)
    model, options = _model(args)
    options.update({k: getattr(args, k) for k in SIMULATE_FLAGS if getattr(args, k) is not None})
    if args.plot is not None and options.get("samples_per_period", 1) == 0:
        raise UsageError("gearpair: --plot needs --samples-per-period >= 1")
    u0 = options.pop("u0", 0.0)
    v0 = options.pop("v0", 0.0)
    trajectory = simulate(model, u0, v0, **options)
    steady = steady_state(trajectory, tol=args.tol) if trajectory.status.ok else None
    if args.json:
        print(json.dumps(simulation_document(trajectory, steady), indent=1))
    if not trajectory.status.ok:
        print(f"gearpair: {trajectory.message}", file=sys.stderr)
        return 1
    if args.out is not None:
        save_trajectory(trajectory, args.out)
    if args.plot is not None:
        from .plotting import plot_trajectory

        plot_trajectory(trajectory, args.plot, steady)
    if not args.json:
        print(_summary(trajectory, steady, args))
    return 0


def _summary(trajectory, steady, args) -> str:
    m = trajectory.model
    if steady.periodic:
        what = f"period-{steady.period} motion of type {steady.type.value}"
    else:
        what = (f"not periodic to tol within {trajectory.periods} periods "
                f"(closest: n = {steady.best_period}, deviation {steady.deviation:.2e})")
    lines = [
        f"Ω = {m.omega:.6g}, ζ = {m.zeta:.6g}, f0 = {m.f0:.6g}: {what}",
        f"u_min = {steady.u_min:.10g}, u_max = {steady.u_max:.10g}, amplitude = {steady.amplitude:.10g}",
        f"{trajectory.stats['steps']} steps, {trajectory.stats['crossings']} crossings of u = ±1",
    ]
    lines += [f"wrote {path}" for path in (args.out, args.plot) if path is not None]
    return "\n".join(lines)


def _presets() -> int:
    from .presets import PRESETS

    for name, p in PRESETS.items():
        print(f"{name:12s} {p.description}")
    return 0


def main(argv=None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return 2
        if args.command == "presets":
            return _presets()
        return _simulate(args)
    except (UsageError, ValueError, OSError) as exc:
        message = " ".join(str(exc).split())
        print(message if message.startswith("gearpair") else f"gearpair: error: {message}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
