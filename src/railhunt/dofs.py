"""The one table of the vehicle's 31 degrees of freedom and 62 states.

Bodies: carbody ``c``, bogie frames ``t1`` (front) and ``t2`` (rear), wheelsets
``w11, w12`` (front bogie, leading and trailing) and ``w21, w22`` (rear bogie).
Carbody and bogies have lateral ``y``, vertical ``z``, yaw ``psi``, roll ``phi``
and pitch ``gamma``; wheelsets have no pitch (Kim & Seok 2010, Sec. 2).

The state vector is ``x = [q, dq/dt]`` with ``q`` ordered body by body, in the
coordinate order above. Axes: x forward, y to the left, z up; rotations are
right-handed about those axes (``phi`` about x, ``gamma`` about y, ``psi`` about z).
"""

from __future__ import annotations

import numpy as np

#: a wheelset's coordinates, also the order of its local states and forces (lateral, vertical, yaw, roll)
WHEELSET_COORDS: tuple[str, ...] = ("y", "z", "psi", "phi")
BODY_COORDS: dict[str, tuple[str, ...]] = {
    "c": ("y", "z", "psi", "phi", "gamma"),
    "t1": ("y", "z", "psi", "phi", "gamma"),
    "t2": ("y", "z", "psi", "phi", "gamma"),
    "w11": WHEELSET_COORDS,
    "w12": WHEELSET_COORDS,
    "w21": WHEELSET_COORDS,
    "w22": WHEELSET_COORDS,
}
BODIES: tuple[str, ...] = tuple(BODY_COORDS)
BOGIES: tuple[str, ...] = ("t1", "t2")
WHEELSETS: tuple[str, ...] = ("w11", "w12", "w21", "w22")
#: bogie of each wheelset
WHEELSET_BOGIE: dict[str, str] = {"w11": "t1", "w12": "t1", "w21": "t2", "w22": "t2"}

#: generalised-coordinate names, e.g. ``"y_w11"``, in state order
Q_NAMES: tuple[str, ...] = tuple(f"{c}_{b}" for b in BODIES for c in BODY_COORDS[b])
N_DOF: int = len(Q_NAMES)  # 31
N_STATES: int = 2 * N_DOF  # 62
#: state names: coordinates, then their rates ``"d_y_w11"``
STATE_NAMES: tuple[str, ...] = Q_NAMES + tuple("d_" + n for n in Q_NAMES)

_Q_INDEX = {n: i for i, n in enumerate(Q_NAMES)}

#: coordinates that change sign under the left-right mirror y -> -y
LATERAL_COORDS = frozenset({"y", "psi", "phi"})
VERTICAL_COORDS = frozenset({"z", "gamma"})


def q_index(name: str) -> int:
    """Index of a coordinate such as ``"y_w11"`` in ``q`` (and in ``x``)."""
    try:
        return _Q_INDEX[name]
    except KeyError:
        raise KeyError(f"unknown coordinate {name!r}; known: {', '.join(Q_NAMES)}") from None


#: the mass or moment of inertia of each coordinate kind; ``{}`` is the body's tag (c, t or w)
_INERTIA = {"y": "m_{}", "z": "m_{}", "psi": "I_{}z", "phi": "I_{}x", "gamma": "I_{}y"}


def inertia_name(name: str) -> str:
    """The parameter that divides the forces of coordinate ``name`` in its equation of motion (Eqs. 1a-1e,
    2a-2d): ``"y_w11"`` -> ``"m_w"``, ``"psi_t1"`` -> ``"I_tz"``."""
    coord, body = name.split("_", 1)
    return _INERTIA[coord].format(body[0])


def v_index(name: str) -> int:
    """Index of the rate of coordinate ``name`` in the state vector ``x``."""
    return N_DOF + q_index(name)


def coord_of(name: str) -> str:
    """Coordinate kind (``"y"``, ``"psi"``, ...) of a coordinate name."""
    return name.split("_", 1)[0] if not name.startswith("d_") else name[2:].split("_", 1)[0]


#: the paper's "lateral displacement": leading wheelset of the front bogie
Y_W11 = q_index("y_w11")
DY_W11 = v_index("y_w11")


def lateral_mask() -> np.ndarray:
    """Boolean mask over the 62 states: True for y, psi, phi and their rates."""
    m = np.array([coord_of(n) in LATERAL_COORDS for n in Q_NAMES])
    return np.concatenate([m, m])


def mirror_matrix() -> np.ndarray:
    """Diagonal 62x62 matrix of the left-right mirror (y, psi, phi -> minus)."""
    return np.diag(np.where(lateral_mask(), -1.0, 1.0))


def front_rear_permutation() -> np.ndarray:
    """62x62 matrix of the front-rear reflection x -> -x of the vehicle.

    Swaps ``t1 <-> t2``, ``w11 <-> w22``, ``w12 <-> w21`` and flips the sign of
    yaw and pitch (a reflection in the y-z plane reverses rotations about z and
    y). The carbody maps to itself with the same sign changes.
    """
    swap = {"c": "c", "t1": "t2", "t2": "t1", "w11": "w22", "w22": "w11", "w12": "w21", "w21": "w12"}
    P = np.zeros((N_DOF, N_DOF))
    for i, n in enumerate(Q_NAMES):
        coord, body = n.split("_", 1)
        sign = -1.0 if coord in ("psi", "gamma") else 1.0
        P[q_index(f"{coord}_{swap[body]}"), i] = sign
    Z = np.zeros_like(P)
    return np.block([[P, Z], [Z, P]])
