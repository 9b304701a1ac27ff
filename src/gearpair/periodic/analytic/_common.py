"""Parameters, warnings and result types shared by the approximate methods.

The paper's methods (sects. 3-5) are written for eq. 4,

    u'' + 2 eps mu u' + (1 + 2 eps cos Omega t) g(u) = f0 + eps f1 cos(Omega t + theta),

so every method starts by reading (eps, mu, f0, f1, theta, Omega) off its input, which may be
a `GearPair` (with or without its eq. 4 record) or a plain mapping of those names.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ... import _validate
from ...model import GearPair
from ...results import MotionType

__all__ = ["AnalyticWarning", "PaperParams", "AnalyticSteadyState", "paper_params"]


class AnalyticWarning(UserWarning):
    """The input lies outside the assumptions of the approximate method (eps not small, extra
    harmonics the method ignores, a frequency far from the resonance Omega = 1 + eps sigma)."""


# Beyond these the perturbation methods are asked to do what they were not built for; the
# numbers come from the accuracy study in docs/analytic.md (type I amplitude error ~ eps^2,
# a few per cent at eps = 0.2; types II/III u_max error grows past 2 % near eps = 0.1).
EPS_WARN = 0.1
SIGMA_WARN = 25.0


@dataclass(frozen=True)
class PaperParams:
    """The eq. 4 parameters, plus the damping ratio and the forcing amplitude f1_hat = eps f1.

    ``extra`` lists what the method drops from the input model (higher harmonics, a sine
    stiffness part), for the warning and the result message.
    """

    eps: float
    zeta: float
    f0: float
    f1_hat: float
    theta: float
    omega: float
    extra: tuple = ()

    @property
    def mu(self) -> float:
        return self.zeta / self.eps if self.eps > 0 else math.inf

    @property
    def f1(self) -> float:
        return self.f1_hat / self.eps if self.eps > 0 else math.inf

    @property
    def sigma(self) -> float:
        """Detuning of eq. 3, Omega = 1 + eps sigma."""
        return (self.omega - 1.0) / self.eps if self.eps > 0 else math.inf

    def with_omega(self, omega: float) -> PaperParams:
        return PaperParams(self.eps, self.zeta, self.f0, self.f1_hat, self.theta,
                           _validate.positive("omega", omega), self.extra)

    def model(self) -> GearPair:
        """The eq. 4 model (first harmonics only) these parameters describe."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        return GearPair(zeta=self.zeta, omega=self.omega, f0=self.f0,
                        stiffness_cos=(2.0 * self.eps,) if self.eps else (),
                        forcing_cos=(self.f1_hat * c,), forcing_sin=(-self.f1_hat * s,) if s else ())


def paper_params(source, omega: float | None = None) -> PaperParams:
    """Read the eq. 4 parameters from a `GearPair` or a mapping.

    Parameters
    ----------
    source : GearPair or mapping
        A model (its ``paper`` record is used when present, otherwise eps = p1 / 2,
        f1_hat cos(theta) = a1, -f1_hat sin(theta) = b1 are read off the harmonics), or a
        mapping with ``eps``, ``f0``, ``f1``, ``omega``, one of ``mu``/``zeta`` and optionally
        ``theta``.
    omega : float, optional
        Overrides the frequency.

    Raises
    ------
    ValueError
        Naming the parameter, the rule and the value, for anything that is not a model of
        eq. 4 form (negative eps, zeta or omega, non-finite numbers, missing names).
    """
    extra = []
    if isinstance(source, GearPair):
        m = source
        p = list(m.stiffness_cos)
        q = list(m.stiffness_sin)
        a = list(m.forcing_cos)
        b = list(m.forcing_sin)
        eps = p[0] / 2.0 if p else 0.0
        if eps < 0:
            raise ValueError(f"stiffness_cos[0] must be >= 0 (eps = stiffness_cos[0]/2 of eq. 4), got {p[0]!r}")
        if any(q):
            extra.append("the sine part of the mesh stiffness (stiffness_sin)")
        if any(p[1:]):
            extra.append(f"stiffness harmonics n >= 2 ({p[1:]})")
        if any(a[1:]) or any(b[1:]):
            extra.append("forcing harmonics n >= 2")
        a1 = a[0] if a else 0.0
        b1 = b[0] if b else 0.0
        f1_hat = math.hypot(a1, b1)
        theta = math.atan2(-b1, a1) if f1_hat > 0 else 0.0
        if m.paper is not None and "theta" in m.paper and f1_hat > 0:
            theta = float(m.paper["theta"])  # same angle, without the atan2 branch cut
        pp = PaperParams(eps, m.zeta, m.f0, f1_hat, theta, m.omega if omega is None else omega, tuple(extra))
    elif isinstance(source, Mapping):
        d = dict(source)
        unknown = set(d) - {"eps", "mu", "zeta", "f0", "f1", "f1_hat", "theta", "omega"}
        if unknown:
            raise ValueError(f"unknown parameter(s) {sorted(unknown)}: expected eps, mu or zeta, f0, f1, theta, omega")
        for key in ("eps", "f0", "omega"):
            if key not in d and not (key == "omega" and omega is not None):
                raise ValueError(f"{key} must be given (paper eq. 4 parameters), got {sorted(d)}")
        eps = _validate.nonnegative("eps", d["eps"])
        if ("mu" in d) == ("zeta" in d):
            raise ValueError(f"exactly one of mu and zeta must be given (zeta = eps*mu), got {sorted(d)}")
        zeta = (_validate.nonnegative("mu", d["mu"]) * eps if "mu" in d
                else _validate.nonnegative("zeta", d["zeta"]))
        if ("f1" in d) == ("f1_hat" in d):
            raise ValueError(f"exactly one of f1 and f1_hat (= eps*f1) must be given, got {sorted(d)}")
        f1_hat = _validate.real("f1", d["f1"]) * eps if "f1" in d else _validate.real("f1_hat", d["f1_hat"])
        pp = PaperParams(eps, zeta, _validate.real("f0", d["f0"]), f1_hat, _validate.real("theta", d.get("theta", 0.0)),
                         d.get("omega") if omega is None else omega)
    else:
        raise ValueError(f"model must be a GearPair or a mapping of eq. 4 parameters, got {type(source).__name__}")
    om = _validate.positive("omega", pp.omega)
    _validate.nonnegative("zeta", pp.zeta)
    _validate.real("f0", pp.f0)
    return PaperParams(pp.eps, pp.zeta, pp.f0, pp.f1_hat, pp.theta, om, pp.extra)


