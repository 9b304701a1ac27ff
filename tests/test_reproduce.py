"""`gearpair reproduce`: panels, checks.json, index.html, and the page as a browser shows it.

A representative subset runs at --quick resolution in every suite (a response diagram with the
paper's method overlaid, a Fig. 5 time history against direct integration, a Fig. 10 history,
the Fig. 11 sections, which locate the model's crisis); the verdicts of Figs. 10 and 11 (where
chaotic measurements could flip them) are computed at both resolutions without drawing. The whole
set, and all verdicts at both resolutions, are the slow tests (GEARPAIR_SLOW=1, together about
100 s on two shared cores with warm numba caches; the rest of the file about 60 s).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

from gearpair.reproduce import GROUPS, PANELS, QUICK, Context, run, select
from gearpair.reproduce.claims import VERDICTS, Shift, above, claim
from gearpair.reproduce.panels import resonance_claim
from gearpair.reproduce.report import verdicts

SUBSET = ["fig4a", "fig5b", "fig10a", "fig11"]
# The verdict of every distinct claim, at both resolutions: what the exact computation says (where it
# disagrees with the paper, that is kept). A change here is a change of finding, to be explained in
# docs/reproduce.md.
EXPECTED = {
    "fig4a-type-I-only": "supported", "fig4a-resonance": "supported", "fig4-type-I-withdraws": "supported",
    "fig4b-bending": "supported", "fig4b-coexistence": "supported", "fig4d-type-II": "contradicted",
    "fig5a-agreement": "supported", "fig5a-types": "supported", "fig5b-history": "supported",
    "fig5c-history": "supported", "fig5d-history": "supported", "fig6a-weak-variation": "supported",
    "fig6b-strong-variation": "contradicted", "sect6-linear-models": "supported", "sect6-duffing-model": "supported",
    "fig7a-eq28-accurate": "supported", "fig7b-type-I-withdraws": "supported", "fig7b-period-doubling": "supported",
    "fig8-phase": "supported", "fig9-damping": "supported", "fig9a-type-IV-exact": "supported",
    "fig9a-type-IV-method": "supported", "fig10a-period": "supported", "fig10b-period": "supported",
    "fig10c-period": "supported", "fig10d-crisis": "supported at a shifted value",
    "fig10e-intermittency": "supported at a shifted value", "fig11-small-chaotic-intervals": "contradicted",
    "fig10-chaotic-intervals-grow": "contradicted", "fig10f-chaotic": "supported",
    "fig10f-attractor": "supported at a shifted value", "fig10-second-crisis": "supported at a shifted value",
    "fig12a-superharmonics": "supported", "fig12a-agreement": "supported", "fig12b-superharmonics": "supported",
    "fig12b-agreement": "supported",
}

EVERY_PANEL = ["fig4a", "fig4b", "fig4c", "fig4d", "fig5a", "fig5b", "fig5c", "fig5d", "fig6a", "fig6b", "fig7a",
               "fig7b", "fig8a", "fig8b", "fig9a", "fig9b", "fig10a", "fig10b", "fig10c", "fig10d", "fig10e",
               "fig10f", "fig11", "fig12a", "fig12b"]


@pytest.fixture(scope="module")
def subset(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce") / "figures"
    report = run(SUBSET, out, quick=True)
    return out, report


def _check_folder(out, names):
    doc = json.loads((out / "checks.json").read_text())
    assert set(doc) >= {"figures", "claims", "verdicts", "version", "settings"}
    assert [f["name"] for f in doc["figures"]] == names
    for f in doc["figures"]:
        assert f["status"] == "done", f
        assert set(f) >= {"name", "title", "image", "data", "claims"}
        assert (out / f["image"]).stat().st_size > 5000 and (out / f"{f['name']}.svg").is_file()
        assert f["claims"], f"{f['name']} carries no claim"
        for c in f["claims"]:
            assert set(c) >= {"key", "claim", "verdict", "measured", "values", "panels"}
            assert c["verdict"] == EXPECTED[c["key"]], (c["key"], c["verdict"], c["measured"])
            assert c["measured"] and f["name"] in c["panels"]
            if c["verdict"] == "supported at a shifted value":
                shift = c["shift"]
                assert shift["model"] is not None and shift["paper"] is not None
                assert shift["relative_shift"] == pytest.approx((shift["model"] - shift["paper"]) / shift["paper"])
    # Each claim once, however many panels show it, and the counts are over those.
    keys = [c["key"] for c in doc["claims"]]
    assert len(keys) == len(set(keys)) == sum(doc["verdicts"].values())
    assert set(doc["verdicts"]) == set(VERDICTS)
    return doc


def test_every_panel_of_the_paper_is_listed_and_groups_select_their_panels():
    assert list(PANELS) == EVERY_PANEL
    assert select(["fig10"]) == ["fig10a", "fig10b", "fig10c", "fig10d", "fig10e", "fig10f"]
    assert select(["fig11", "fig4a", "fig4"]) == ["fig4a", "fig4b", "fig4c", "fig4d", "fig11"]
    assert select([]) == select(["all"]) == EVERY_PANEL
    assert set(GROUPS) == {"fig4", "fig5", "fig6", "fig7", "fig8", "fig9", "fig10", "fig11", "fig12"}
    with pytest.raises(ValueError, match="figure must be a panel"):
        select(["fig13"])


def test_subset_writes_images_data_and_a_verdict_for_every_claim(subset):
    import xarray as xr

    out, report = subset
    assert report.complete and not report.failed
    doc = _check_folder(out, SUBSET)
    assert doc["settings"]["quick"] is True
    for name in SUBSET:
        with xr.open_dataset(out / f"{name}.nc") as ds:
            assert ds.attrs["Conventions"] == "CF-1.10" and ds.attrs["gearpair_version"]
            assert ds.data_vars and all("units" in v.attrs and "long_name" in v.attrs for v in ds.data_vars.values())


def test_claim_verdicts_follow_the_numbers(subset):
    out, _ = subset
    doc = json.loads((out / "checks.json").read_text())
    by_name = {f["name"]: f for f in doc["figures"]}
    # Fig. 4(a): type I only, resonance near 1 -- the exact diagram's peak decides it.
    only_type1, resonance = by_name["fig4a"]["claims"]
    assert only_type1["values"]["impacting_points"] == 0 and only_type1["verdict"] == "supported"
    assert abs(resonance["values"]["omega_peak"] - 1) < 0.1 and resonance["verdict"] == "supported"
    # Fig. 10(a): n = 1 at 0.226 from the cascade's start state.
    assert by_name["fig10a"]["claims"][0]["values"]["period"] == 1
    # Fig. 11 at the paper's Ω: the n = 4 motion, every section regular; just below the model's
    # crisis (located 0.03-0.04 % below the paper's value, as the independent audit of issue 20
    # found) the section switches back and forth, but chaos dominates.
    intermittency, small = by_name["fig11"]["claims"]
    assert intermittency["values"]["paper"]["irregular_intervals"] == 0
    model = intermittency["values"]["model"]
    assert model["regular_intervals"] >= 2 and model["irregular_intervals"] >= 2 and model["regular_share"] < 0.5
    assert -4e-4 < intermittency["shift"]["relative_shift"] < -3e-4
    assert small["verdict"] == "contradicted" and small["shift"]["model"] == model["omega"]


def test_a_wrong_rule_yields_contradicted():
    # The same diagram and measure, the rule asked about the wrong frequency: the verdict turns.
    diagram = Context(QUICK).exact("fig4a")
    assert resonance_claim(diagram, near=1.0).verdict == "supported"
    wrong = resonance_claim(diagram, near=0.5)
    assert wrong.verdict == "contradicted" and wrong.values["omega_peak"] == resonance_claim(diagram).values["omega_peak"]


def test_an_error_bar_that_straddles_the_threshold_leaves_the_claim_undecided():
    # Fig. 10(f)'s λ1 over a window holding the end of the chaotic transient (issue 20): quick
    # +0.0017 ± 0.0047 straddles zero, full -0.0021 ± 0.0009 is below it by two error bars.
    assert above(0.0017, 0.0047) is None and above(-0.0021, 0.0009) is False and above(0.0351, 0.0005) is True
    assert above(float("nan"), 0.1) is None
    rule = "λ1 > 0 by two error bars"
    assert claim("chaos", rule, {}, above(0.0017, 0.0047), "-").verdict == "undecided"
    assert claim("chaos", rule, {}, above(-0.0021, 0.0009), "-").verdict == "contradicted"
    # Failing at the paper's value and holding at the model's is a shift, with its size.
    shift = Shift("Ω", 0.221314, 0.221233)
    moved = claim("crisis", rule, {}, False, "-", shift=shift, holds_shifted=True)
    assert moved.verdict == "supported at a shifted value"
    assert moved.as_dict()["shift"]["relative_shift"] == pytest.approx(-3.66e-4, abs=1e-6)
    assert claim("crisis", rule, {}, False, "-", shift=shift, holds_shifted=False).verdict == "contradicted"
    assert claim("crisis", rule, {}, False, "-", shift=shift, holds_shifted=None).verdict == "undecided"
    assert claim("crisis", rule, {}, True, "-", shift=shift, holds_shifted=False).verdict == "supported"
    # Shifted means the rule fails at the paper's value: undecided there stays undecided,
    # whatever the model's value says.
    assert claim("crisis", rule, {}, None, "-", shift=shift, holds_shifted=True).verdict == "undecided"
    assert claim("crisis", rule, {}, None, "-", shift=shift, holds_shifted=False).verdict == "undecided"


def test_gradual_needs_a_steady_fall_not_a_jump_and_a_plateau():
    from gearpair.reproduce.route import gradual

    omegas = [0.22123, 0.2212, 0.2210, 0.2208, 0.2206, 0.2205]
    # The model's regular shares (issue 20's sections): 92 % of the fall in the first step, then flat.
    jump = [0.0722, 0.0115, 0.0117, 0.0105, 0.0147, 0.00617]
    ok, v = gradual(omegas, jump)
    assert not ok and v["largest_step"] / v["fall"] > 0.9 and v["rank_correlation"] < 0.8
    # The same end points reached in even steps: gradual; with the first step carrying most of
    # it (yet monotone, rank correlation 1): not.
    assert gradual(omegas, list(np.linspace(0.0722, 0.00617, 6)))[0]
    steep = [0.0722, 0.012, 0.011, 0.010, 0.008, 0.00617]
    ok, v = gradual(omegas, steep)
    assert not ok and v["rank_correlation"] == pytest.approx(1.0)
    # Monotone and even but not down to complete chaos (<= 1 %): not.
    assert not gradual(omegas, list(np.linspace(0.30, 0.05, 6)))[0]


def test_the_route_to_chaos_gets_the_same_verdicts_at_both_resolutions():
    # The claims of Figs. 10 and 11 rest on chaotic orbits (intervals, lifetimes, λ1), where a
    # window's length could change a verdict: computed without drawing (about 16 s for both
    # resolutions), they agree with each other and with EXPECTED.
    quick, full = (verdicts(["fig10", "fig11"], quick=q) for q in (True, False))
    assert {k: c["verdict"] for k, c in quick.items()} == {k: c["verdict"] for k, c in full.items()} == {
        k: v for k, v in EXPECTED.items() if k in quick}
    assert len(quick) == 10


def test_an_existing_folder_is_refused_unless_it_is_an_earlier_reproduction_and_overwrite(subset, tmp_path):
    out, _ = subset
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("mine")
    with pytest.raises(ValueError, match="did not write"):
        run(["fig10a"], mine, quick=True)
    assert (mine / "notes.txt").read_text() == "mine" and len(list(tmp_path.iterdir())) == 1
    with pytest.raises(ValueError, match="--overwrite"):
        run(["fig10a"], out, quick=True)
    assert (out / "fig4a.png").is_file()


def _earlier_reproduction(folder, listed, others=()):
    """A folder as an earlier run leaves it: its marker listing ``listed``, those files, and
    ``others`` (files a user put there)."""
    from gearpair.reproduce.report import MARKER

    folder.mkdir()
    (folder / MARKER).write_text(json.dumps({"written_by": "gearpair reproduce", "files": list(listed)}))
    for name in (*listed, *others):
        (folder / name).write_text(name)
    return folder


def _state(folder):
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def test_overwrite_replaces_only_what_a_reproduction_wrote(tmp_path, capsys):
    from gearpair.cli import main
    from gearpair.reproduce.report import MARKER

    # A user's file in the folder refuses the overwrite, naming it; nothing is deleted, at the
    # command line (one line, status 2) as in the library -- also beside a bare (unlisting) marker.
    mixed = _earlier_reproduction(tmp_path / "rep", ["fig5b.png", "checks.json"], ["thesis.tex"])
    bare = tmp_path / "bare"
    bare.mkdir()
    (bare / MARKER).write_text("")
    (bare / "thesis.tex").write_text("notes")
    for folder in (mixed, bare):
        before = _state(folder)
        assert main(["reproduce", "fig10b", "--quick", "--out", str(folder), "--overwrite"]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "thesis.tex" in err[0] and "did not write" in err[0], err
        with pytest.raises(ValueError, match="thesis.tex"):
            run(["fig10b"], folder, quick=True, overwrite=True)
        assert _state(folder) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bare", "rep"]  # no staging, no lock left
    # Only listed files: one of them replaced by a folder of the user's is not gearpair's either.
    (mixed / "thesis.tex").unlink()
    (mixed / "fig5b.png").unlink()
    (mixed / "fig5b.png").mkdir()
    with pytest.raises(ValueError, match="fig5b.png"):
        run(["fig10b"], mixed, quick=True, overwrite=True)
    # Nothing but what a reproduction wrote: replaced, the old files gone, the new ones listed.
    shutil.rmtree(mixed)
    _earlier_reproduction(mixed, ["fig5b.png", "checks.json"])
    run(["fig10b"], mixed, quick=True, overwrite=True)
    names = {p.name for p in mixed.iterdir()}
    assert "fig5b.png" not in names and {"fig10b.png", "fig10b.svg", "fig10b.nc", "checks.json"} <= names
    assert set(json.loads((mixed / MARKER).read_text())["files"]) == names - {MARKER}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bare", "rep"]


def test_a_file_put_in_the_folder_during_the_run_refuses_the_overwrite_at_the_end(tmp_path, monkeypatch):
    import gearpair.reproduce.report as report

    folder = _earlier_reproduction(tmp_path / "rep", ["fig5b.png", "checks.json"])

    def panel(ctx, name, staging):  # a panel drawn instantly, while the user saves a file into --out
        (staging / f"{name}.png").write_text("new")
        (folder / "thesis.tex").write_text("notes")
        return {"name": name, "title": name, "status": "done", "image": f"{name}.png", "vector_image": "",
                "data": "", "claims": []}

    monkeypatch.setattr(report, "_panel", panel)
    before = _state(folder)
    with pytest.raises(ValueError, match="thesis.tex appeared there"):
        run(["fig10b"], folder, quick=True, overwrite=True)
    # The earlier reproduction and the user's file as they were; no staging or lock left.
    assert _state(folder) == before | {"thesis.tex": b"notes"}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]


def test_a_second_run_on_the_same_folder_is_refused_naming_the_first(tmp_path, capsys):
    import socket

    from gearpair.cli import main
    from gearpair.output import TargetInUse, _Lock

    # The first run's lock held here (as a run in progress holds it): the second is refused
    # before any work, one line naming the holder, and writes nothing.
    out = tmp_path / "rep"
    lock = _Lock(out, "--out")
    lock.acquire()
    try:
        with pytest.raises(TargetInUse, match=f"pid {os.getpid()} on host"):
            run(["fig10b"], out, quick=True)
        assert main(["reproduce", "fig10b", "--quick", "--out", str(out)]) == 2
    finally:
        lock.release()
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"pid {os.getpid()} on host {socket.gethostname()}" in err[0], err
    assert [p.name for p in tmp_path.iterdir()] == []  # the lock gone with its holder, nothing else written


def test_cli_lists_refuses_and_runs(tmp_path):
    cmd = [sys.executable, "-m", "gearpair", "reproduce"]
    listed = subprocess.run(cmd + ["--list"], capture_output=True, text=True, check=True).stdout.split("\n")
    assert [line.split()[0] for line in listed if line] == EVERY_PANEL
    for bad, message in ((["fig13", "--out", str(tmp_path / "a")], "figure must be a panel"),
                         (["fig10a"], "needs --out"),
                         (["fig10a", "--out", str(tmp_path / "no" / "such")], "existing folder")):
        r = subprocess.run(cmd + bad, capture_output=True, text=True)
        assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and message in r.stderr, r.stderr
    assert list(tmp_path.iterdir()) == []
    r = subprocess.run(cmd + ["fig10b", "--quick", "--out", str(tmp_path / "f")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "distinct claims: 1 supported" in r.stdout and (tmp_path / "f" / "fig10b.png").is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f"]  # no staging folder left behind


# A test never changes the machine: the browser is found, not installed (it is no Python
# package, so the README's set-up cannot install it either); the skip says what to install.
INSTALL_CHROMIUM = "apt-get install chromium (Debian; Ubuntu: snap install chromium) or put chromium on PATH"


def _chromium():
    """The chromium (or google-chrome) on PATH, or None."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        found = shutil.which(name)
        if found:
            return found
    return None


CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--hide-scrollbars", "--virtual-time-budget=10000"]


def test_index_html_in_headless_chromium_shows_every_image(subset, tmp_path):
    browser = _chromium()
    if browser is None:
        pytest.skip(f"no chromium on PATH for the page test: {INSTALL_CHROMIUM}")
    out, _ = subset
    page = (out / "index.html").as_uri()
    base = [browser, *CHROMIUM_FLAGS, f"--user-data-dir={tmp_path / 'profile'}"]
    dom = subprocess.run(base + ["--dump-dom", page], capture_output=True, text=True, timeout=120).stdout
    # The page's own script marks each image once the load event has fired.
    assert dom.count('data-loaded="1"') == len(SUBSET) and 'data-loaded="0"' not in dom
    assert 'data-images-missing="0"' in dom
    shot = tmp_path / "page.png"
    subprocess.run(base + [f"--screenshot={shot}", "--window-size=1280,2400", page], capture_output=True,
                   timeout=120)
    import matplotlib.image as mpimg

    pixels = mpimg.imread(shot)[..., :3]
    assert pixels.shape[0] >= 2000
    # Not blank: the page shows dark text and coloured plot lines on white, over much of its height.
    rows_with_ink = (pixels.min(axis=(1, 2)) < 0.5).mean()
    assert pixels.std() > 0.05 and rows_with_ink > 0.3, (pixels.std(), rows_with_ink)


