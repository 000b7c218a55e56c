"""The AUTO-07p runs of a cross-check, for any equation file: Hopf points of an equilibrium, cycles from one.

* :func:`hopf_points`: continue the equilibrium of ``stpnt`` in ``PAR(par)`` (IPS=1) over a window
  and return its Hopf points with their periods (AUTO stores ``2 pi / omega`` in ``PAR(11)``);
* :func:`cycles`: continue the periodic orbits from a Hopf point, or from an orbit given as a table
  (AUTO's ``dat`` start), by orthogonal collocation (IPS=2) with fold detection and Floquet
  multipliers, and return the branch (:class:`AutoBranch`) with the CPU time of AUTO's process.

The problem-specific parts (the equation file, the parameter indices and names) come from the
caller: :mod:`.stage` for the vehicle, the tests for the Bautin normal form.
"""

from __future__ import annotations

import resource
import time
from dataclasses import asdict, dataclass, field

import numpy as np

from ..settings import from_section
from . import auto as ax


@dataclass(frozen=True)
class AutoSettings:
    """AUTO's discretisation, tolerances and step control (the config's ``crosscheck.auto``).

    ``ntst`` mesh intervals with ``ncol`` collocation points each, adapted every ``iad`` steps;
    Newton to the relative tolerances ``epsl`` (parameters) and ``epsu`` (states), special
    points located to ``epss``; pseudo-arclength steps ``ds`` (first), ``dsmin``, ``dsmax`` in
    AUTO's norm (the L2 norm of the scaled states over the period plus the parameter);
    ``nmx`` steps at most; ``itnw`` Newton iterations per step, full Newton for ``nwtn``.
    """

    ntst: int = 100
    ncol: int = 4
    iad: int = 3
    epsl: float = 1e-7
    epsu: float = 1e-7
    epss: float = 1e-5
    ds: float = 0.05
    dsmin: float = 1e-5
    dsmax: float = 5.0
    nmx: int = 600
    itnw: int = 7
    nwtn: int = 3

    @classmethod
    def from_config(cls, d: dict) -> AutoSettings:
        return from_section(cls, d, "crosscheck.auto")

    def constants(self) -> dict:
        return {k.upper(): v for k, v in asdict(self).items()}


@dataclass
class AutoBranch:
    """A branch computed by AUTO: its b-file columns, Floquet multipliers per point, how it ended.

    ``table`` maps column names to arrays (:func:`.auto.branch_table`); ``multipliers`` maps
    AUTO's point number to the multipliers (largest modulus first); ``end`` is the type of the
    last point (``EP`` a normal end at a bound, ``MX`` no convergence at ``dsmin``, ``UZ`` a stop
    value reached). ``wall_s`` and ``cpu_s`` are the time of the AUTO run (its process's CPU).
    """

    table: dict
    multipliers: dict = field(default_factory=dict)
    end: str = ""
    wall_s: float = 0.0
    cpu_s: float = 0.0
    diagram: object = None

    def __len__(self) -> int:
        return int(self.table["PT"].size)

    def rows(self, kind: str) -> np.ndarray:
        """Indices of the points of one AUTO type (``LP``, ``TR``, ``PD``, ``BP``, ``HB``, ``EP``, ``MX``)."""
        return np.nonzero(self.table["TY"] == kind)[0]

    def max_abs_multiplier(self, i: int) -> float:
        """Largest modulus of the non-trivial multipliers of row ``i`` (the one nearest 1 dropped); nan if none."""
        mu = self.multipliers.get(abs(int(self.table["PT"][i])))
        if mu is None or mu.size < 2:
            return float("nan")
        j = int(np.argmin(np.abs(mu - 1.0)))
        return float(np.max(np.abs(np.delete(mu, j))))


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _run_timed(session: ax.Session, data, sv: str, constants: dict) -> AutoBranch:
    t0, c0 = time.perf_counter(), _children_cpu()
    bd = session.run(data, sv=sv, **constants)
    wall, cpu = time.perf_counter() - t0, _children_cpu() - c0
    if len(bd) == 0:
        raise ax.AutoError(f"AUTO-07p returned no branch (run {sv!r}; log {session.log_path})")
    table = ax.branch_table(bd[-1])
    mult = ax.multipliers(session.workdir / f"d.{sv}")
    return AutoBranch(table=table, multipliers=mult, end=str(table["TY"][-1]), wall_s=wall, cpu_s=cpu, diagram=bd)


