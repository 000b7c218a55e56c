"""The reproduction report: every number the paper states beside ours, figures, provenance.

:data:`PUBLISHED` lists the paper's numbers (Kim & Seok 2010) with where they are stated. A value of
``None`` means the number is withheld in the project's copy of the paper (it is checked independently);
we report ours and say so. :func:`collect` reads a run's result files; :func:`comparison_rows` pairs them;
:func:`render_markdown` and :func:`render_tex` write ``report.md`` and ``numbers.tex``.
"""

from __future__ import annotations

import csv
import json
import math
import re
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

from . import __version__

WITHHELD = None


@dataclass(frozen=True)
class Published:
    key: str
    quantity: str
    value: float | int | str | None
    unit: str
    where: str


PUBLISHED: tuple[Published, ...] = (
    Published("v_cr/I/linear", "linear critical (hunting) speed, Case I, linear creep", 377, "km/h", "Sec. 6.1, 6.3 (calibration target)"),
    Published("v_cr/I/heuristic", "linear critical speed, Case I, heuristic creep", 376, "km/h", "Sec. 6.1, 6.3"),
    Published("v_cr/II/linear", "linear critical speed, Case II, linear creep", WITHHELD, "km/h", "Sec. 6.3, Fig. 10(a)"),
    Published("v_cr/II/heuristic", "linear critical speed, Case II, heuristic creep", WITHHELD, "km/h", "Sec. 6.3, Fig. 10(b)"),
    Published("f_hopf/I/linear", "Hopf frequency, Case I, linear creep", "not stated", "Hz", "Fig. 3 (spectra only)"),
    Published("v_nl/I/linear", "nonlinear critical speed (fold B), Case I, linear creep", WITHHELD, "km/h", "Sec. 6.3, Fig. 8"),
    Published("v_nl/I/heuristic", "nonlinear critical speed, Case I, heuristic creep", WITHHELD, "km/h", "Sec. 6.3, Fig. 9"),
    Published("v_nl/II/linear", "nonlinear critical speed, Case II, linear creep", WITHHELD, "km/h", "Sec. 6.3, Fig. 10(a)"),
    Published("v_nl/II/heuristic", "nonlinear critical speed, Case II, heuristic creep", WITHHELD, "km/h", "Sec. 6.3, Fig. 10(b)"),
    Published("branches/I/linear", "number of branches, Case I, linear creep", 3, "", "Sec. 6.3, Fig. 8"),
    Published("branches/I/heuristic", "number of branches, Case I, heuristic creep", 3, "", "Sec. 6.3, Fig. 9"),
    Published("branches/II/linear", "number of branches, Case II, linear creep", 2, "", "Sec. 6.3, Fig. 10(a)"),
    Published("branches/II/heuristic", "number of branches, Case II, heuristic creep", 3, "", "Sec. 6.3, Fig. 10(b)"),
    Published("coexist/I/linear", "largest number of coexisting limit cycles below v_cr, Case I, linear creep", 8, "", "Sec. 6.3"),
    Published("coexist_stable/I/linear", "of which stable", 3, "", "Sec. 6.3"),
    Published("fundamental_db/I", "fundamental above the higher harmonics at the hunting speed", 30, "dB (at least)", "Sec. 6.1, Fig. 3"),
    Published("table1/err1_max", "Table 1: largest error of the first approximation", WITHHELD, "%", "Sec. 6.2, Table 1"),
    Published("table1/err2_max", "Table 1: largest error of the second approximation", WITHHELD, "%", "Sec. 6.2, Table 1"),
)


# --------------------------------------------------------------------------- reading results
def _read_json(path: Path):
    try:
        return json.loads(Path(path).read_text())
    except FileNotFoundError:
        return None


def _read_csv(path: Path):
    try:
        with open(path, newline="") as fh:
            return list(csv.DictReader(fh))
    except FileNotFoundError:
        return None