@pytest.mark.skipif(os.environ.get("GEARPAIR_SLOW") != "1", reason="slow (about 1 min); set GEARPAIR_SLOW=1")
def test_all_panels_at_quick_resolution(tmp_path):
    report = run(["all"], tmp_path / "all", quick=True)
    assert not report.failed
    doc = _check_folder(tmp_path / "all", EVERY_PANEL)
    assert {c["key"]: c["verdict"] for c in doc["claims"]} == EXPECTED
    assert np.isfinite(doc["seconds"])


@pytest.mark.skipif(os.environ.get("GEARPAIR_SLOW") != "1", reason="slow (about 1 min); set GEARPAIR_SLOW=1")
def test_quick_and_full_resolution_give_the_same_verdict_for_every_claim():
    # Without drawing: the claims alone, at the two resolutions (together about 1 min, warm caches).
    quick, full = (verdicts(["all"], quick=q) for q in (True, False))
    assert {k: c["verdict"] for k, c in quick.items()} == {k: c["verdict"] for k, c in full.items()} == EXPECTED


def test_a_stop_keeps_the_finished_panels_and_says_where(tmp_path, monkeypatch):
    # Ctrl-C between panels (the stop is asked for before the second one): the folder is put in
    # place with the first panel, checks.json marks the other not run, and the message says so.
    import gearpair.reproduce.report as report
    from gearpair.stopping import Interrupted

    calls = []

    def check():
        calls.append(1)
        if len(calls) == 2:
            raise Interrupted(2)

    monkeypatch.setattr(report, "check", check)
    out = tmp_path / "stopped"
    with pytest.raises(Interrupted, match="the 1 panels finished are in") as stop:
        run(["fig10a", "fig10b"], out, quick=True)
    assert stop.value.signum == 2
    doc = json.loads((out / "checks.json").read_text())
    assert [(f["name"], f["status"]) for f in doc["figures"]] == [("fig10a", "done"),
                                                                   ("fig10b", "not run: interrupted")]
    assert doc["complete"] is False and (out / "fig10a.png").is_file() and not (out / "fig10b.png").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["stopped"]
