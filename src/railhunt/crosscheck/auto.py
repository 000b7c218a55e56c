"""Running AUTO-07p through its Python command language, and reading its output into plain arrays.

AUTO-07p is found through ``$AUTO_DIR`` or the ``auto-07p`` command on the ``PATH`` (Debian's
package installs it under ``/usr/lib/auto-07p``); its Python package is imported from
``<AUTO_DIR>/python``. :class:`Session` runs AUTO in one working directory (a temporary
directory per stage), with AUTO's own output going to a log file; AUTO compiles the equation
file there with its makefile (gcc and gfortran).

:func:`branch_table` turns a run's bifurcation diagram (the ``b.*`` file) into columns of
plain floats with the point types and the stability AUTO marks by the sign of ``PT``;
:func:`multipliers` reads the Floquet multipliers of every point from the ``d.*`` file;
:func:`solution` one labelled solution (``s.*`` file) as time and state arrays.
"""

from __future__ import annotations

import contextlib
import io
import os
import shutil
import sys
from pathlib import Path

import numpy as np

#: the one line a user without AUTO sees
MISSING = ("AUTO-07p not found ($AUTO_DIR, or the auto-07p command): install it with "
           "`apt-get install auto-07p gfortran`")


class AutoError(RuntimeError):
    """AUTO is missing, failed to compile the equation file, or returned no branch."""


def find_auto_dir() -> Path | None:
    """AUTO's installation directory (with ``python/auto`` and ``cmds/cmds.make``), or None.

    ``$AUTO_DIR``, when set, is the only place looked at; otherwise the ``auto-07p`` command's.
    """
    if os.environ.get("AUTO_DIR"):
        cands = [Path(os.environ["AUTO_DIR"])]
        return cands[0] if _is_auto(cands[0]) else None
    cands = []
    exe = shutil.which("auto-07p")
    if exe:
        for line in Path(exe).read_text(errors="replace").splitlines():
            if line.strip().startswith("AUTO_DIR="):
                cands.append(Path(line.split("=", 1)[1].strip().strip("\"'")))
        cands.append(Path(exe).resolve().parents[1] / "lib" / "auto-07p")
    cands.append(Path("/usr/lib/auto-07p"))
    return next((d for d in cands if _is_auto(d)), None)


def _is_auto(d: Path) -> bool:
    return (d / "python" / "auto" / "__init__.py").exists() and (d / "cmds" / "cmds.make").exists()


def missing_tools() -> str | None:
    """None when AUTO, gcc and gfortran are there; else the one-line message naming what to install."""
    if find_auto_dir() is None:
        return MISSING
    lacking = [t for t in ("gcc", "gfortran", "make") if shutil.which(t) is None]
    if lacking:
        return f"AUTO-07p needs {', '.join(lacking)} to compile equation files: `apt-get install auto-07p gfortran`"
    return None


def _readfloats(self, i, total):
    """``parseS.fileS.readfloats`` of AUTO-07p 0.9.2 compares a numpy array with ``[]``, which raises under
    numpy >= 2; this is the same parse (AUTO's own number reader, which also takes Fortran ``D`` exponents
    and three-digit exponents without ``E``)."""
    from auto import parseB, parseS

    data = self.readstr(i)
    if isinstance(data, np.ndarray):
        return data
    text = data.decode("ascii") if isinstance(data, bytes) else data
    fdata = np.array([parseB.AUTOatof(v) for v in text.split()], dtype=float)
    if fdata.size != total:
        raise parseS.PrematureEndofData
    self.solutions[i]["data"] = fdata
    return fdata


def import_auto():
    """AUTO's Python command language (the ``auto`` package of the installation), patched for numpy >= 2."""
    d = find_auto_dir()
    if d is None:
        raise AutoError(MISSING)
    os.environ.setdefault("AUTO_DIR", str(d))
    py = str(d / "python")
    if py not in sys.path:
        sys.path.insert(0, py)
    with contextlib.redirect_stdout(io.StringIO()):
        import auto
        from auto import parseS
    if hasattr(parseS, "fileS") and hasattr(parseS.fileS, "readfloats"):
        parseS.fileS.readfloats = _readfloats
    return auto