def collect(run_dir: Path | str, cases=("I", "II"), creeps=("linear", "heuristic")) -> dict:
    """Every known result file of a run that exists, parsed: ``{(case, creep): {name: data}}`` plus globals."""
    run_dir = Path(run_dir)
    out: dict = {"per_case": {}, "run": run_dir.name}
    for case in cases:
        for creep in creeps:
            d = run_dir / case / creep
            entry = {}
            for name in ("linear", "ramp", "orbits", "validation", "bifurcation_order1", "bifurcation_order2",
                         "bifurcation_order3"):
                j = _read_json(d / f"{name}.json")
                if j is not None:
                    entry[name] = j
            t = _read_csv(d / "table1.csv")
            if t is not None:
                entry["table1"] = t
            out["per_case"][(case, creep)] = entry
    return out


# --------------------------------------------------------------------------- comparison
def _ours(results: dict, key: str):
    """Our value for a published key (None if the stage has not produced it)."""
    parts = key.split("/")
    pc = results["per_case"]
    if parts[0] in ("v_cr", "f_hopf", "v_nl", "branches", "coexist", "coexist_stable") and len(parts) == 3:
        e = pc.get((parts[1], parts[2]), {})
        if parts[0] == "v_cr":
            return e.get("linear", {}).get("v_cr_kmh")
        if parts[0] == "f_hopf":
            return e.get("linear", {}).get("f_hopf_hz")
        b = e.get("bifurcation_order2", {})
        if parts[0] == "v_nl":
            return b.get("v_nl_kmh")
        if parts[0] == "branches":
            return b.get("n_branches")
        if parts[0] == "coexist":
            c = b.get("max_coexisting_below_v_cr") or {}
            return None if not c else c.get("stable", 0) + c.get("unstable", 0)
        if parts[0] == "coexist_stable":
            return (b.get("max_coexisting_below_v_cr") or {}).get("stable")
    if parts[0] == "fundamental_db":
        sims = [pc.get((parts[1], k), {}).get("validation", {}).get("fundamental_above_harmonics_db") for k in ("linear", "heuristic")]
        sims = [s for s in sims if s is not None]
        return min(sims) if sims else None
    if parts[0] == "table1":
        rows = pc.get(("II", "heuristic"), {}).get("table1") or []
        col = {"err1_max": "err_first_pct", "err2_max": "err_second_pct"}[parts[1]]
        vals = [abs(float(r[col])) for r in rows if r.get(col) not in (None, "", "nan")]
        return max(vals) if vals else None
    return None


def _fmt(v, unit=""):
    if v is None:
        return "-"
    if isinstance(v, str):
        return v
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int) or (isinstance(v, float) and v.is_integer() and abs(v) >= 1 and unit in ("", "dB (at least)")):
        return f"{int(v)}"
    if unit == "km/h":
        return f"{v:.2f}"
    if unit == "Hz":
        return f"{v:.4f}"
    return f"{v:.4g}"


def comparison_rows(results: dict) -> list[dict]:
    """One row per published number: quantity, paper, ours, difference, note."""
    rows = []
    for p in PUBLISHED:
        ours = _ours(results, p.key)
        if p.value is WITHHELD:
            paper, diff, note = "withheld", "-", "withheld in the project's copy; checked independently"
        elif isinstance(p.value, str):
            paper, diff, note = p.value, "-", ""
        else:
            paper = _fmt(p.value, p.unit)
            diff = "-" if ours is None else _fmt(ours - p.value, p.unit if p.unit == "km/h" else "")
            note = ""
        if ours is None:
            note = (note + "; " if note else "") + "not computed in this run"
        rows.append({"key": p.key, "quantity": p.quantity, "unit": p.unit, "where": p.where,
                     "paper": paper, "ours": _fmt(ours, p.unit), "difference": diff, "note": note,
                     "ours_value": ours})
    return rows


