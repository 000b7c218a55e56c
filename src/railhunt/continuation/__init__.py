"""Generic numerical continuation: Newton, pseudo-arclength, special points, branch sets.

Pure numpy/scipy, independent of the vehicle model. The problem (``Problem``:
G, dG/du, dG/dlam, stability matrix, domain) is separate from the algorithm
(``follow``: predictor, corrector, step control), from special-point detection
(``detect``) and from the returned ``Branch``. Used for the steady states of the
modulation equations, Kim & Seok (2010) Eqs. (39a)-(39c), with stability by
Lyapunov's indirect method (Appendix B, Eq. (B.4)). See docs/continuation.md.
"""

from .analysis import (
    MARGINAL_POINT_TYPES,
    branches_table,
    coexisting_counts,
    hopf_criticality,
    max_coexisting,
    special_points_table,
)
from .branch import POINT_TYPES, Branch, SpecialPoint
from .follow import FollowSettings, follow
from .multi import (
    BranchList,
    Seed,
    distance_to_branch,
    find_branches,
    follow_both,
    merge_halves,
    on_branch,
    seed_grid,
    seed_loop,
)
from .newton import newton
from .problem import ContinuationError, Problem, wrap_angle

__all__ = [
    "Problem", "newton", "follow", "find_branches", "Branch", "SpecialPoint", "ContinuationError",
    "coexisting_counts", "branches_table", "hopf_criticality", "max_coexisting", "special_points_table",
    "BranchList", "distance_to_branch", "on_branch", "follow_both", "merge_halves", "seed_grid", "wrap_angle",
    "POINT_TYPES", "MARGINAL_POINT_TYPES", "Seed", "seed_loop", "FollowSettings",
]
