"""The comparison with the paper: every published number beside ours, the identified vehicles' predictions, and
the cause of each difference, stated with a number.

:func:`rows` builds one :class:`Row` per key of :mod:`railhunt.published` from the baseline run's summary
(:func:`railhunt.runsummary.summarise`), the summaries of the identified runs, and the studies that explain the
differences (:class:`Evidence`: the case-damping swaps and the saturation at rest of the ``sensitivity`` stage,
the one-at-a-time sensitivity of v_nl, the identification itself). The cause of a row is computed from those
numbers, never written by hand.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from . import published, runsummary
from .article import tex_escape

#: what "-" means in the ours/identified columns
MISSING = "-"


@dataclass
class Evidence:
    """Results that explain differences (each optional)."""

    sensitivity: Mapping | None = None           # sensitivity.json of the baseline run
    vnl_sensitivity: Mapping = field(default_factory=dict)  # "I/linear" -> vnl_sensitivity json
    identify: Mapping | None = None              # identify.json
    k_creep: float | None = None


@dataclass
class Row:
    key: str
    quantity: str
    unit: str
    where: str
    paper: object
    ours: object
    identified: dict | None  # {"median", "min", "max", "n", "values"} over the identified runs, or None
    cause: str

    @property
    def difference(self):
        if _num(self.ours) and _num(self.paper):
            return self.ours - self.paper
        return None


def _num(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def identified_stats(key: str, summaries: Mapping[str, Mapping]) -> dict | None:
    """Our value of ``key`` in every identified run: median and range of the numeric ones, the values by run."""
    if not summaries:
        return None
    vals = {name: runsummary.ours(s, key) for name, s in summaries.items()}
    nums = [v for v in vals.values() if _num(v)]
    out = {"values": vals, "n": len(nums)}
    if nums:
        out.update(median=float(np.median(nums)), min=float(min(nums)), max=float(max(nums)))
    return out


def _fmt(v, unit: str = "") -> str:
    if v is None:
        return MISSING
    if isinstance(v, str):
        return v
    if isinstance(v, bool):
        return "yes" if v else "no"
    if unit == "m":
        return f"{v * 1e3:.3f}"  # lengths in mm
    if isinstance(v, int) or (float(v).is_integer() and unit in ("", "dB (at least)")):
        return f"{int(v)}"
    if unit == "km/h":
        return f"{v:.2f}"
    if unit == "Hz":
        return f"{v:.4f}"
    if unit.startswith("%"):
        return f"{v:.1f}"
    return f"{v:.4g}"


def fmt_identified(st: dict | None, unit: str) -> str:
    """``median [min, max] (n)`` of the numeric values, else the distinct values."""
    if st is None:
        return MISSING
    if st["n"]:
        if st["n"] == 1:
            return f"{_fmt(st['median'], unit)} (n = 1)"
        if st["min"] == st["max"]:
            return f"{_fmt(st['median'], unit)} (all {st['n']})"
        return f"{_fmt(st['median'], unit)} [{_fmt(st['min'], unit)}, {_fmt(st['max'], unit)}] (n = {st['n']})"
    vals = sorted({_fmt(v, unit) for v in st["values"].values()})
    return ", ".join(vals)


def _removed(p: Row, tol: float) -> str:
    """Whether the identified vehicles bring the number to the paper's: a clause for the cause."""
    st = p.identified
    if st is None or not _num(p.paper):
        return ""
    if not st["n"]:
        return " The identified vehicles give no value here."
    lo, hi = st["min"], st["max"]
    one = st["n"] == 1
    # one value (the other identified runs have none here): no range, no "nearest"
    who, span = ("The one identified vehicle with a value here", _fmt(lo, p.unit)) if one else \
        ("The identified vehicles", f"{_fmt(lo, p.unit)} to {_fmt(hi, p.unit)}")
    if lo - tol <= p.paper <= hi + tol:
        verb = "meets" if one else "span"
        return f" {who} {verb} the paper's value ({span}): the difference is the vehicle."
    side = "above" if lo > p.paper else "below"
    gap = lo - p.paper if lo > p.paper else p.paper - hi
    return (f" {who} {'stays' if one else 'stay'} {side} it ({span}, {'' if one else 'nearest '}"
            f"{_fmt(gap, p.unit)} away): the two fitted speeds do not fix this number.")


