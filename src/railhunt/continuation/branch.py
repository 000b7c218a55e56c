"""The result of a continuation: a branch of solutions with stability and special points."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

POINT_TYPES = ("regular", "fold", "hopf", "branch_point", "end", "failed")
SPECIAL_KINDS = ("fold", "hopf", "branch_point", "end")


@dataclass
class SpecialPoint:
    """A labelled point of a branch.

    Attributes
    ----------
    kind : str
        ``"fold"`` (saddle-node: lam turns back), ``"hopf"`` (a complex pair of
        the stability matrix crosses the imaginary axis), ``"branch_point"`` (a
        real eigenvalue of dG/du through zero without a fold) or ``"end"``.
    index : int
        Row of the point in the branch arrays.
    lam : float
    u : ndarray (n,)
    info : dict
        Kind-specific facts: for folds ``turn`` ("max"/"min": lam is locally
        maximal/minimal), ``stable_before``/``stable_after`` (neighbouring points
        along the branch), ``located``; for Hopf points ``omega`` (|Im| of the
        crossing pair) and ``to_unstable``; for ends ``reason`` ("start",
        "lam_range", "valid", "limit", "max_steps", "newton_failed", "joined").
    """

    kind: str
    index: int
    lam: float
    u: np.ndarray
    info: dict = field(default_factory=dict)


@dataclass
class Branch:
    """A continued branch: one row per point, in arclength order.

    Attributes
    ----------
    lam : ndarray (N,)
    u : ndarray (N, n)
        Angles (``Problem.periodic``) are unwrapped (continuous along the branch).
    stable : ndarray (N,) bool
        All eigenvalues of the stability matrix have real part < -stab_tol
        (Lyapunov's indirect method, Appendix B). Marginal points (folds, Hopf
        points, branch points) are therefore not stable; failed rows are False.
    eigenvalues : ndarray (N, m) complex
        Eigenvalues of the stability matrix, sorted by decreasing real part
        (column 0 is the leading one); NaN on failed rows.
    monitor : ndarray (N,)
    point_type : ndarray (N,) of str
        One of ``POINT_TYPES``.
    special : list of SpecialPoint
    failed : list of dict
        Points where the corrector failed at ds_min: ``lam``, ``u`` (last
        iterate), ``residual``, ``history``, ``ds``, ``reason``. Each also appears
        as a row with point_type ``"failed"``; nothing is silently dropped.
    closed : bool
        The branch returned to its start (an isola or a loop on the angle
        cylinder): the last row connects to the first.
    tangent : ndarray (N, n+1)
        Oriented unit tangent (du/ds, dlam/ds) in scaled arclength s.
    names : tuple of str
    periodic : tuple of int
    info : dict
        ``stop`` (why each direction ended), ``kinks`` (steps accepted at ds_min
        with a large tangent turn), ``neutral_saddles``.
    """

    lam: np.ndarray
    u: np.ndarray
    stable: np.ndarray
    eigenvalues: np.ndarray
    monitor: np.ndarray
    point_type: np.ndarray
    special: list[SpecialPoint] = field(default_factory=list)
    failed: list[dict] = field(default_factory=list)
    closed: bool = False
    tangent: np.ndarray | None = None
    names: tuple[str, ...] = ()
    periodic: tuple[int, ...] = ()
    info: dict = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.lam)

    @property
    def ok(self) -> np.ndarray:
        """Rows that are solutions (point_type != "failed")."""
        return self.point_type != "failed"

    @property
    def leading_real(self) -> np.ndarray:
        """Real part of the leading eigenvalue of each row (NaN on failed rows)."""
        if self.eigenvalues.shape[1] == 0:
            return np.full(len(self), -np.inf)
        return self.eigenvalues[:, 0].real

    def specials(self, kind: str) -> list[SpecialPoint]:
        """The special points of one kind, in branch order."""
        return [sp for sp in self.special if sp.kind == kind]

    def segments(self):
        """Index pairs (i, j) of consecutive solution rows (the closing pair if closed)."""
        idx = np.flatnonzero(self.ok)
        pairs = [(int(a), int(b)) for a, b in zip(idx[:-1], idx[1:]) if b == a + 1]
        if self.closed and len(idx) > 2:
            pairs.append((int(idx[-1]), int(idx[0])))
        return pairs

    def reversed(self) -> Branch:
        """The same branch traversed backwards (tangents negated, indices remapped)."""
        N = len(self)
        rev = lambda a: None if a is None else a[::-1].copy()  # noqa: E731
        special = [SpecialPoint(sp.kind, N - 1 - sp.index, sp.lam, sp.u, dict(sp.info)) for sp in self.special]
        for sp in special:
            if "stable_before" in sp.info and "stable_after" in sp.info:
                sp.info["stable_before"], sp.info["stable_after"] = sp.info["stable_after"], sp.info["stable_before"]
            if sp.kind == "hopf" and "to_unstable" in sp.info:
                sp.info["to_unstable"] = not sp.info["to_unstable"]
        special.sort(key=lambda sp: sp.index)
        return Branch(lam=rev(self.lam), u=rev(self.u), stable=rev(self.stable), eigenvalues=rev(self.eigenvalues),
                      monitor=rev(self.monitor), point_type=rev(self.point_type), special=special,
                      failed=list(self.failed), closed=self.closed,
                      tangent=None if self.tangent is None else -self.tangent[::-1],
                      names=self.names, periodic=self.periodic, info=dict(self.info))
