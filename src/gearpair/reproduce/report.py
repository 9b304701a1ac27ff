"""A reproduction run: every panel's image, data and claims into one folder, with
``checks.json`` and a self-contained ``index.html``.

The folder is built under a temporary name beside the target and put in place when the run
ends, so a run that fails leaves what was there untouched; a run stopped by Ctrl-C keeps the
panels it had finished (the report says which were not run). An existing folder is replaced
only with ``overwrite`` and only if it holds nothing but what an earlier reproduction wrote (its
marker lists those files; anything else refuses the overwrite, naming it, and nothing is
deleted). One run writes a folder at a time: the lock of `gearpair.output` (``.NAME.lock``
beside the folder) is taken before the folder is checked and held until the run ends.
"""

from __future__ import annotations

import html
import json
import os
import secrets
import shutil
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path

from .. import __version__
from ..stopping import Interrupted, check
from .claims import VERDICTS
from .compute import FULL, QUICK, Context
from .panels import GROUPS, PANELS

__all__ = ["Report", "run", "select", "verdicts", "count", "unique_claims", "MARKER", "foreign", "check_out"]

MARKER = ".gearpair-reproduce"
"""The file that marks a folder as written by `run`: JSON listing the files the run wrote (only
those are replaced with ``overwrite``)."""


def select(names) -> list[str]:
    """Panel names from panel or figure names (``fig10`` is fig10a-f; ``all`` is every panel),
    in the paper's order, each once."""
    names = list(names) or ["all"]
    chosen = set()
    for name in names:
        if name == "all":
            chosen |= set(PANELS)
        elif name in PANELS:
            chosen.add(name)
        elif name in GROUPS:
            chosen |= set(GROUPS[name])
        else:
            raise ValueError(f"figure must be a panel (fig4a ... fig12b), a figure (fig4 ... fig12) or all, "
                             f"got {name!r}; see `gearpair reproduce --list`")
    return [n for n in PANELS if n in chosen]


def _written(folder: Path) -> set[str] | None:
    """The names of the files the reproduction in ``folder`` wrote, from its marker (None: no
    marker gearpair can read, e.g. one of a version that did not list them)."""
    try:
        doc = json.loads((folder / MARKER).read_text())
        return {str(n) for n in doc["files"]}
    except (OSError, ValueError, KeyError, TypeError):
        return None


def foreign(folder) -> list[Path]:
    """What in the reproduction ``folder`` gearpair did not write: every entry but its marker and
    the plain files the marker lists (all of them when there is no readable marker). The one
    rule of what ``overwrite`` may delete."""
    folder = Path(folder)
    written = _written(folder) or set()
    return [p for p in sorted(folder.iterdir()) if p.name != MARKER
            and not (p.name in written and p.is_file() and not p.is_symlink())]


def _check_folder(out: Path) -> None:
    if not out.parent.is_dir():
        raise ValueError(f"--out must be in an existing folder, got {str(out)!r}")
    if not os.access(out.parent, os.W_OK):
        raise ValueError(f"--out must be in a writable folder, got {str(out)!r}")


def check_out(out, overwrite: bool = False) -> Path:
    """Refuse an output folder that cannot be written or must not be replaced (see the module
    docstring); the caller holds its lock."""
    out = Path(out)
    _check_folder(out)
    if out.is_symlink():
        raise ValueError(f"--out {str(out)!r} is a symbolic link: it is never replaced")
    if out.exists():
        if not out.is_dir():
            raise ValueError(f"--out must be a folder, got the file {str(out)!r}")
        if any(out.iterdir()):
            if not (out / MARKER).is_file():
                raise ValueError(f"--out {str(out)!r} holds files gearpair did not write; give a new or empty folder")
            others = foreign(out)
            if others:
                more = f" (and {len(others) - 1} more)" if len(others) > 1 else ""
                why = "" if _written(out) is not None else (
                    " (its marker lists no files: an empty one, or one written before markers listed them)")
                raise ValueError(f"--out {str(out)!r} holds {others[0].name}{more}, which gearpair did not write{why}: "
                                 "the folder is not replaced and nothing in it is deleted; give a new folder")
            if not overwrite:
                raise ValueError(f"--out {str(out)!r} holds an earlier reproduction; give --overwrite to replace it")
    return out


