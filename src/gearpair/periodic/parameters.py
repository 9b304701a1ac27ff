"""Scalar parameters a branch can be continued in, by the paper's names.

The paper-form parameters vary one at a time with the others of eq. 4 held: varying eps
keeps mu and f1, so zeta = eps·mu and the forcing amplitude eps·f1 change with it (the
paper's Fig. 6 instead holds zeta and eps·f1; for that, build the models with
GearPair.paper(eps, ..., zeta=..., f1=F/eps) at each eps).
"""

from __future__ import annotations

from ..model import GearPair

# Fields of GearPair itself, and parameters of the paper's eq. 4 form (need model.paper).
MODEL_PARAMETERS = ("omega", "zeta", "f0")
PAPER_PARAMETERS = ("eps", "mu", "f1", "theta")
PARAMETERS = MODEL_PARAMETERS + PAPER_PARAMETERS


def check_parameter(model: GearPair, name: str) -> str:
    """Refuse a parameter that this model cannot vary, naming the choices."""
    if name not in PARAMETERS:
        raise ValueError(f"parameter must be one of {', '.join(PARAMETERS)}, got {name!r}")
    if name in PAPER_PARAMETERS and not model.paper:
        raise ValueError(f"parameter {name!r} needs a model in the paper's eq. 4 form "
                         f"(built with GearPair.paper or a paper preset); vary one of "
                         f"{', '.join(MODEL_PARAMETERS)} instead")
    paper = model.paper or {}
    if name in ("mu", "eps") and paper.get("eps") == 0.0:
        raise ValueError(f"parameter {name!r} cannot be varied at eps = 0 (zeta = eps·mu is then fixed); "
                         "vary zeta instead")
    if (name == "eps" and paper.get("eps_n") is not None) or (name == "f1" and paper.get("f_n") is not None):
        raise ValueError(f"parameter {name!r} cannot be varied in a Fig. 12 form with several harmonics; "
                         "vary omega, zeta, f0 or theta")
    return name


def parameter_value(model: GearPair, name: str) -> float:
    """Current value of parameter ``name``."""
    if name in MODEL_PARAMETERS:
        return float(getattr(model, name))
    paper = model.paper
    if name == "mu" and paper.get("mu") is None:
        return model.zeta / paper["eps"]
    return float(paper[name])


def with_parameter(model: GearPair, name: str, value: float) -> GearPair:
    """The model with parameter ``name`` set to ``value`` (the others unchanged)."""
    if name == "omega":
        return model.replace(omega=value)
    if name in MODEL_PARAMETERS:
        changed = model.replace(**{name: value})
        if model.paper and name == "f0":
            # f0 enters eq. 4 alone: keep the paper record in step with it.
            return GearPair.paper(**_paper_kwargs(model, f0=value))
        return changed
    return GearPair.paper(**_paper_kwargs(model, **{name: value}))


def _paper_kwargs(model: GearPair, **changes) -> dict:
    p = dict(model.paper)
    kwargs = {k: p[k] for k in ("eps", "f0", "f1", "theta") if p.get(k) is not None}
    kwargs["omega"] = model.omega
    if "mu" in changes:
        kwargs["mu"] = changes.pop("mu")
    elif "eps" in changes:
        kwargs["mu"] = parameter_value(model, "mu")
    else:
        kwargs["zeta"] = model.zeta
    for key in ("eps_n", "f_n"):
        if p.get(key) is not None:
            kwargs[key] = p[key]
    kwargs.update(changes)
    return kwargs