# --------------------------------------------------------------------------- causes, one function per quantity
def _cause_v_cr(r: Row, base: Mapping, ev: Evidence, case: str, creep: str, targets: set) -> str:
    fitted = r.key in targets
    tail = " Fitted by the identification (its target)." if fitted else _removed(r, 1.0)
    if r.key == "v_cr/I/linear":
        k = f"k_creep = {ev.k_creep:.5g}" if ev.k_creep is not None else "k_creep"
        return f"Calibration target of the baseline: {k} puts it at {_fmt(r.ours, 'km/h')} km/h." + tail
    parts = []
    sens = ev.sensitivity or {}
    if creep == "heuristic":
        sat = (sens.get("saturation_at_rest") or {}).get(case)
        lin = runsummary.ours(base, f"v_cr/{case}/linear")
        if sat and _num(lin) and _num(r.ours):
            a, eq = sat["alpha"], sat["v_cr_linear_scaled_kmh"]
            s = (f"Creep saturation at rest (the spin creep of the coned wheels): alpha = {a:.4f}, every creep "
                 f"coefficient {100 * (1 - a):.2f} % lower; linear creep with k_creep * alpha hunts at {eq:.2f} km/h, "
                 f"which explains {lin - eq:.2f} of the {lin - r.ours:.2f} km/h between our two laws")
            p_lin = published.value(f"v_cr/{case}/linear")
            if _num(p_lin) and lin != eq:
                implied = 1 - (1 - a) * (p_lin - r.paper) / (lin - eq)
                s += (f"; the paper's {p_lin - r.paper:g} km/h between its two laws implies alpha = {implied:.4f} at "
                      "rest, a smaller saturation than ours")
            parts.append(s + ".")
    if case != "I":
        sw = [x for x in sens.get("swapped", []) if x["case"] == case and _num(x.get("change_kmh"))]
        if sw:
            top = max(sw, key=lambda x: abs(x["change_kmh"]))
            parts.append(f"Our Case {case} hunts {abs(r.ours - r.paper):.0f} km/h lower than the paper's because of "
                         f"its small {top['key']}: set to Case {top['from_case']}'s {top['value']:.0f} N s/m it hunts "
                         f"at {top['v_cr_kmh']:.2f} km/h (linear creep; {top['change_kmh']:+.1f}).")
    return " ".join(parts) + tail


def _top_vnl(ev: Evidence, case: str, creep: str, n: int = 2) -> str:
    vs = ev.vnl_sensitivity.get(f"{case}/{creep}")
    if not vs:
        return ""
    rows = [x for x in vs["rows"] if _num(x.get("d_v_nl_kmh"))][:n]
    step = vs["step_of_range"]
    if not rows:
        return ""
    return ("; v_nl moves most with " + ", ".join(f"{x['parameter']} ({x['d_v_nl_kmh']:+.1f} km/h per "
                                                   f"{100 * step:.0f} % of its range, v_cr {x['d_v_cr_kmh']:+.1f})"
                                                   for x in rows))