def warn_assumptions(pp: PaperParams, method: str, *, perturbation: bool = True, stacklevel: int = 3) -> list:
    """Warn (AnalyticWarning) about inputs outside the method's assumptions; return the notes."""
    notes = []
    if pp.extra:
        notes.append(f"method {method!r} keeps only the eq. 4 terms and ignores " + "; ".join(pp.extra))
    if perturbation:
        if pp.eps == 0.0:
            notes.append(f"eps = 0: method {method!r} needs a stiffness variation eps > 0 "
                         "(use method 'pwl', exact for eps = 0)")
        elif pp.eps > EPS_WARN:
            notes.append(f"eps = {pp.eps:g} > {EPS_WARN:g}: the O(eps^2) perturbation solution is outside "
                         "its assumption of small eps (see docs/analytic.md for the measured error)")
        if pp.eps > 0 and abs(pp.sigma) > SIGMA_WARN:
            notes.append(f"Omega = {pp.omega:g} is far from the resonance Omega = 1 + eps sigma of eq. 3 "
                         f"(sigma = {pp.sigma:.3g}); the multiple-scales ordering does not hold there")
    for n in notes:
        warnings.warn(n, AnalyticWarning, stacklevel=stacklevel)
    return notes


@dataclass(frozen=True)
class AnalyticSteadyState:
    """One steady periodic motion found by an approximate (or closed-form) method.

    Attributes
    ----------
    method : str
        "analytic", "linear", "lti", "duffing" or "pwl".
    omega : float
    type : MotionType or None
        Motion type the solution was sought as; None for models without backlash.
    valid : bool
        The solution exists as a motion of that type: e.g. a type I slow-flow fixed point whose
        u(t) dips below 1 is not a type I motion (``valid = False``, see ``message``).
    stable : bool
    u_max, u_min, amplitude : float
        Over the period, from the method's own u(t); amplitude = (u_max - u_min) / 2.
    period : int
        n (forcing periods).
    a, gamma : float
        Slow-flow amplitude and phase (multiple-scales methods; NaN otherwise).
    eigenvalues : ndarray
        Slow-flow Jacobian eigenvalues (multiple scales, linearization); empty otherwise.
    multipliers : ndarray
        Floquet-multiplier-like eigenvalues (of Q = Q_N ... Q_1 or of the monodromy matrix);
        empty when the method gives slow-flow eigenvalues instead.
    phase : float
        phi: Omega t at the start of the first segment (contact onset at u = 1), in [0, 2 pi).
    crossing_times : ndarray
        Times in [0, nT) at which u crosses +-1, measured from t = 0 (the time origin of w, f).
    durations : ndarray
        Segment durations t_1c, t_2c, ... (types II, III).
    residual : float
        Max residual of the equations the state solves (eqs. 6-7, eq. 27, or the matching
        conditions 15-20 and their type III analogue).
    state0 : ndarray
        (u, u') at t = 0 (mod nT) from the method's u(t).
    message : str
    details : dict
        Method-specific extras (e.g. the polynomial roots before filtering).
    """

    method: str
    omega: float
    type: MotionType | None
    valid: bool
    stable: bool
    u_max: float
    u_min: float
    amplitude: float
    period: int = 1
    a: float = math.nan
    gamma: float = math.nan
    eigenvalues: np.ndarray = field(default_factory=lambda: np.zeros(0, complex))
    multipliers: np.ndarray = field(default_factory=lambda: np.zeros(0, complex))
    phase: float = math.nan
    crossing_times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    durations: np.ndarray = field(default_factory=lambda: np.zeros(0))
    residual: float = math.nan
    state0: np.ndarray = field(default_factory=lambda: np.full(2, np.nan))
    message: str = ""
    details: dict = field(default_factory=dict)
    u_of_t: object = field(default=None, repr=False, compare=False)

    def u(self, t):
        """u(t) of the method (eq. 8, the segment solutions, ...), vectorized over t."""
        if self.u_of_t is None:
            raise ValueError("this steady state carries no time history")
        return self.u_of_t(np.asarray(t, dtype=float))
