"""The scalar parameters a sweep, a map or a continuation may vary, by the paper's names: one list.

``omega``, ``zeta`` and ``f0`` are coefficients of eq. 2; ``eps``, ``mu``, ``f1`` and ``theta``
are parameters of the paper's eq. 4 (a model built from it). How each is set is the rule of
:func:`gearpair.system.with_parameter`. No numpy here: the command line reads these names at
start-up.
"""

MODEL_PARAMETERS = ("omega", "zeta", "f0")
PAPER_PARAMETERS = ("eps", "mu", "f1", "theta")
PARAMETERS = MODEL_PARAMETERS + PAPER_PARAMETERS

# How figures and messages write them.
SYMBOLS = {"omega": "Ω", "zeta": "ζ", "f0": "f0", "eps": "ε", "mu": "μ", "f1": "f1", "theta": "θ"}
