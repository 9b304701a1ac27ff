"""``gearpair reproduce``: the paper's figures, each claim checked; ``gearpair section``: the
Poincaré section of one run split into regular and irregular intervals (Fig. 11)."""

from __future__ import annotations

import sys

from .options import (GIVEN, CommandOutputs, check_tolerances_are_used, UsageError, add_integration_options, add_model_options, model_from_args,
                      start_from_args, window_from_args)


def register(sub) -> None:
    p = sub.add_parser(
        "reproduce", help="the paper's figures, each claim of its sect. 6 checked against the numbers",
        description="Reproduce panels of Figs. 4-12 of Theodossiades & Natsiavas (2000): for each, NAME.png, "
        "NAME.svg and NAME.nc, and for the run checks.json (every claim with its verdict and the numbers that "
        "decide it) and index.html. Names: panels (fig4a ... fig12b), figures (fig10 = fig10a-f) or all.")
    p.add_argument("names", nargs="*", metavar="NAME", help="panels or figures to reproduce (default all)")
    p.add_argument("--out", metavar="DIR", help="folder to write (new, empty, or an earlier reproduction with "
                   "--overwrite)")
    p.add_argument("--quick", action="store_true", help="coarser response diagrams, the same verdicts: all "
                   "panels in about 1 minute once numba's caches are warm")
    p.add_argument("--overwrite", action="store_true", help="replace an earlier reproduction in --out")
    p.add_argument("--list", action="store_true", help="list the panels and exit")
    p.set_defaults(run=run)

    s = sub.add_parser(
        "section", help="Poincaré section of one run, regular and irregular intervals apart (Fig. 11)",
        description="Integrate from (u0, u'0) and mark each Poincaré point regular when the motion returns "
        "within --tol after --period sections (in runs of at least --min-run): the two sections of Fig. 11.")
    add_model_options(s)
    add_integration_options(s)
    g = s.add_argument_group("section")
    g.add_argument("--period", type=int, default=4, help="n of the regular motion (default 4)")
    g.add_argument("--regular-tol", type=float, default=0.1,
                   help="return distance of a regular point after --period sections (default 0.1)")
    g.add_argument("--min-run", type=int, default=8, help="shortest regular interval, in sections (default 8)")
    o = s.add_argument_group("output")
    o.add_argument("--json", action="store_true", help="print a JSON document on stdout")
    o.add_argument("--plot", metavar="FILE", help="figure: .png, .pdf or .svg")
    o.add_argument("--overwrite", action="store_true", help="replace an existing --plot")
    s.set_defaults(run=run_section, out=None)


def run(args) -> int:
    from ..reproduce import PANELS, run as reproduce, select

    if args.list:
        given = [f"--{d}" for d in ("out", "quick", "overwrite") if getattr(args, d)] + (["NAME"] if args.names else [])
        if given:
            raise UsageError(f"gearpair: --list only lists the panels; {given[0]} would change nothing: remove it")
        for name, panel in PANELS.items():
            print(f"{name:8s} {panel.title}")
        return 0
    if args.out is None:
        raise UsageError("gearpair: reproduce needs --out DIR (the folder for the figures and checks.json)")
    select(args.names)  # an unknown name is refused before anything is made
    report = reproduce(args.names, args.out, quick=args.quick, overwrite=args.overwrite,
                       log=lambda text: print(text, file=sys.stderr, flush=True))
    counts = report.verdicts()
    print(f"{len(report.figures)} panels in {report.seconds:.0f} s, {sum(counts.values())} distinct claims: "
          + ", ".join(f"{n} {v}" for v, n in counts.items())
          + f"; wrote {report.folder}/index.html and checks.json")
    for c in report.document()["claims"]:
        if c["verdict"] != "supported":
            print(f"  {', '.join(c['panels'])}: {c['verdict']}: {c['claim']} — {c['measured']}")
    if report.failed:
        print(f"gearpair: {len(report.failed)} panel(s) failed: {', '.join(report.failed)} (see checks.json)",
              file=sys.stderr)
        return 1
    return 0


def run_section(args) -> int:
    import json

    from .. import _validate
    from ..dynamics.maps import interval_section

    from ..dynamics.maps import regular_tol

    # The section neither classifies its window nor samples it densely: these would change nothing.
    unused = [f"--{d.replace('_', '-')}" for d in ("tol", "max_period", "samples_per_period", "max_steps")
              if d in getattr(args, GIVEN, ())]
    if unused:
        raise UsageError(f"gearpair: {unused[0]} does not apply to section (its rule is --regular-tol, its samples "
                         f"the section points): remove it")
    model, options = model_from_args(args)
    u0, v0 = start_from_args(args, options)
    for key in ("samples_per_period", "max_steps"):
        if key in options:
            raise UsageError(f"gearpair: {args.config}: [simulate] {key} does not apply to section")
    window = window_from_args(args, {"periods": 2000} | options)
    check_tolerances_are_used(args, model, window)
    _validate.count("--period", args.period, 1, 64)
    regular_tol("--regular-tol", args.regular_tol)
    _validate.count("--min-run", args.min_run, 1)
    outputs = CommandOutputs(args, ())
    section = interval_section(model, u0, v0, window=window, period=args.period, tol=args.regular_tol,
                               min_run=args.min_run)

    def plot(path):
        from ..plotting import plot_section, save

        save(plot_section(section), path)

    outputs.finish(write=None, plot=plot)
    regular = int(section.regular.sum())
    runs = [(a, b) for a, b, r in section.intervals if r]
    if args.json:
        print(json.dumps({"omega": model.omega, "period": args.period, "regular_tol": args.regular_tol, "sections": int(section.regular.size),
                          "regular": regular, "intervals": [[int(a), int(b), bool(r)] for a, b, r in section.intervals],
                          "poincare": section.trajectory.poincare.tolist(), "regular_mask": section.regular.tolist()}))
    else:
        print(f"Ω = {model.omega:.8g}: {regular} of {section.regular.size} sections regular (n = {args.period} within "
              f"{args.regular_tol:g}), in {len(runs)} regular interval(s); the longest {max((b - a for a, b in runs), default=0)}"
              " sections")
        print("\n".join(outputs.written()))
    return 0
