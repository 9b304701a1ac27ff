"""Print the claims of a reproduction (checks.json) as the Markdown table of docs/reproduce.md.

    gearpair reproduce all --out figures && python tools/reproduce_table.py figures/checks.json

One row per distinct claim (a claim several panels show is one row, listing them); for a claim
supported at a shifted value, the paper's and the model's value and the relative shift. Given a
second checks.json (the other resolution), a last line says whether the two agree claim by claim.
"""

import json
import sys


def cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def shift_text(c: dict) -> str:
    s = c.get("shift")
    if not s or s.get("model") is None or c["verdict"] != "supported at a shifted value":
        return ""
    return (f" (the paper's {s['parameter']} = {s['paper']:.7g}, the model's {s['model']:.7g}: "
            f"{100 * s['relative_shift']:+.3f} %)")


def main(path: str, other: str | None = None) -> None:
    doc = json.load(open(path))
    s = doc["settings"]
    counts = ", ".join(f"{n} {v}" for v, n in doc["verdicts"].items())
    print(f"gearpair {doc['version']}, {'quick' if s['quick'] else 'full'} resolution, {doc['seconds']:.0f} s; "
          f"complete: {doc['complete']}; {len(doc['claims'])} distinct claims: {counts}\n")
    print("| panels | the paper says | verdict | measured |")
    print("|---|---|---|---|")
    for f in doc["figures"]:
        if f["status"] != "done":
            print(f"| {f['name']} | | **{f['status']}** | {cell(f.get('error', ''))} |")
    for c in doc["claims"]:
        print(f"| {', '.join(c['panels'])} | {cell(c['claim'])} | **{c['verdict']}**{cell(shift_text(c))} | "
              f"{cell(c['measured'])} |")
    if other:
        theirs = {c["key"]: c["verdict"] for c in json.load(open(other))["claims"]}
        mine = {c["key"]: c["verdict"] for c in doc["claims"]}
        differ = sorted(k for k in mine.keys() | theirs.keys() if mine.get(k) != theirs.get(k))
        print(f"\nAgainst {other}: " + ("the same verdict for every claim." if not differ else
                                       "verdicts differ for " + ", ".join(differ) + "."))


if __name__ == "__main__":
    main(*sys.argv[1:3])