def hopf_points(session: ax.Session, equation: str, ndim: int, par: int, window, parnames: dict | None = None,
                jac: int = 1, sv: str = "eq") -> tuple[AutoBranch, list[dict]]:
    """Hopf points of the equilibrium of ``stpnt`` on ``PAR(par)`` in ``[window[0], window[1]]``.

    Returns the equilibrium branch and ``[{"par": value, "period": 2 pi / omega, "label": LAB}]``
    in the order AUTO found them (from the start value of ``stpnt`` upwards).
    """
    # equilibria are cheap: tight tolerances (1e-10, special points 1e-8) and steps of at most 1/1000 of the
    # window: a longer step can pass two Hopf points at once and AUTO then reports neither (the vehicle's Case II
    # has two, 2 km/h apart, and steps of 5 km/h found only the second)
    span = float(window[1]) - float(window[0])
    consts = dict(e=equation, NDIM=ndim, IPS=1, ICP=[par], JAC=jac, ISP=2, ILP=0, ISW=1, DS=span / 1000,
                  DSMIN=span * 1e-7, DSMAX=span / 1000, NMX=100000, EPSL=1e-10, EPSU=1e-10, EPSS=1e-8,
                  RL0=float(window[0]), RL1=float(window[1]), NPR=0, IRS=0)
    if parnames:
        consts["parnames"] = parnames
    br = _run_timed(session, None, sv, consts)
    name = (parnames or {}).get(par, f"PAR({par})")
    hbs = []
    for i in br.rows("HB"):
        sol = br.diagram(int(br.table["LAB"][i]))
        hbs.append({"par": float(br.table[name][i]), "period": float(sol.PAR(11)), "label": int(br.table["LAB"][i])})
    return br, hbs


def cycles(session: ax.Session, start, icp, window, settings: AutoSettings, *, parnames: dict | None = None,
           uzstop: dict | None = None, ds_sign: float = 1.0, sv: str = "po", jac: int = 1, **extra) -> AutoBranch:
    """Periodic orbits (IPS=2) from ``start``: a Hopf or orbit solution of an earlier run, or a ``dat`` name.

    ``icp`` are the free parameters (the continuation parameter first, then ``11``, the period,
    then any solution measures written by ``pvls``); ``window`` bounds the continuation parameter;
    ``uzstop`` ends the branch at a value of a (measured) parameter; ``ds_sign`` the direction of
    the first step. With a ``dat`` start ``extra`` must hold ``dat`` and ``PAR`` (the parameters).
    """
    c = settings.constants()
    consts = dict(IPS=2, ICP=list(icp), JAC=jac, ISP=2, ILP=1, ISW=1, NTST=c["NTST"], NCOL=c["NCOL"],
                  IAD=c["IAD"], DS=ds_sign * c["DS"], DSMIN=c["DSMIN"], DSMAX=c["DSMAX"], NMX=c["NMX"],
                  EPSL=c["EPSL"], EPSU=c["EPSU"], EPSS=c["EPSS"], ITNW=c["ITNW"], NWTN=c["NWTN"],
                  RL0=float(window[0]), RL1=float(window[1]), NPR=0)
    if uzstop:
        consts["UZSTOP"] = dict(uzstop)
    if parnames:
        consts["parnames"] = parnames
    consts.update(extra)
    if isinstance(start, str):  # an orbit table: AUTO's dat start from scratch
        consts.update(IRS=0, dat=start)
        return _run_timed(session, None, sv, consts)
    return _run_timed(session, start, sv, consts)


def write_dat(session: ax.Session, name: str, t: np.ndarray, u: np.ndarray) -> str:
    """An orbit (times, unknowns (N, NDIM)) as AUTO's ``<name>.dat``; returns ``name`` for ``dat=``."""
    data = np.column_stack([np.asarray(t, dtype=float), np.asarray(u, dtype=float)])
    session.write(f"{name}.dat", "\n".join(" ".join(repr(float(v)) for v in row) for row in data) + "\n")
    return name