class Session:
    """AUTO runs in one working directory, as a context manager; AUTO's console output goes to ``log_path``.

    Inside ``with Session(workdir) as s:`` the process works in ``workdir`` (AUTO resolves every
    file name there and reads its b./s./d. files lazily, so diagrams must be used inside the block).
    ``s.run(data, **constants)`` is AUTO's ``run`` (keywords are AUTO constants: ``e`` the equation
    file, ``sv`` the output name, ...) and returns the bifurcation diagram. AUTO's OpenMP threads are
    limited to one (``OMP_NUM_THREADS``) unless the environment says otherwise.
    """

    def __init__(self, workdir: Path | str, log_path: Path | str | None = None):
        self.workdir = Path(workdir).resolve()
        self.log_path = Path(log_path).resolve() if log_path else self.workdir / "auto.log"
        self._cwd: str | None = None

    def __enter__(self):
        self.workdir.mkdir(parents=True, exist_ok=True)
        self.auto = import_auto()
        os.environ.setdefault("OMP_NUM_THREADS", "1")
        self._cwd = os.getcwd()
        os.chdir(self.workdir)
        return self

    def __exit__(self, *exc):
        os.chdir(self._cwd)
        return False

    def write(self, name: str, text: str) -> Path:
        path = self.workdir / name
        path.write_text(text)
        return path

    def run(self, data=None, **constants):
        with open(self.log_path, "a") as log, contextlib.redirect_stdout(log):
            try:
                return self.auto.run(data, **constants)
            except Exception as e:  # AUTO raises its own runtime errors
                raise AutoError(f"AUTO-07p run failed in {self.workdir}: {type(e).__name__}: {e} "
                                f"(log: {self.log_path})") from e


# --------------------------------------------------------------------------- reading output
#: AUTO's point types (manual, Table 4.5) by the number in the b-file
TYPES = {0: "", 1: "BP", 2: "LP", 3: "HB", 4: "RG", -4: "UZ", 5: "LP", 6: "BP", 7: "PD", 8: "TR", 9: "EP",
         -9: "MX"}


def branch_table(branch) -> dict:
    """One branch of a bifurcation diagram as arrays.

    Returns ``{column: float array}`` for every column of the b-file (parameter names as
    given by ``parnames``), plus ``PT`` (point number, int), ``stable`` (AUTO's sign of PT:
    negative is stable), ``TY`` (type name, '' for an unlabelled point) and ``LAB``.
    """
    out: dict = {}
    names = list(branch.coordnames)
    arr = np.asarray(branch.toarray() if hasattr(branch, "toarray") else [branch[c] for c in names], dtype=float)
    if arr.shape[0] != len(names):
        arr = arr.T
    for k, c in enumerate(names):
        out[c] = arr[k].astype(float)
    pts, tys, labs = [], [], []
    for i in range(len(branch)):
        pt = branch[i]
        pts.append(int(pt["PT"]))
        tys.append(TYPES.get(int(pt["TY number"]), str(pt["TY name"])))
        labs.append(int(pt["LAB"]))
    out["PT"] = np.array(pts, dtype=int)
    out["stable"] = out["PT"] < 0
    out["TY"] = np.array(tys, dtype=object)
    out["LAB"] = np.array(labs, dtype=int)
    return out


def multipliers(d_path: Path | str) -> dict[int, np.ndarray]:
    """Floquet multipliers (complex, largest modulus first) by point number, from a ``d.*`` file.

    Points without multipliers (equilibria, or ISP=0) are left out.
    """
    out: dict[int, list] = {}
    for line in Path(d_path).read_text(errors="replace").splitlines():
        parts = line.split()
        # "   2   12        Multipliers:     Stable:  62" starts a point's list (the last one printed counts:
        # the location of a special point prints several); then one line per multiplier:
        # "   2   12        Multiplier   1   1.0000E+00   0.0000E+00   Abs. Val.   1.0000E+00"
        if len(parts) >= 3 and parts[2] == "Multipliers:":
            try:
                out[abs(int(parts[1]))] = []
            except ValueError:
                pass
        elif len(parts) >= 6 and parts[2] == "Multiplier":
            try:
                pt = abs(int(parts[1]))
                re_, im_ = float(parts[4].replace("D", "E")), float(parts[5].replace("D", "E"))
            except ValueError:
                continue
            out.setdefault(pt, []).append(complex(re_, im_))
    return {k: np.array(sorted(v, key=lambda z: -abs(z))) for k, v in out.items()}


def solution(sol) -> tuple[np.ndarray, np.ndarray, dict]:
    """A labelled AUTO solution: times in [0, 1] (N), unknowns (N, NDIM), parameters {index: value}."""
    t = np.asarray(sol["t"], dtype=float)
    n = len(sol.coordnames)
    u = np.column_stack([np.asarray(sol[f"U({i + 1})"], dtype=float) for i in range(n)])
    par = {i + 1: float(v) for i, v in enumerate(sol.PAR.values())} if hasattr(sol.PAR, "values") else {}
    return t, u, par