@dataclass
class Report:
    """What a run did: one entry per panel (as written to checks.json)."""

    folder: Path
    figures: list = field(default_factory=list)
    settings: dict = field(default_factory=dict)
    complete: bool = True
    seconds: float = 0.0

    def document(self) -> dict:
        claims = unique_claims(self.figures)
        return {"figures": self.figures, "claims": claims, "verdicts": count(claims), "version": __version__,
                "settings": self.settings, "complete": self.complete, "seconds": round(self.seconds, 1)}

    @property
    def failed(self) -> list[str]:
        return [f["name"] for f in self.figures if f["status"] != "done"]

    def verdicts(self) -> dict:
        """How many distinct claims got each verdict (a claim several panels show counts once)."""
        return count(unique_claims(self.figures))


def unique_claims(figures) -> list[dict]:
    """Each claim once (by its key), in the order of first appearance."""
    seen = {}
    for f in figures:
        for c in f.get("claims", ()):
            seen.setdefault(c["key"], c)
    return list(seen.values())


def count(claims) -> dict:
    """{verdict: number of claims}, every verdict listed."""
    out = dict.fromkeys(VERDICTS, 0)
    for c in claims:
        out[c["verdict"]] += 1
    return out


def verdicts(names=("all",), *, quick: bool = False, settings=None) -> dict:
    """The verdict of every distinct claim of the panels ``names``, computed without drawing
    (what a run would write into checks.json): {key: claim as a dict}."""
    ctx = Context(settings or (QUICK if quick else FULL))
    out = {}
    for name in select(names):
        for c in PANELS[name].claims(ctx):
            out.setdefault(c.key, c.as_dict())
    return out


def run(names, out, *, quick: bool = False, overwrite: bool = False, log=None) -> Report:
    """Reproduce the panels ``names`` into the folder ``out``; see the module docstring.

    ``log`` is called with a line of text before and after each panel.
    """
    from ..output import _Lock  # the one-writer rule of every output (private there; used as is)

    panels = select(names)
    out = Path(out)
    _check_folder(out)  # before the lock: its file goes into that folder
    lock = _Lock(out, "--out")
    lock.acquire()
    try:
        return _run(panels, check_out(out, overwrite), quick, log)
    finally:
        lock.release()


def _run(panels, out: Path, quick: bool, log) -> Report:
    settings = QUICK if quick else FULL
    ctx = Context(settings)
    staging = out.parent / f".{out.name}.{secrets.token_hex(4)}.partial"
    staging.mkdir()
    report = Report(out, settings={"quick": quick, **settings.as_dict()})
    started = time.perf_counter()
    interrupted = None
    try:
        for i, name in enumerate(panels):
            try:
                check()
            except Interrupted as exc:
                interrupted = exc
                break
            if log:
                log(f"[{i + 1}/{len(panels)}] {name}: {PANELS[name].title}")
            t = time.perf_counter()
            try:
                entry = _panel(ctx, name, staging)
            except Interrupted as exc:
                interrupted = exc
                break
            except Exception as exc:  # a figure that fails is reported; the others still run
                entry = {"name": name, "title": PANELS[name].title, "status": "failed", "image": None, "data": None,
                         "error": f"{type(exc).__name__}: {exc}", "traceback": traceback.format_exc(limit=4),
                         "claims": []}
            entry["seconds"] = round(time.perf_counter() - t, 2)
            report.figures.append(entry)
            if log:
                verdicts = ", ".join(c["verdict"] for c in entry["claims"]) or entry.get("error", "")
                log(f"    {entry['status']} in {entry['seconds']:.1f} s: {verdicts}")
        done = {f["name"] for f in report.figures}
        for name in panels:
            if name not in done:
                report.figures.append({"name": name, "title": PANELS[name].title, "status": "not run: interrupted",
                                       "image": None, "data": None, "claims": []})
        report.complete = interrupted is None and not report.failed
        report.seconds = time.perf_counter() - started
        (staging / "checks.json").write_text(json.dumps(report.document(), indent=1))
        (staging / "index.html").write_text(_page(report))
        files = sorted(p.name for p in staging.iterdir())
        (staging / MARKER).write_text(json.dumps({"written_by": f"gearpair {__version__} reproduce",
                                                  "files": files}, indent=1))
        _commit(staging, out)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    if interrupted is not None:
        finished = sum(f["status"] == "done" for f in report.figures)
        raise Interrupted(interrupted.signum, f"the {finished} panels finished are in {out} (checks.json and "
                                              f"index.html say which were not run)")
    return report


