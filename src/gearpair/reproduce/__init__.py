"""The paper's figures reproduced: every panel of Figs. 4-12 computed the ways the paper did
(its semi-analytical method, direct integration) and exactly (continuation), drawn as the paper
draws them, with each claim of its sect. 6 decided by a rule on the numbers.

    from gearpair.reproduce import run
    report = run(["fig5a", "fig10"], "figures", quick=True)

Layout: `compute` (what the figures are computed from, cached per run), `claims` (the rules),
`panels` (each panel: figure, data, claims), `route` (Figs. 10 and 11: the route to chaos, judged at
the paper's Ω and at the model's), `report` (the folder, checks.json, index.html; `verdicts`: the
claims alone, without drawing).
"""

from .compute import FULL, QUICK, Context, Settings
from .panels import GROUPS, PANELS
from .report import Report, run, select, verdicts

__all__ = ["run", "select", "verdicts", "Report", "PANELS", "GROUPS", "Settings", "QUICK", "FULL", "Context"]
