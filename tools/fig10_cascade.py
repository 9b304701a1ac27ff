"""The period-doubling cascades of the paper's Fig. 10 case, by exact continuation.

Two period-1 type III motions coexist at Ω = 0.226 (ε = 0.03, μ = 0.1, f0 = 0, f1 = 2.5);
each doubles its period in a cascade as Ω decreases. Prints, for each, the Ω of every
period doubling and the stability of each branch at the paper's sample values; then the two
crises `gearpair reproduce` judges Figs. 10 and 11 by (`Context.crisis`, `Context.second_crisis`).

Run:  python tools/fig10_cascade.py
"""

import numpy as np

from gearpair import preset, simulate
from gearpair.periodic.response import period_doubling_cascade, response_diagram

PAPER = {0.226: "n = 1", 0.22195: "n = 2", 0.2215: "n = 4", 0.221314: "crisis, intermittent chaos"}


def main():
    model = preset("fig10", omega=0.2262)
    rest = simulate(preset("fig10", omega=0.226), 0.0, 0.0, transient=2500, periods=1, samples_per_period=0)
    diagram = response_diagram(model, 0.2262, 0.2255, sweep_points=3, ds_max=2e-4, max_period=1, transient=1500)
    starts = [b for b in diagram.branches if b.period == 1]
    print(f"period-1 motions at Ω = 0.2262: {len(starts)}; the attractor reached from rest at Ω = 0.226 "
          f"ends at (u, u') = ({rest.y_end[0]:.4f}, {rest.y_end[1]:.4f})")
    from gearpair.periodic.shooting import find_orbit

    for i, b in enumerate(starts):
        k = int(np.argmax(b.values))
        orbit = find_orbit(model, *b.states[k])
        chain = period_doubling_cascade(orbit, "omega", (0.2212, 0.2263), levels=2)
        print(f"\ncascade {'AB'[i]} from (u, u') = ({orbit.u0:.4f}, {orbit.v0:.4f}) at Ω = 0.2262:")
        for br in chain:
            pds = sorted((s.value for s in br.special_points if s.kind == "period_doubling"), reverse=True)
            print(f"  period {br.period}: first period doubling at Ω = {pds[0]:.6f}" if pds else
                  f"  period {br.period}: no period doubling in range")
        for omega, said in PAPER.items():
            stable = [br.period for br in chain for j in range(len(br) - 1)
                      if (br.values[j] - omega) * (br.values[j + 1] - omega) <= 0 and br.stable[j]]
            print(f"  Ω = {omega}: stable period(s) {sorted(set(stable)) or 'none'}   (paper: {said})")

    from gearpair.reproduce import QUICK, Context

    ctx = Context(QUICK)
    crisis, second = ctx.crisis(), ctx.second_crisis()
    print(f"\ncrisis of the n = 4 cascade (its band followed in steps down to 1e-8): Ω = {crisis['omega']:.8f} "
          f"({100 * (crisis['omega'] - 0.221314) / 0.221314:+.3f} % from the paper's 0.221314)")
    print(f"end of the chaotic attractor (lifetimes from 5 states on it): between Ω = {second['bracket'][0]} and "
          f"{second['bracket'][1]}" if second["bracket"] else "end of the chaotic attractor: not in the grid")


if __name__ == "__main__":
    main()
