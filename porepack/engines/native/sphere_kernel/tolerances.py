"""The tolerances of the sphere kernel: when a force pushes, a contact counts, normals are
degenerate.
"""

from __future__ import annotations

__all__ = [
    "ADM_TOL",
    "ANGLE_TOL",
    "DEGENERATE",
    "DEGENERATE_TRIPLE",
    "D_TOL",
    "GRAZE_TOL",
    "HEIGHT_TOL",
    "MU_MAX",
    "MU_TOL",
    "RELAX_MU",
    "TIE_TOL",
    "TOUCH_TOL",
    "_EPS",
]


#: A support force (per unit weight) at or below this does not push.
MU_TOL = 1e-12
#: A descent direction shorter than this (gravity has length 1) is no motion: a balance.
D_TOL = 1e-10
#: Normals of a support pair (``1 - cos^2``) or triple (the determinant) at or below this
#: are degenerate: two exactly opposite or parallel, three in one plane, as on lattices,
#: where rounding of the normals (about 1e-15 at large coordinates) would otherwise make
#: up forces. The projection then takes the subsets that do not need them.
DEGENERATE = 1e-9
#: The same for three normals (their determinant): three supports with normals within
#: about 1e-6 of one plane would need forces of 1e6 weights to hold a sphere, which only
#: rounding on a lattice produces (normals exactly in one horizontal plane, off by 1e-7).
DEGENERATE_TRIPLE = 1e-6
#: Support forces above ``MU_MAX`` weights come only from near-degenerate normals: a
#: sphere squeezed between two spheres at their equators (exactly horizontal contacts on
#: a lattice, tilted by rounding) is not held by them.
MU_MAX = 1e4
#: Where no active set passes `MU_TOL` and `ADM_TOL` (degenerate normals), forces of three
#: supports down to ``-RELAX_MU`` balancing gravity still make a rest.
RELAX_MU = 1e-6
#: A direction moves into a contact when its normal component is below ``-ADM_TOL``.
ADM_TOL = 1e-12
#: Tolerance in radians for a contact right where an arc starts.
ANGLE_TOL = 1e-10
#: Relative height tolerance for a contact at the current height of a falling sphere.
HEIGHT_TOL = 1e-10
#: A contact whose overlap, were it passed, would stay below ``GRAZE_TOL`` of the smaller
#: radius holds nothing (the path only grazes it) and is passed.
GRAZE_TOL = 1e-12
#: Spheres entered within ``TIE_TOL`` (arc key, about radians) of the first entry along
#: an arc, or met within ``TIE_TOL`` of the radius below the highest contact of a fall,
#: are touched at the same event: the projection must see them all (on lattices the
#: motion after a contact can be tangent to a second sphere touched at the same point
#: and curve into it).
TIE_TOL = 1e-9
#: A sphere within ``TOUCH_TOL`` of ``r + r_k`` of sphere ``k`` still touches it.
TOUCH_TOL = 1e-10
_EPS = 2.220446049250313e-16
