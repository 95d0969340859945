"""Clarabel, as this stage calls it: one place for its settings and the retries."""

from __future__ import annotations

from typing import NamedTuple

import clarabel
import numpy as np
import scipy.sparse as sp


class Attempt(NamedTuple):
    max_step_fraction: float
    iterative_refinement: bool


# Without iterative refinement each solve takes ~40 % less time with the same iterations and answers on
# every shipped case (measured; termination is judged on the true residuals either way); when an attempt
# ends in a numerical error, refinement, then a shorter step, is tried.
ATTEMPTS = (Attempt(0.99, False), Attempt(0.99, True), Attempt(0.9, True))
RETRY = ("NumericalError", "InsufficientProgress")


def clarabel_settings(attempt: Attempt = ATTEMPTS[0]) -> clarabel.DefaultSettings:
    """Clarabel's defaults with a stronger static regularisation: with the default (1e-8) the infeasible
    gravity-free cases ended in NumericalError instead of a certificate (measured here)."""
    st = clarabel.DefaultSettings()
    st.verbose = False
    st.max_iter = 400
    st.static_regularization_constant = 1e-7
    st.max_step_fraction = attempt.max_step_fraction
    st.iterative_refinement_enable = attempt.iterative_refinement
    return st


def solve_clarabel(P: sp.spmatrix, q: np.ndarray, A: sp.spmatrix, b: np.ndarray,
                   cones: list[object]) -> clarabel.DefaultSolution:
    """min 1/2 x'Px + q'x s.t. A x + s = b, s in cones (P upper triangular), retried on a numerical error."""
    P, A = sp.triu(P, format="csc"), sp.csc_matrix(A)
    for attempt in ATTEMPTS:
        sol = clarabel.DefaultSolver(P, q, A, b, cones, clarabel_settings(attempt)).solve()
        if str(sol.status) not in RETRY:
            break
    return sol
