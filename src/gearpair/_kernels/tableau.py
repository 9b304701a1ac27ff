"""The Dormand–Prince 8(5,3) tableau (Hairer, Nørsett & Wanner, Solving ODEs I, sect. II.10).

The coefficients are numbers, not code: they are read from scipy, which ships the
published DOP853 values, so the compiled step here and scipy's reference step agree to
the last digit on the same problem. The arrays become compile-time constants of the
kernels that use them.
"""

import importlib.util
import os

import numpy as np


def _load_published():
    # The coefficient file imports only numpy; loading it by path skips the import of
    # scipy.integrate as a whole (0.7 s), which the kernels never use.
    scipy_dir = importlib.util.find_spec("scipy").submodule_search_locations[0]
    path = os.path.join(scipy_dir, "integrate", "_ivp", "dop853_coefficients.py")
    spec = importlib.util.spec_from_file_location("_dop853_coefficients", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


_published = _load_published()

N_STAGES = _published.N_STAGES  # 12 stages for the 8th-order step
N_STAGES_DENSE = _published.N_STAGES_EXTENDED  # 16: three extra stages for dense output
ORDER_DENSE = _published.INTERPOLATOR_POWER  # 7 coefficients in the continuous extension

A = np.ascontiguousarray(_published.A, dtype=np.float64)  # rows 0..11 stages, 12 = B, 13..15 dense
C = np.ascontiguousarray(_published.C, dtype=np.float64)
B = np.ascontiguousarray(_published.B, dtype=np.float64)
E3 = np.ascontiguousarray(_published.E3, dtype=np.float64)
E5 = np.ascontiguousarray(_published.E5, dtype=np.float64)
D = np.ascontiguousarray(_published.D, dtype=np.float64)

# Step-size control of Hairer's DOP853: err ~ h^8, so the exponent is -1/8.
SAFETY = 0.9
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0
ERROR_EXPONENT = -1.0 / 8.0