def _panel(ctx: Context, name: str, folder: Path) -> dict:
    import matplotlib

    result = PANELS[name].make(ctx)
    # SVG text as text, not outlines: the legends (folds, period doublings, grazings) stay
    # searchable and selectable.
    with matplotlib.rc_context({"svg.fonttype": "none"}):
        for suffix in (".png", ".svg"):
            result.figure.savefig(folder / f"{name}{suffix}", dpi=120)
    data = result.data.assign_attrs(gearpair_version=__version__, Conventions="CF-1.10",
                                    source="gearpair reproduce", panel=name)
    data.to_netcdf(folder / f"{name}.nc")
    return {"name": name, "title": PANELS[name].title, "status": "done", "image": f"{name}.png",
            "vector_image": f"{name}.svg", "data": f"{name}.nc", "claims": [c.as_dict() for c in result.claims]}


GLOSSARY = """<div class='glossary'><b>Reading the panels.</b> u is the relative displacement of the gears in
units of half the backlash, so the teeth are in contact for |u| &gt; 1 (u &gt; 1 the drive side, u &lt; −1 the
back side). <b>u_max</b> is the largest u over a period of the steady motion (what the response diagrams draw
against the forcing frequency Ω). Motion types, one colour each in every panel: <b>type I</b> (blue) no impact,
u &gt; 1 throughout; <b>type II</b> (orange) impacts on one side: the teeth separate and meet on the drive side
only; <b>type III</b> (red) double-sided impacts, both sides touched; <b>type IV</b> (green) no contact, free
flight within the backlash (f0 = 0 only). Solid lines are stable motions, dashed unstable; thick lines period 1,
thin period 2. The parameters are printed as the paper writes them (ε, ζ = εμ, f0, f1 with f̂1 = εf1,
θ).</div>"""


def _commit(staging: Path, out: Path) -> None:
    """Put the finished folder in place; an earlier reproduction there goes only after, and only
    the files it wrote (the folder is checked again: the user may have put a file there while the
    run lasted, which then refuses the overwrite)."""
    old = None
    if out.exists():
        others = foreign(out)
        if others:
            raise ValueError(f"--out {str(out)!r}: {others[0].name} appeared there while this run was writing, "
                             "and gearpair did not write it: the folder is left as it was (nothing was written)")
        old = out.parent / f".{out.name}.{secrets.token_hex(4)}.old"
        out.rename(old)
    staging.rename(out)
    if old is not None:
        for name in _written(old) or ():
            if (old / name).is_file() and not (old / name).is_symlink():
                (old / name).unlink()
        (old / MARKER).unlink(missing_ok=True)
        try:
            old.rmdir()
        except OSError:  # a file of the user's arrived in the instant since the check: kept
            import warnings

            warnings.warn(f"--out {out}: the earlier reproduction's folder, moved to {old}, held a file gearpair "
                          "did not write; it was kept there", UserWarning, stacklevel=3)


def _shift_text(c: dict) -> str:
    s = c.get("shift")
    if not s or s.get("model") is None:
        return ""
    return (f"<div class='shift'>the paper's {html.escape(s['parameter'])} = {s['paper']:.7g}; the model's = "
            f"{s['model']:.7g} ({100 * s['relative_shift']:+.3f} %): {html.escape(s['how'])}</div>")


