"""Post-contact trajectory optimisation (paper section IV): take the captured object's momentum away and
carry it to the goal with the least effort (direct collocation; the held orientation's convex SOCP by
Clarabel, the free orientation by IPOPT), or the paper's naive baseline.

    from capturecli.postcontact import optimise_postcontact
    result = optimise_postcontact(scenario, method="optimal")   # a PostcontactTrajectory

Re-optimisation from new initial states (receding horizon): capturecli.postcontact.resolver.
"""

from capturecli.postcontact.stage import (
    PostcontactInfeasible,
    optimise_postcontact,
    report_path,
    run_optimise_postcontact,
)

__all__ = ["PostcontactInfeasible", "optimise_postcontact", "report_path", "run_optimise_postcontact"]
