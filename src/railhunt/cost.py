"""What each method costs beside how accurate it is: CPU time against the error in v_nl and y_max.

Every stage that computes a nonlinear critical speed measures its own CPU time with a
:class:`railhunt.stagelog.StageClock`
(``time.process_time``: user + system time of the stage process from interpreter start, all threads) and
writes it to ``<case>/<creep>/cpu/<stage>.tsv``. Timings are never written into result JSON or CSV files:
those are compared byte for byte between runs, timings differ from run to run. (Snakemake's ``benchmark:``
files were not used: their ``cpu_time`` is sampled, every 30 s after the first 15 s, so it misses up to 30 s
at the end of a job of this length.)

The cost of a method is the CPU time of the stage processes that produce its number, beyond the model and
linear stages every method shares (reported separately):

=============  ==========================================================================================
order k        the tracked modes of the expansion stage (its ``modes`` phase; the stage's convergence
               checks and Fig. 3 series are not needed for branches) + the branches stage of order k
ramp           the ramp stage without its bisection (start cycle, ramps at the rate and at half of it)
bisection      the whole ramp stage (its bracket comes from the slower ramp)
exact orbits   the orbits stage (shooting, Floquet multipliers, continuation)
AUTO-07p       when the run includes the cross-check: AUTO's CPU time for its cycle branch at the compared
               smoothing width (``crosscheck.json``, measured in the same job as railhunt's branch of the
               same smoothed model), its fold extrapolated to zero width (or, with one width, its fold at
               that width), and its stable cycles at that width against the exact ones
=============  ==========================================================================================

Accuracy is measured against the exact periodic orbits: the difference of v_nl, and the relative error of
y_max (median and largest over the stable exact cycles for the approximations, over the ramp's cycles above
its collapse and over the bisection's surviving holds for the direct integrations).
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

from .stagelog import PROCESS

CPU_DIR = "cpu"


def cpu_file(case_dir: Path | str, stage: str) -> Path:
    """``<case_dir>/cpu/<stage>.tsv``: where a stage writes its CPU time (stage e.g. ``branches_order2``)."""
    return Path(case_dir) / CPU_DIR / f"{stage}.tsv"


def read_cpu(path) -> dict[str, float] | None:
    """``{phase: cpu_s}`` of a CPU file (``process`` included), or None if there is none."""
    try:
        text = Path(path).read_text()
    except FileNotFoundError:
        return None
    rows = list(csv.DictReader(io.StringIO(text), delimiter="\t"))
    return {r["phase"]: float(r["cpu_s"]) for r in rows}


# --------------------------------------------------------------------------- accuracy against the exact orbits
def exact_stable_y(orbit_rows: list[dict], v_kmh: float) -> list[float]:
    """y_max (m) of every stable exact cycle at ``v_kmh``: linear interpolation between consecutive stable
    points of one orbit branch that bracket the speed."""
    out = []
    for a, b in zip(orbit_rows[:-1], orbit_rows[1:]):
        if a["branch"] != b["branch"] or not (a["stable"] and b["stable"]):
            continue
        va, vb = a["v_kmh"], b["v_kmh"]
        if va == vb or not min(va, vb) <= v_kmh <= max(va, vb):
            continue
        s = (v_kmh - va) / (vb - va)
        out.append(a["y_max_m"] + s * (b["y_max_m"] - a["y_max_m"]))
    return out


def relative_errors(points: list[tuple[float, float]], orbit_rows: list[dict]) -> list[float]:
    """|y - y_exact| / y_exact for each (v_kmh, y_m), against the stable exact cycle of nearest y_max at that
    speed; points without a stable exact cycle at their speed are left out."""
    out = []
    for v, y in points:
        ex = exact_stable_y(orbit_rows, v)
        if ex:
            e = min(ex, key=lambda q: abs(q - y))
            out.append(abs(y - e) / e)
    return out


def _spread(errs: list[float]) -> tuple[float | None, float | None]:
    if not errs:
        return None, None
    s = sorted(errs)
    return s[len(s) // 2], s[-1]


def _num(v) -> float | None:
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) else None


# --------------------------------------------------------------------------- the table
def method_rows(case: str, creep: str, cpu: dict, results: dict, orbit_rows: list[dict], orders) -> list[dict]:
    """One row per method for one case and creep law.

    Parameters
    ----------
    cpu : dict
        ``stage -> {phase: cpu_s}`` (:func:`read_cpu`) for ``linear``, ``expansion``, ``branches_order<k>``,
        ``ramp`` and ``orbits``; a missing stage gives no CPU time.
    results : dict
        ``name -> parsed JSON``: ``ramp``, ``orbits``, ``approx_errors``, ``bifurcation_order<k>`` and, when
        the run includes the cross-check, ``crosscheck`` (crosscheck.json) with ``auto_rows`` (auto/branch.csv
        rows: ``width_m``, ``v_kmh``, ``y_max_m``, ``stable``).
    orbit_rows : list of dict
        The exact orbits (orbits.csv rows: ``v_kmh``, ``y_max_m``, ``stable``, ``branch``).

    Returns
    -------
    list of dict
        ``case, creep, method, cpu_s, v_nl_kmh, dv_nl_kmh, y_err_median, y_err_max, y_err_n``; None where a
        value does not exist (a method not run, no fold found, no comparable cycle).
    """
    proc = lambda stage: (cpu.get(stage) or {}).get(PROCESS)  # noqa: E731
    v_exact = _num((results.get("orbits") or {}).get("v_nl_kmh"))

    def row(method, cpu_s, v_nl, errs=None, summary=None):
        med, mx = summary if summary is not None else _spread(errs or [])
        v_nl = _num(v_nl)
        return {"case": case, "creep": creep, "method": method, "cpu_s": cpu_s, "v_nl_kmh": v_nl,
                "dv_nl_kmh": v_nl - v_exact if v_nl is not None and v_exact is not None else None,
                "y_err_median": med, "y_err_max": mx,
                "y_err_n": len(errs) if errs is not None else None}

    out = []
    modes = (cpu.get("expansion") or {}).get("modes")
    summ = (results.get("approx_errors") or {}).get("summary") or {}
    for k in orders:
        b = proc(f"branches_order{k}")
        s = summ.get(f"order{k}") or {}
        r = row(f"order {k}", b + modes if b is not None and modes is not None else None,
                (results.get(f"bifurcation_order{k}") or {}).get("v_nl_kmh"),
                summary=(s.get("median_abs_rel_error"), s.get("max_abs_rel_error")))
        r["y_err_n"] = s.get("n")
        out.append(r)
    ramp = results.get("ramp") or {}
    total, bis = proc("ramp"), (cpu.get("ramp") or {}).get("bisection")
    tr = ramp.get("trace") or {}
    v_nl_ramp = _num(ramp.get("v_nl_kmh"))
    pts = [(v, y) for v, y in zip(tr.get("v_kmh", []), tr.get("y_w11_amp_m", []))
           if v_nl_ramp is not None and v > v_nl_ramp]
    out.append(row("ramp", total - bis if total is not None and bis is not None else None, v_nl_ramp,
                   relative_errors(pts, orbit_rows)))
    held = [(t["v_kmh"], t["y_w11_amp_m"]) for t in ramp.get("bisect_tests", [])
            if t.get("survives") and not t.get("unresolved")]
    out.append(row("bisection", total, ramp.get("v_nl_bisect_kmh"), relative_errors(held, orbit_rows)))
    ex = row("exact orbits", proc("orbits"), v_exact)
    ex.update(dv_nl_kmh=0.0 if v_exact is not None else None, reference=True)
    out.append(ex)
    cc = results.get("crosscheck")
    if cc is not None:
        out.append(auto_row(cc, results.get("auto_rows") or [], orbit_rows, row))
    return out


def auto_row(cc: dict, auto_rows: list[dict], orbit_rows: list[dict], row) -> dict:
    """The AUTO-07p row from a cross-check (crosscheck.json and AUTO's points, auto/branch.csv).

    v_nl is AUTO's lowest fold extrapolated to zero smoothing width when the cross-check has the three
    widths the limit needs, else its lowest fold at the compared width (the method name says which); the
    y_max errors are those of AUTO's stable cycles at the compared width, without those whose largest
    non-trivial multiplier is within :data:`AUTO_NEUTRAL` of the unit circle.
    """
    w = float(cc["compare_width_m"])
    fit = (cc.get("convergence") or {}).get("auto_fit")
    if fit:
        name, v_nl = "AUTO-07p (w -> 0)", fit.get("limit_kmh")
    else:
        at = [r for r in (cc.get("convergence") or {}).get("rows", []) if r["width_m"] == w]
        name, v_nl = f"AUTO-07p (w = {w:.0e} m)", at[0].get("auto_fold_kmh") if at else None
    pts = [(r["v_kmh"], r["y_max_m"]) for r in auto_rows
           if r["width_m"] == w and r["stable"] and r["max_abs_multiplier"] <= 1.0 - AUTO_NEUTRAL]
    return row(name, (cc.get("timing") or {}).get("auto_cpu_s"), v_nl, relative_errors(pts, orbit_rows))


def shared_cpu(cpu: dict) -> float | None:
    """CPU time of the linear stage (every method needs its hunting speed and modes)."""
    return (cpu.get("linear") or {}).get(PROCESS)


def stages(orders) -> list[str]:
    """The stages whose CPU files the table reads."""
    return ["linear", "expansion", *(f"branches_order{k}" for k in orders), "ramp", "orbits"]


def collect(files, cases, creeps, orders, crosscheck=None) -> tuple[list[dict], dict]:
    """The table's rows for every case and creep law of a run, and the shared linear-stage CPU times.

    ``files`` is the report stage's input mapping (its keys are made in workflow/rules/report.smk):
    ``cpu_<stage>_<case>_<creep>`` (:func:`stages`), ``orbits_csv_*``, ``ramp_*``, ``orbits_*``,
    ``approx_errors_*``, ``bif<k>_*`` and, for each ``(case, creep)`` key of ``crosscheck`` (its parsed
    crosscheck.json, which the report has read already), ``auto_csv_*``. Nothing else is read.
    """
    from .io import read_json
    from .orbits.table import read_csv

    crosscheck = crosscheck or {}

    def _json(key):
        return read_json(files[key])

    rows, shared = [], {}
    for case in cases:
        for creep in creeps:
            tag = f"{case}_{creep}"
            cpu = {st: c for st in stages(orders) if (c := read_cpu(files[f"cpu_{st}_{tag}"])) is not None}
            res = {name: _json(f"{name}_{tag}") for name in ("ramp", "orbits", "approx_errors")}
            res.update({f"bifurcation_order{k}": _json(f"bif{k}_{tag}") for k in orders})
            if (case, creep) in crosscheck:
                res["crosscheck"] = crosscheck[(case, creep)]
                au = read_csv(files[f"auto_csv_{tag}"])
                au.pop("meta", None)
                res["auto_rows"] = [{"width_m": float(w), "v_kmh": float(v), "y_max_m": float(y), "stable": bool(st),
                                     "max_abs_multiplier": float(mu)}
                                    for w, v, y, st, mu in zip(au["width_m"], au["v_kmh"], au["y_max_m"], au["stable"],
                                                               au["max_abs_multiplier"])]
            orb = read_csv(files[f"orbits_csv_{tag}"])
            orb.pop("meta", None)
            orbit_rows = [{"v_kmh": float(v), "y_max_m": float(y), "stable": bool(s), "branch": str(b)}
                          for v, y, s, b in zip(orb.get("v_kmh", []), orb.get("y_max_m", []),
                                                orb.get("stable", []), orb.get("branch", []))]
            rows += method_rows(case, creep, cpu, res, orbit_rows, orders)
            shared[(case, creep)] = shared_cpu(cpu)
    return rows, shared


#: AUTO writes its multipliers to about six digits: a stable verdict with the largest non-trivial multiplier
#: this close to 1 (the smallest cycles at the Hopf point, where it reads 1.0 or 1.00001) is no verdict
AUTO_NEUTRAL = 1e-4

#: what the AUTO-07p row measures (the report and the article say it under the table)
AUTO_NOTE = ("AUTO-07p: the CPU time of its cycle branch in the cross-check (the flange smoothed over the compared "
             "width, from the Hopf point down through the folds and back up: not the same branch as the orbits "
             "stage's), its lowest fold extrapolated to zero width (w -> 0) or at the compared width, and its "
             "stable cycles at that width against the exact ones. It follows only the branch from the critical "
             "Hopf point: where the exact v_nl lies on another branch, its v_nl error is that branch's offset.")


def _fmt(v, f: str, missing: str = "-") -> str:
    return missing if v is None else f.format(v)


def render_markdown(rows: list[dict], shared: dict) -> list[str]:
    """The report section: one table of CPU time and accuracy per case, creep law and method."""
    L = ["## Cost beside accuracy", "",
         "CPU time of the stage processes that give each method's number (s, from start of the interpreter to "
         "the written result, imports and loading or compiling the numba code included; the model and linear "
         "stages, shared by every method, are listed below), and the method's error against the exact periodic "
         "orbits: v_nl - v_nl(exact) in km/h, and the median and "
         "largest relative error of y_max (n compared cycles). Order k includes the tracking of the principal "
         "modes; bisection includes the ramp that brackets it.", "",
         "| case | creep | method | CPU (s) | v_nl (km/h) | v_nl error (km/h) | y_max error median | "
         "y_max error max | n |",
         "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ref = r.get("reference")
        L.append(f"| {r['case']} | {r['creep']} | {r['method']} | {_fmt(r['cpu_s'], '{:.1f}')} | "
                 f"{_fmt(r['v_nl_kmh'], '{:.2f}')} | {'reference' if ref else _fmt(r['dv_nl_kmh'], '{:+.2f}')} | "
                 f"{'reference' if ref else _fmt(r['y_err_median'], '{:.1%}')} | "
                 f"{'' if ref else _fmt(r['y_err_max'], '{:.1%}')} | {'' if ref else _fmt(r['y_err_n'], '{:d}')} |")
    if any(r["method"].startswith("AUTO") for r in rows):
        L += ["", AUTO_NOTE]
    if shared:
        L += ["", "Shared by every method: linear stage " + ", ".join(
            f"{c}/{k} {_fmt(v, '{:.1f}')} s" for (c, k), v in sorted(shared.items())) + "."]
    return L


def _tex_pct(v) -> str:
    return "--" if v is None else f"{100 * v:.1f}"


def render_tex(rows: list[dict]) -> str:
    """The article's cost table (a ``table`` float; ``\\label{tab:cost}``)."""
    L = ["% generated by railhunt.cost: do not edit", "\\begin{table}[tbp]\\centering\\small",
         "\\caption{Cost beside accuracy. CPU time (s) of the stage processes that give each method's nonlinear "
         "critical speed, from interpreter start (imports, loading or compiling the numba code) to the written "
         "result (order $k$: mode tracking and the branches of order $k$; bisection: including the ramps "
         "that bracket it), and the error against the exact periodic orbits: $v_{nl} - v_{nl}^{\\mathrm{exact}}$ "
         "(km/h) and the median and largest relative error of $y_{\\max}$ (\\%) over the compared cycles "
         "(stable exact cycles for the approximations, ramp cycles above the collapse, surviving bisection "
         "holds). --: not computed or no comparable cycle.}\\label{tab:cost}",
         "\\begin{tabular}{lllrrrrr}\\toprule",
         "case & creep & method & CPU (s) & $v_{nl}$ (km/h) & error (km/h) & "
         "\\multicolumn{2}{c}{$y_{\\max}$ error (\\%)}\\\\",
         " & & & & & & median & max\\\\\\midrule"]
    prev = None
    for r in rows:
        key = (r["case"], r["creep"])
        if prev is not None and key != prev:
            L.append("\\addlinespace")
        first = key != prev
        prev = key
        ref = r.get("reference")
        method = r["method"].replace("w -> 0", "$w \\to 0$")
        L.append(f"{r['case'] if first else ''} & {r['creep'] if first else ''} & {method} & "
                 f"{_fmt(r['cpu_s'], '{:.1f}', '--')} & {_fmt(r['v_nl_kmh'], '{:.2f}', '--')} & "
                 + ("\\multicolumn{3}{c}{reference}" if ref else
                    f"{_fmt(r['dv_nl_kmh'], '{:+.2f}', '--')} & {_tex_pct(r['y_err_median'])} & "
                    f"{_tex_pct(r['y_err_max'])}") + "\\\\")
    L += ["\\bottomrule\\end{tabular}"]
    if any(r["method"].startswith("AUTO") for r in rows):
        L += ["\\par\\smallskip\\parbox{\\linewidth}{\\footnotesize "
              + AUTO_NOTE.replace("w -> 0", "$w \\to 0$").replace("v_nl", "$v_{nl}$") + "}"]
    L += ["\\end{table}"]
    return "\n".join(L) + "\n"


def summary(rows: list[dict]) -> dict:
    """Ranges over the cases and creep laws, per method: CPU time, |v_nl error|, largest and median y_max
    error."""
    out = {}
    for r in rows:
        m = out.setdefault(r["method"], {"cpu_s": [], "abs_dv_nl_kmh": [], "y_err_max": [], "y_err_median": []})
        for k, v in (("cpu_s", r["cpu_s"]), ("abs_dv_nl_kmh", None if r["dv_nl_kmh"] is None else abs(r["dv_nl_kmh"])),
                     ("y_err_max", r["y_err_max"]), ("y_err_median", r["y_err_median"])):
            if v is not None:
                m[k].append(v)
    return {meth: {k: (min(v), max(v)) if v else None for k, v in d.items()} for meth, d in out.items()}


def verdict(rows: list[dict]) -> str | None:
    """Which route to v_nl is cheaper, exact orbit continuation or the second-order branches (a clause)."""
    s = summary(rows)
    ex, o2 = (s.get("exact orbits") or {}).get("cpu_s"), (s.get("order 2") or {}).get("cpu_s")
    if not ex or not o2:
        return None
    (e_lo, e_hi), (o_lo, o_hi) = ex, o2
    if e_hi <= o_lo:
        return ("for this model the exact answer is also the cheaper one, so the multiple-scales analysis is not a "
                "saving over orbit continuation")
    if o_hi <= e_lo:
        return (f"the multiple-scales analysis is cheaper by a factor of {e_lo / o_hi:.1f}-{e_hi / o_lo:.1f}, at "
                "the price of its error")
    return "the two cost about the same, and only the orbits are exact"


def finding(rows: list[dict]) -> str | None:
    """What the table says, in one sentence with its numbers (None when the exact orbits or order 2 are
    missing): what each costs, how far order 2 is off, and which is the cheaper route to v_nl."""
    s = summary(rows)
    ex, o2 = s.get("exact orbits", {}), s.get("order 2", {})
    if not ex.get("cpu_s") or not o2.get("cpu_s"):
        return None
    (e_lo, e_hi), (o_lo, o_hi) = ex["cpu_s"], o2["cpu_s"]
    txt = (f"The exact periodic orbits of the full model cost {e_lo:.0f}-{e_hi:.0f} s of CPU per case and creep "
           f"law, the second-order branches {o_lo:.0f}-{o_hi:.0f} s (with the mode tracking)")
    miss = []
    if o2.get("abs_dv_nl_kmh"):
        miss.append(f"v_nl by up to {o2['abs_dv_nl_kmh'][1]:.1f} km/h")
    if o2.get("y_err_max"):
        miss.append(f"y_max by up to {100 * o2['y_err_max'][1]:.0f} %")
    if miss:
        txt += ", and the latter miss " + " and ".join(miss)
    bis = s.get("bisection", {})
    if bis.get("cpu_s") and bis.get("abs_dv_nl_kmh"):
        txt += (f"; the bisection of direct integration costs {bis['cpu_s'][0]:.0f}-{bis['cpu_s'][1]:.0f} s "
                f"and lands within {bis['abs_dv_nl_kmh'][1]:.2f} km/h of the exact fold")
    v = verdict(rows)
    if v:
        txt += ": " + v
    return txt + "."
