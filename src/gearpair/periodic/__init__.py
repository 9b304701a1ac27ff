"""Exact periodic motions: shooting with Floquet stability, continuation, response diagrams.

"Exact" means to integration tolerance: the orbits are fixed points of the stroboscopic map
of eq. 2 computed by the exact-switching integrator, with the monodromy matrix from the
variational equations along the same piecewise trajectory. The paper's approximate
(perturbation) method is in :mod:`gearpair.periodic.analytic`.
"""