def _cause_v_nl(r: Row, base: Mapping, ev: Evidence, case: str, creep: str) -> str:
    e = base["per_case"].get(f"{case}/{creep}", {})
    exact, o2 = e.get("v_nl_orbits_kmh"), e.get("v_nl_order2_kmh")
    s = ("Like for like: the fold of our second approximation (the paper's definition)"
         if e.get("v_nl_order2_kind") != "hopf" else
         "Our second approximation's stable flange-contact cycles begin at a torus bifurcation (a Hopf point of the "
         "modulation equations), not at a fold as in the paper's definition")
    if _num(exact):
        s += f"; the exact fold of the full model is {exact:.2f} km/h"
        if _num(o2):
            ratio = e.get("order2_over_order1_in_contact")
            s += (f" ({o2 - exact:+.1f} km/h from the expansion, which is not asymptotic in flange contact"
                  + (f": order-2/order-1 size ratio {ratio:.0%} there" if _num(ratio) else "") + ")")
        s += f", so {exact - r.paper:+.1f} km/h of the difference is the vehicle, not the method"
    elif not _num(o2):
        s += ("; our second approximation has no stable segment of flange-contact cycles beginning in the branch "
              "window")
    s += _top_vnl(ev, case, creep) + "."
    return s + _removed(r, 2.0)


def _cause_hopf(r: Row, base: Mapping) -> str:
    e = base["per_case"].get("I/linear", {})
    if r.ours == "degenerate":
        d = e.get("flange_clearance_m")
        s = ("Linear creep makes the model linear inside the flange clearance"
             + (f" (+/-{d * 1e3:.1f} mm)" if _num(d) else "")
             + ", so the cubic (Lyapunov) coefficient vanishes and the branch leaves A vertically")
        if e.get("hopf_bends"):
            s += f"; it bends {e['hopf_bends']}"
        if _num(e.get("fold_B_kmh")):
            s += f", unstable up to the stable fold B at {e['fold_B_kmh']:.2f} km/h"
        return s + ": subcritical in the paper's sense (unstable cycles below v_cr)."
    if r.ours == r.paper:
        return "Agrees."
    return "" if r.ours is None else f"Our Hopf point A is {r.ours}."


def _cause_count(r: Row) -> str:
    s = ("Counted on our second-order branches over 250-750 km/h, every Hopf start and grid seed followed, joined "
         "pieces merged, from `branches.fold_tol_kmh` below v_cr: nearer, the branch leaving A vertically "
         "adds only its rows' scatter about v_cr")
    st = r.identified
    if st and st["n"]:
        s += (f"; the identified vehicles give {_fmt(st['min'])} to {_fmt(st['max'])}: the count depends on the "
              "unprinted parameters")
    return s + "."


def _cause_table1(r: Row, base: Mapping, speed: float, cyc: str, what: str) -> str:
    v_cr = runsummary.ours(base, "v_cr/II/heuristic")
    if isinstance(r.ours, str) and r.ours == "no such cycle":
        s = (f"Our Case II hunts at {v_cr:.2f} km/h, {speed - v_cr:.0f} km/h below {speed:g}: there only the "
             "large flange-contact cycles exist; the paper's small cycle lies between its nonlinear (480) and "
             "linear (641) critical speeds.") if _num(v_cr) else "No stable cycle of ours near this amplitude."
        return s + _removed(r, 0.0)
    if what.endswith("_err"):
        return ("Percent error of the approximation against our own direct integration of the same cycle."
                + _removed(r, 1.0))
    if what == "first" and r.ours == "not found":
        return "Our first approximation has no stable cycle there either (as in the paper)." + _removed(r, 0.0)
    rel = (r.ours - r.paper) / r.paper if _num(r.ours) and _num(r.paper) else None
    s = (f"{rel:+.1%} from the paper's amplitude; our Case II hunts at {v_cr:.2f} km/h, so {speed:g} km/h lies "
         "far above it for us.") if rel is not None and _num(v_cr) else ""
    return s + _removed(r, 0.0)


def _cause_err_max(r: Row, base: Mapping) -> str:
    if isinstance(r.ours, str):
        return "No cycle of ours at the paper's speeds." + _removed(r, 1.0)
    return ("Largest |error| over our stable cycles at 525.5 and 550 km/h (not the same cycles as the paper's: "
            "ours are the flange-contact cycles of a vehicle hunting at "
            f"{_fmt(runsummary.ours(base, 'v_cr/II/heuristic'), 'km/h')} km/h)." + _removed(r, 1.0))


