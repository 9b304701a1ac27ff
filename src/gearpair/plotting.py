"""matplotlib figures of result objects. Imported only when a plot is asked for."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .results import SteadyState, Trajectory

__all__ = ["check_plot_path", "plot_trajectory"]


def check_plot_path(path: str | Path) -> Path:
    """Refuse a plot file name matplotlib cannot write, before any work is done."""
    from .io import check_writable

    path = Path(path)
    if path.suffix.lower() not in (".png", ".pdf", ".svg"):
        raise ValueError(f"--plot must end in .png, .pdf or .svg, got {str(path)!r}")
    return check_writable("--plot", path)


def _title(trajectory: Trajectory, steady: SteadyState | None) -> str:
    m = trajectory.model
    head = f"Ω = {m.omega:.6g}, ζ = {m.zeta:.4g}, f0 = {m.f0:.4g}"
    if steady is None:
        return head
    if steady.periodic:
        return f"{head} — period {steady.period}, type {steady.type.value}"
    return f"{head} — not periodic (best n = {steady.best_period}, deviation {steady.deviation:.1e})"


def plot_trajectory(trajectory: Trajectory, path: str | Path, steady: SteadyState | None = None,
                    show_periods: int = 8) -> Path:
    """Time history, phase plane with Poincaré points, and amplitude spectrum, in one figure."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = check_plot_path(path)
    T = trajectory.model.period
    t, u, v = trajectory.t, trajectory.u, trajectory.v
    fig, (ax_t, ax_p, ax_s) = plt.subplots(1, 3, figsize=(15, 4.5), constrained_layout=True)

    last = t >= t[-1] - show_periods * T
    ax_t.plot(t[last] / T, u[last], lw=1.0)
    for b in (-1.0, 1.0):
        ax_t.axhline(b, color="0.6", lw=0.8, ls="--")
    ax_t.set_xlabel("t / T")
    ax_t.set_ylabel("u")
    ax_t.set_title("time history (last periods)")

    ax_p.plot(u, v, lw=0.5, color="0.4")
    ax_p.plot(trajectory.poincare[:, 0], trajectory.poincare[:, 1], "o", ms=4, color="C3",
              label=f"Poincaré points (Ωt = {trajectory.phase:.3g} mod 2π)")
    for b in (-1.0, 1.0):
        ax_p.axvline(b, color="0.6", lw=0.8, ls="--")
    ax_p.set_xlabel("u")
    ax_p.set_ylabel("u'")
    ax_p.legend(loc="upper right", fontsize=8)
    ax_p.set_title("phase plane")

    # One-sided amplitude spectrum over whole periods: harmonics of Ω fall on bins.
    dt = t[1] - t[0]
    spectrum = np.abs(np.fft.rfft(u - u.mean())) * 2.0 / u.size
    freq = np.fft.rfftfreq(u.size, dt) * 2.0 * np.pi / trajectory.model.omega
    ax_s.semilogy(freq, np.maximum(spectrum, 1e-16), lw=0.8)
    ax_s.set_xlim(0.0, min(freq[-1], 8.0))
    ax_s.set_xlabel("frequency / Ω")
    ax_s.set_ylabel("|U|")
    ax_s.set_title("amplitude spectrum")

    fig.suptitle(_title(trajectory, steady))
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


TYPE_COLOURS = {"I": "C0", "II": "C1", "III": "C3", "IV": "C2", "None": "0.5"}
SPECIAL_MARKERS = {"fold": ("s", "k"), "period_doubling": ("D", "m"), "grazing": ("o", "0.3")}


def plot_response(diagram, path: str | Path, quantity: str = "amplitude") -> Path:
    """Response diagram as in the paper: solid stable, dashed unstable, coloured by motion type.

    Parameters
    ----------
    diagram : ResponseDiagram
    path : str or Path
    quantity : {"amplitude", "u_max", "u_min"}
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    if quantity not in ("amplitude", "u_max", "u_min"):
        raise ValueError(f"quantity must be amplitude, u_max or u_min, got {quantity!r}")
    path = check_plot_path(path)
    fig, ax = plt.subplots(figsize=(9, 5.5), constrained_layout=True)
    for branch in diagram.branches:
        x, y = branch.values, getattr(branch, quantity)
        kinds = [str(t) for t in branch.types]
        width = 1.6 if branch.period == 1 else 1.0
        # One line piece per run of equal (type, stability).
        start = 0
        for k in range(1, len(branch) + 1):
            if k == len(branch) or kinds[k] != kinds[start] or branch.stable[k] != branch.stable[start]:
                piece = slice(start, min(k + 1, len(branch)))
                ax.plot(x[piece], y[piece], color=TYPE_COLOURS.get(kinds[start], "0.5"), lw=width,
                        ls="-" if branch.stable[start] else "--")
                start = k
        for sp in branch.special_points:
            marker, colour = SPECIAL_MARKERS.get(sp.kind, ("x", "k"))
            yk = np.interp(sp.value, *sorted_pair(x[sp.index:sp.index + 2], y[sp.index:sp.index + 2]))
            ax.plot(sp.value, yk, marker, color=colour, ms=5, mfc="none")
    if diagram.overlay is not None and len(diagram.overlay.get("values", ())):
        ax.plot(diagram.overlay["values"], diagram.overlay[quantity], ".", color="k", ms=3, alpha=0.6)
    ax.set_xlim(min(diagram.start, diagram.stop), max(diagram.start, diagram.stop))
    ax.set_xlabel("Ω" if diagram.parameter == "omega" else diagram.parameter)
    ax.set_ylabel({"amplitude": "amplitude (u_max - u_min)/2", "u_max": "u_max", "u_min": "u_min"}[quantity])
    handles = [Line2D([], [], color=c, label=f"type {t}") for t, c in TYPE_COLOURS.items() if t != "None"]
    handles += [Line2D([], [], color="k", ls="-", label="stable"), Line2D([], [], color="k", ls="--", label="unstable")]
    handles += [Line2D([], [], marker=m, color=c, ls="", mfc="none", label=k.replace("_", " "))
                for k, (m, c) in SPECIAL_MARKERS.items()]
    if diagram.overlay is not None:
        handles.append(Line2D([], [], marker=".", color="k", ls="", label="direct integration"))
    ax.legend(handles=handles, fontsize=8, loc="best")
    ax.set_title(f"response diagram ({diagram.method}), " + _title_model(diagram.model))
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def sorted_pair(x, y):
    """(x, y) ordered by x, as np.interp wants."""
    order = np.argsort(x)
    return np.asarray(x)[order], np.asarray(y)[order]


def _title_model(model) -> str:
    if model.paper:
        p = model.paper
        return f"ε = {p['eps']:g}, ζ = {model.zeta:.4g}, f0 = {p['f0']:g}, f1 = {p['f1']:g}, θ = {p['theta']:.3g}"
    return f"ζ = {model.zeta:.4g}, f0 = {model.f0:g}"