def provenance_summary(parameters: dict) -> dict:
    """Count of parameters per provenance tag and the non-paper values."""
    tags = Counter(e["source"] for e in parameters.values())
    chosen = {k: (e["value"], e["source"]) for k, e in parameters.items() if e["source"] != "paper"}
    return {"counts": dict(sorted(tags.items())), "not_from_paper": chosen}


# --------------------------------------------------------------------------- rendering
def render_markdown(results: dict, rows: list[dict], figures: list[tuple[str, str]], provenance: dict,
                    findings: list[str] = ()) -> str:
    """``report.md``: the comparison table, findings, the figures, provenance."""
    L = [f"# railhunt reproduction report: run `{results['run']}`", "",
         f"railhunt {__version__}. Kim & Seok (2010), J. Sound Vib. 329:4017-4039, reproduced with the 31-DOF model of "
         "`docs/model.md`; parameters not printed in the paper come from `../shared/parameters.md` (provenance below). "
         "The one calibrated value is `k_creep` (Case I, linear creep, at 377 km/h).", "",
         "## Published numbers beside ours", "",
         "| quantity | where | paper | railhunt | difference | note |", "|---|---|---|---|---|---|"]
    for r in rows:
        unit = f" ({r['unit']})" if r["unit"] else ""
        L.append(f"| {r['quantity']}{unit} | {r['where']} | {r['paper']} | {r['ours']} | {r['difference']} | {r['note']} |")
    L += ["", "## Linear stability of all cases", "",
          "| case | creep | v_cr (km/h) | f_hopf (Hz) | shadow pair (1/s) | kappa |", "|---|---|---|---|---|---|"]
    for (case, creep), e in sorted(results["per_case"].items()):
        lin = e.get("linear")
        if lin:
            sp, ka = lin["shadow_pair"], lin["kappa"]
            L.append(f"| {case} | {creep} | {lin['v_cr_kmh']:.2f} | {lin['f_hopf_hz']:.4f} | "
                     f"{sp[0]:+.4f} {sp[1]:+.4f}i | {ka[0]:+.5f} {ka[1]:+.5f}i |")
    if findings:
        L += ["", "## Findings", ""] + [f"- {f}" for f in findings]
    if figures:
        L += ["", "## Figures", ""]
        for title, rel in figures:
            L += [f"### {title}", "", f"![{title}]({rel})", ""]
    L += ["## Parameter provenance", "",
          "Tags: " + ", ".join(f"{k}: {v}" for k, v in provenance["counts"].items()) + ".", "",
          "| parameter | value | tag |", "|---|---|---|"]
    for k, (v, tag) in provenance["not_from_paper"].items():
        L.append(f"| `{k}` | {v} | {tag} |")
    return "\n".join(L) + "\n"


def _macro_name(key: str) -> str:
    """``v_cr/II/heuristic`` -> ``vcrIIheuristic`` (TeX macro names are letters only)."""
    roman = key.replace("_", "").replace("/", "")
    letters = re.sub(r"[^A-Za-z]", "", roman.replace("1", "one").replace("2", "two").replace("3", "three"))
    return "rh" + letters


def render_tex(results: dict, rows: list[dict], extra: dict | None = None) -> str:
    """``numbers.tex``: one ``\\newcommand`` per number, so every number in the paper comes from results."""
    L = ["% generated by railhunt.report: do not edit", f"\\newcommand{{\\rhRun}}{{{results['run']}}}",
         f"\\newcommand{{\\rhVersion}}{{{__version__}}}"]
    for r in rows:
        v = r["ours"] if r["ours"] != "-" else "n/a"
        L.append(f"\\newcommand{{\\{_macro_name(r['key'])}}}{{{v}}}")
    for k, v in (extra or {}).items():
        L.append(f"\\newcommand{{\\{_macro_name(k)}}}{{{v}}}")
    return "\n".join(L) + "\n"


def is_finite_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