def rows(base: Mapping, identified: Mapping[str, Mapping], ev: Evidence, targets=()) -> list[Row]:
    """One :class:`Row` per published number."""
    targets = set(targets)
    out = []
    for p in published.PUBLISHED:
        ours = runsummary.ours(base, p.key)
        r = Row(p.key, p.quantity, p.unit, p.where, p.value, ours, identified_stats(p.key, identified), "")
        kind, *rest = p.key.split("/")
        if kind == "v_cr":
            r.cause = _cause_v_cr(r, base, ev, rest[0], rest[1], targets)
        elif kind == "v_nl":
            r.cause = _cause_v_nl(r, base, ev, rest[0], rest[1])
        elif kind == "hopf":
            r.cause = _cause_hopf(r, base)
        elif kind in ("branches", "coexist", "coexist_stable"):
            r.cause = _cause_count(r)
        elif kind == "fundamental_db":
            r.cause = (f"Ours is {r.ours:.1f} dB: at least 30, as the paper states." if _num(r.ours) and r.ours >= 30
                       else f"Ours is {_fmt(r.ours)} dB." if _num(r.ours) else "")
        elif kind == "table1" and rest[0] in ("err1_max", "err2_max"):
            r.cause = _cause_err_max(r, base)
        elif kind == "table1":
            r.cause = _cause_table1(r, base, float(rest[0]), rest[1], rest[2])
        out.append(r)
    return out


def markdown(rs: list[Row], with_identified: bool) -> list[str]:
    """The comparison table (markdown lines)."""
    head = "| quantity | where | paper | railhunt (baseline) | difference |"
    sep = "|---|---|---|---|---|"
    if with_identified:
        head += " identified vehicles: median [range] |"
        sep += "---|"
    L = [head + " cause |", sep + "---|"]
    for r in rs:
        unit = " (mm)" if r.unit == "m" else f" ({r.unit})" if r.unit else ""
        cell = (f"| {r.quantity}{unit} | {r.where} | {_fmt(r.paper, r.unit)} | {_fmt(r.ours, r.unit)} | "
                f"{_fmt(r.difference, r.unit)} |")
        if with_identified:
            cell += f" {fmt_identified(r.identified, r.unit)} |"
        L.append(cell + f" {r.cause} |")
    return L


def _tex(s: str) -> str:
    return tex_escape(s).replace("+/-", "$\\pm$")


def tex(rs: list[Row], with_identified: bool) -> str:
    """``comparison.tex``: the comparison as a ``longtable`` (needs the longtable and booktabs packages)."""
    # within the text width (16.6 cm): quantity, paper, ours, [identified], cause
    cols = ("p{3.3cm}rrp{2.5cm}p{5.2cm}" if with_identified else "p{4.0cm}rrp{5.4cm}")
    head = "quantity & paper & ours" + (" & identified" if with_identified else "") + " & cause\\\\"
    L = ["% generated by railhunt.comparison: do not edit", "{\\scriptsize",
         f"\\begin{{longtable}}{{{cols}}}",
         "\\caption{Every number the paper states beside ours (baseline vehicle, like for like)"
         + (" and the identified vehicles' predictions (median [range])" if with_identified else "")
         + ", with the cause of each difference.}\\label{tab:comparison}\\\\",
         "\\toprule", head, "\\midrule\\endfirsthead", "\\toprule", head, "\\midrule\\endhead",
         "\\bottomrule\\endfoot"]
    for r in rs:
        unit = "mm" if r.unit == "m" else r.unit
        q = _tex(r.quantity) + (f" ({_tex(unit)})" if unit else "")
        cells = [q, _tex(_fmt(r.paper, r.unit)), _tex(_fmt(r.ours, r.unit))]
        if with_identified:
            cells.append(_tex(fmt_identified(r.identified, r.unit)))
        cells.append(_tex(r.cause))
        L.append(" & ".join(cells) + "\\\\")
    L += ["\\end{longtable}", "}"]
    return "\n".join(L) + "\n"
