"""What every figure shares: pyplot without a display, the output check, labels, saving."""

from __future__ import annotations

from pathlib import Path

from ..io.files import PLOT_SUFFIXES, check_output
from ..parameters import SYMBOLS as LABELS


def check_plot_path(path) -> Path:
    """Refuse a plot file name matplotlib cannot write, before any work is done."""
    return check_output(path, PLOT_SUFFIXES, "--plot")


def pyplot():
    """matplotlib.pyplot on the file-only Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save(fig, path: Path, dpi: int = 150) -> Path:
    """Write ``fig`` to ``path`` (checked by the caller before it drew) and release it."""
    fig.savefig(path, dpi=dpi)
    pyplot().close(fig)
    return path
