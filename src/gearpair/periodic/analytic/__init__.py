"""The paper's semi-analytical method (Theodossiades & Natsiavas 2000, sects. 3-5) and the
simpler gear-pair models, as response diagrams that overlay the exact continuation.

Methods (``response(model, method, omega_start, omega_stop)``):

========== ===============================================================================
analytic   the paper's method: type I by multiple scales (eqs. 6-9), types II/III by the
           O(eps^2) contact series + exact free flight + matching conditions (eqs. 10-25)
linear     sect. 5.1 without backlash: w = 1 + 2 eps cos(Omega t) by multiple scales, or
           the exact LTI solution when eps = 0
duffing    sect. 5.2, eq. 26, with its cubic spring coefficient ``alpha`` (required)
pwl        sect. 5.3, eq. 28 (w = 1 with backlash): exact types I-IV from closed-form
           segments and matching conditions
========== ===============================================================================

Per-frequency solvers: `type1_steady_states`, `type2_steady_states`, `type3_steady_states`,
`type4_steady_states`, `pwl_steady_states`, `linear_steady_states`, `lti_steady_state`,
`duffing_steady_states`, and `all_impact_steady_states` (adds the unstable impact motions by
continuation); each returns `AnalyticSteadyState` objects (all roots, with stability).
Accuracy and the paper's claims checked: docs/analytic.md.
"""

from ._common import AnalyticSteadyState, AnalyticWarning, PaperParams, paper_params
from .duffing import duffing_steady_states
from .impacts import impact_steady_states, type4_steady_states
from .multiple_scales import linear_steady_states, lti_steady_state, slow_flow, type1_steady_states
from .response import (METHODS, all_impact_steady_states, continue_impact, pwl_steady_states, response,
                       type2_steady_states, type3_steady_states)

__all__ = ["AnalyticWarning", "PaperParams", "AnalyticSteadyState", "paper_params", "response", "METHODS",
           "type1_steady_states", "type2_steady_states", "type3_steady_states", "type4_steady_states",
           "pwl_steady_states", "linear_steady_states", "lti_steady_state", "duffing_steady_states",
           "impact_steady_states", "all_impact_steady_states", "slow_flow", "continue_impact"]