def _page(report: Report) -> str:
    counts = report.verdicts()
    rows = []
    for f in report.figures:
        claims = "".join(
            f"<tr class='{c['verdict'].replace(' ', '-')}'><td class='v'>{c['verdict']}</td><td>"
            f"{html.escape(c['claim'])}<div class='rule'>rule: {html.escape(c['rule'])}</div>"
            + (f"<div class='rule'>shown by {', '.join(c['panels'])}</div>" if len(c.get('panels', ())) > 1 else "")
            + f"</td><td>{html.escape(c['measured'])}{_shift_text(c)}</td></tr>"
            for c in f["claims"])
        if f["status"] == "done":
            body = (f"<img src='{f['image']}' alt='{html.escape(f['title'])}'>"
                    f"<p class='files'><a href='{f['vector_image']}'>SVG</a> · <a href='{f['data']}'>data (NetCDF)</a>"
                    f" · {f['seconds']:.1f} s</p>")
        else:
            body = f"<p class='failed'>{html.escape(f['status'])}: {html.escape(f.get('error', ''))}</p>"
        table = (f"<table><tr><th>verdict</th><th>the paper says</th><th>measured</th></tr>{claims}</table>"
                 if claims else "")
        rows.append(f"<section id='{f['name']}'><h2>{html.escape(f['title'])}</h2>{body}{table}</section>")
    mode = "quick" if report.settings.get("quick") else "full"
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>gearpair: the paper reproduced</title>
<style>
body {{ font-family: system-ui, sans-serif; max-width: 1100px; margin: 1.5em auto; padding: 0 1em; color: #222; }}
section {{ border-top: 1px solid #ccc; padding: 0.6em 0 1.2em; }}
img {{ max-width: 100%; height: auto; border: 1px solid #eee; }}
table {{ border-collapse: collapse; width: 100%; font-size: 0.9em; margin-top: 0.5em; }}
td, th {{ border: 1px solid #ddd; padding: 0.35em 0.5em; vertical-align: top; text-align: left; }}
td.v {{ font-weight: bold; white-space: nowrap; }}
tr.supported td.v {{ color: #176117; background: #e8f5e8; }}
tr.contradicted td.v {{ color: #9b1c1c; background: #fbeaea; }}
tr.supported-at-a-shifted-value td.v {{ color: #7a5200; background: #fdf3dc; }}
tr.undecided td.v {{ color: #444; background: #eee; }}
.shift {{ color: #7a5200; font-size: 0.85em; margin-top: 0.2em; }}
.rule {{ color: #666; font-size: 0.85em; margin-top: 0.2em; }}
.failed {{ color: #9b1c1c; font-weight: bold; }}
.files {{ font-size: 0.85em; color: #555; }}
.glossary {{ font-size: 0.9em; background: #f7f7f7; padding: 0.5em 0.8em; border: 1px solid #e4e4e4; }}
</style></head><body>
<h1>Theodossiades &amp; Natsiavas (2000), reproduced by gearpair {html.escape(__version__)}</h1>
<p>{len(report.figures)} panels ({mode} resolution) in {report.seconds:.0f} s;
{sum(counts.values())} distinct claims: {', '.join(f'{n} {v}' for v, n in counts.items())}
{'' if report.complete else '; <b>incomplete</b>: ' + html.escape(', '.join(report.failed))}.
Each verdict is computed by the rule shown under the claim; the values are in checks.json. A claim shown by
several panels is listed under each and counted once. <i>Supported at a shifted value</i>: the rule fails at
the paper's value of the parameter and holds at the model's, found by the same measure (both values and the
relative shift are given); <i>undecided</i>: a measurement's error bar straddles the rule's threshold.</p>
{GLOSSARY}
<nav>{' · '.join(f"<a href='#{f['name']}'>{f['name']}</a>" for f in report.figures)}</nav>
{''.join(rows)}
<script>
// Marks every image as loaded or not, so a headless browser's DOM tells whether the page is whole.
window.addEventListener("load", function () {{
  var missing = 0;
  for (var i = 0; i < document.images.length; i++) {{
    var img = document.images[i], ok = img.complete && img.naturalWidth > 0;
    img.setAttribute("data-loaded", ok ? "1" : "0");
    if (!ok) missing++;
  }}
  document.body.setAttribute("data-images-missing", String(missing));
}});
</script>
</body></html>
"""
