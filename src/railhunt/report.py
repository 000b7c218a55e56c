"""The reproduction report: every number the paper states beside ours, findings, figures, provenance.

:func:`collect` parses a run's result files, given by name (the report rule's inputs; nothing else is read);
:mod:`railhunt.comparison` pairs them with :mod:`railhunt.published` and states the cause of each difference;
:func:`render_markdown` and :func:`render_tex` write ``report.md`` and ``numbers.tex``.
"""

from __future__ import annotations

import json
import math
import re
from collections import Counter
from collections.abc import Mapping
from pathlib import Path

from . import __version__, captions, comparison, published, runsummary, tables
from .article import tex_escape

PAPER_TABLE1 = published.TABLE1_CASE  # the case and creep law of the paper's Table 1
CASE_RESULTS = ("linear", "ramp", "orbits", "validation", "expansion", "approx_errors")  # <name>.json per case


# --------------------------------------------------------------------------- reading results
def _read_json(path: Path):
    return json.loads(Path(path).read_text())


def collect(files: Mapping[str, str | Path], run: str, cases=("I", "II"), creeps=("linear", "heuristic")) -> dict:
    """The result files of a run, parsed: ``{"per_case": {(case, creep): {name: data}}, "run": run}``.

    ``files`` maps input names to paths: ``<name>_<case>_<creep>`` for the names of :data:`CASE_RESULTS`,
    ``bif<k>_<case>_<creep>`` for ``bifurcation_order<k>.json`` and ``table1``; a file not named there is not
    read, so the report shows only what its rule declares.
    """
    out: dict = {"per_case": {}, "run": run}
    for case in cases:
        for creep in creeps:
            entry = {}
            for name in CASE_RESULTS:
                f = files.get(f"{name}_{case}_{creep}")
                if f is not None:
                    entry[name] = _read_json(f)
            for k in (1, 2, 3):
                f = files.get(f"bif{k}_{case}_{creep}")
                if f is not None:
                    entry[f"bifurcation_order{k}"] = _read_json(f)
            out["per_case"][(case, creep)] = entry
    if files.get("table1"):
        out["per_case"].setdefault(PAPER_TABLE1, {})["table1"] = tables.read_csv(files["table1"]).rows
    return out


def summary(results: dict) -> dict:
    """:func:`railhunt.runsummary.from_parsed` of collected results (the like-for-like numbers)."""
    names = {"linear": "linear", "bif1": "bifurcation_order1", "bif2": "bifurcation_order2", "orbits": "orbits",
             "ramp": "ramp", "validation": "validation"}
    parsed = {ck: {n: e.get(f) for n, f in names.items()} for ck, e in results["per_case"].items()}
    return runsummary.from_parsed(parsed, results["per_case"].get(PAPER_TABLE1, {}).get("table1"))


def provenance_summary(parameters: dict) -> dict:
    """Count of parameters per provenance tag and the non-paper values."""
    tags = Counter(e["source"] for e in parameters.values())
    chosen = {k: (e["value"], e["source"]) for k, e in parameters.items() if e["source"] != "paper"}
    return {"counts": dict(sorted(tags.items())), "not_from_paper": chosen}


# --------------------------------------------------------------------------- rendering
def render_markdown(results: dict, rows: list[comparison.Row], figures: list[tuple[str, str]], provenance: dict,
                    findings: list[str] = (), sections: list[str] = (), with_identified: bool = False) -> str:
    """``report.md``: the comparison table, findings, further ``sections`` (lines), the figures, provenance."""
    L = [f"# railhunt reproduction report: run `{results['run']}`", "",
         f"railhunt {__version__}. Kim & Seok (2010), J. Sound Vib. 329:4017-4039, reproduced with the 31-DOF model of "
         "`docs/model.md`; parameters not printed in the paper come from a textbook vehicle (`docs/parameters.md`, "
         "provenance below). The one calibrated value is `k_creep` (Case I, linear creep, at 377 km/h).", "",
         "## Published numbers beside ours", "",
         "Paper: the number as printed. railhunt (baseline): ours, like for like (the nonlinear critical speed is "
         "where the second approximation's stable flange-contact cycles begin: a fold, as in the paper, or a torus "
         "bifurcation, which the cause names; the exact one is in the cause and in the next sections). "
         "Difference: ours minus the paper's. "
         + ("Identified vehicles: the same number computed by the whole pipeline for each vehicle the identification "
            "found (fitted to the two linear-creep critical speeds only; every other number is a prediction), as "
            "median [smallest, largest] (n = how many runs have a value). " if with_identified else "")
         + "`-`: not computed in this run or no such number (the cause says which); `no such cycle`: none of our "
         "stable cycles at that speed lies within a factor 2 of the paper's amplitude; `not found`: that "
         "approximation has no stable cycle there.", ""]
    L += comparison.markdown(rows, with_identified)
    L += ["", "## Linear stability of all cases", "",
          "| case | creep | v_cr (km/h) | f_hopf (Hz) | shadow pair (1/s) | kappa |", "|---|---|---|---|---|---|"]
    for case, creep, lin in _per_case(results, "linear"):
        sp, ka = lin["shadow_pair"], lin["kappa"]
        L.append(f"| {case} | {creep} | {lin['v_cr_kmh']:.2f} | {lin['f_hopf_hz']:.4f} | "
                 f"{sp[0]:+.4f} {sp[1]:+.4f}i | {ka[0]:+.5f} {ka[1]:+.5f}i |")
    if findings:
        L += ["", "## Findings", ""] + [f"- {f}" for f in findings] + [""]
    L += list(sections)
    if figures:
        L += ["", "## Figures", ""]
        for name, rel in figures:
            title, text = captions.caption(name)
            L += [f"### {title}", "", f"![{title}]({rel})", "", text, ""]
    L += ["## Parameter provenance", "",
          "Tags: " + ", ".join(f"{k}: {v}" for k, v in provenance["counts"].items()) + ".", "",
          "| parameter | value | tag |", "|---|---|---|"]
    for k, (v, tag) in provenance["not_from_paper"].items():
        L.append(f"| `{k}` | {v} | {tag} |")
    return "\n".join(L) + "\n"


_DIGITS = ("zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine")


def _macro_name(key: str, prefix: str = "rh") -> str:
    """``v_cr/II/heuristic`` -> ``rhvcrIIheuristic``; digits become words and a decimal point ``p``
    (``table1/525.5/I/direct`` -> ``rhtableonefivetwofivepfiveIdirect``): TeX macro names are letters only."""
    spelled = "".join(_DIGITS[int(ch)] if ch.isdigit() else "p" if ch == "." else ch for ch in key)
    return prefix + re.sub(r"[^A-Za-z]", "", spelled)


def _tex_value(v, unit: str) -> str:
    """A macro's text: numbers in the table's units (lengths in mm), ``n/a`` where there is none."""
    if v is None:
        return "n/a"
    if unit == "m" and is_finite_number(v):
        return f"{v * 1e3:.3f}"
    return tex_escape(comparison._fmt(v, unit))


def render_tex(results: dict, rows: list[comparison.Row], extra: dict | None = None) -> str:
    """``numbers.tex``: one ``\\newcommand`` per number, so every number in the paper comes from results.

    ``\\rh<key>`` is ours, ``\\rhid<key>`` the identified vehicles' median (where there are identified runs).
    """
    L = ["% generated by railhunt.report: do not edit", f"\\newcommand{{\\rhRun}}{{{results['run']}}}",
         f"\\newcommand{{\\rhVersion}}{{{__version__}}}"]
    macros = {}
    for r in rows:
        macros[_macro_name(r.key)] = _tex_value(r.ours, r.unit)
        if r.identified is not None:
            macros[_macro_name(r.key, "rhid")] = _tex_value(r.identified.get("median"), r.unit)
    for k, v in (extra or {}).items():
        macros.setdefault(_macro_name(k), v)  # a published key already defines it
    L += [f"\\newcommand{{\\{name}}}{{{v}}}" for name, v in macros.items()]
    return "\n".join(L) + "\n"


def is_finite_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


# --------------------------------------------------------------------------- sections beyond the published table
def _g(d, *keys, default=None):
    for k in keys:
        if not isinstance(d, dict) or k not in d or d[k] is None:
            return default
        d = d[k]
    return d


def nonlinear_speeds(results: dict) -> list[dict]:
    """v_nl of every case and creep law by every method: orders 1-3, speed ramp, bisection, orbit folds."""
    rows = []
    for (case, creep), e in sorted(results["per_case"].items()):
        if not e:
            continue
        r = {"case": case, "creep": creep, "v_cr_kmh": _g(e, "linear", "v_cr_kmh")}
        for k in (1, 2, 3):
            r[f"order{k}_kmh"] = _g(e, f"bifurcation_order{k}", "v_nl_kmh")
            # its stable cycles begin at a torus bifurcation (a Hopf point of the modulation equations), not a fold
            r[f"order{k}_torus"] = _g(e, f"bifurcation_order{k}", "v_nl_kind") == "hopf"
        r["ramp_kmh"] = _g(e, "ramp", "v_nl_kmh")
        r["ramp_rate_kmh_per_s"] = _g(e, "ramp", "rate_kmh_per_s")
        r["ramp_halving_diff_kmh"] = _g(e, "ramp", "rate_halving_diff_kmh")
        r["bisect_kmh"] = _g(e, "ramp", "v_nl_bisect_kmh")
        r["orbits_kmh"] = _g(e, "orbits", "v_nl_kmh")
        rows.append(r)
    return rows


def _mm(v, missing: str) -> str:
    """A length in m as mm (3 decimals); ``missing`` for an empty or non-numeric cell."""
    try:
        return f"{float(v) * 1e3:.3f}"
    except (TypeError, ValueError):
        return missing


def _pct(v, fmt: str, missing: str) -> str:
    try:
        return fmt.format(float(v))
    except (TypeError, ValueError):
        return missing


def _per_case(results: dict, *keys):
    """(case, creep, value) for every case whose result has ``keys`` (sorted; cases without it skipped)."""
    for (case, creep), e in sorted(results["per_case"].items()):
        v = _g(e, *keys)
        if v:
            yield case, creep, v


def _num(v, fmt="{:.2f}"):
    return "-" if not is_finite_number(v) else fmt.format(v)


#: the mark of an approximation's v_nl where its stable cycles begin at a torus bifurcation, not a fold
TORUS_MARK = "T"


def vnl_cell(r: dict, k: int) -> str:
    """v_nl of order ``k`` in a row of :func:`nonlinear_speeds`, marked where it is a torus bifurcation."""
    return _num(r[f"order{k}_kmh"]) + (TORUS_MARK if r[f"order{k}_torus"] else "")


def render_nonlinear(rows: list[dict]) -> list[str]:
    L = ["## Nonlinear critical speed by every method", "",
         "The lowest speed at which a stable hunting cycle exists (km/h). Orders 1-3: where the lowest stable "
         "segment of flange-contact steady states of the modulation equations begins, at a fold (order 2 is the "
         "paper's definition) or at a Hopf point of the modulation equations (a torus bifurcation of the cycles); "
         "ramp: the speed at which the cycle collapses during a slow speed ramp down, and in "
         "brackets how much higher it collapses at half the rate (positive: the ramp lags the fold, less so when "
         "slower); bisection: the lowest speed at which the cycle survives at constant speed (the ramp's zero-rate "
         "limit); orbits: the fold of the exact periodic orbits of the full 62-state model. Last column: the second "
         f"approximation minus the exact fold. `{TORUS_MARK}`: the stable cycles of that approximation begin at a "
         "torus bifurcation, not a fold. `-`: that method was not run (order 3 left out by config/quick.yaml) "
         "or found no such point in its speed window (the stage's JSON says which).", "",
         "| case | creep | v_cr | order 1 | order 2 | order 3 | ramp (half rate: change) | bisection | orbits | "
         "order 2 - orbits |",
         "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        d = (r["order2_kmh"] - r["orbits_kmh"]
             if is_finite_number(r["order2_kmh"]) and is_finite_number(r["orbits_kmh"]) else None)
        half = -r["ramp_halving_diff_kmh"] if is_finite_number(r["ramp_halving_diff_kmh"]) else None
        L.append(f"| {r['case']} | {r['creep']} | {_num(r['v_cr_kmh'])} | {vnl_cell(r, 1)} | "
                 f"{vnl_cell(r, 2)} | {vnl_cell(r, 3)} | {_num(r['ramp_kmh'])} "
                 f"({_num(half, '{:+.2f}')}) | {_num(r['bisect_kmh'])} | {_num(r['orbits_kmh'], '{:.3f}')} | "
                 f"{_num(d, '{:+.2f}')} |")
    return L


def render_errors(results: dict) -> list[str]:
    L = ["## Where each approximation holds: y_max against the exact cycles", "",
         "Every stable exact cycle (periodic orbits of the full model) against the stable steady state of each "
         "approximation at the same speed with the nearest y_max (`approx_errors.csv`, figures `compare_*`).", "",
         "| case | creep | order | exact cycles | no stable counterpart | median abs. error | largest abs. error |",
         "|---|---|---|---|---|---|---|"]
    for case, creep, s in _per_case(results, "approx_errors", "summary"):
        for k, v in sorted(s.items()):
            L.append(f"| {case} | {creep} | {k[-1]} | {v['n']} | {v['not_found']} | "
                     f"{_num(v['median_abs_rel_error'], '{:.1%}')} | {_num(v['max_abs_rel_error'], '{:.1%}')} |")
    return L


def render_branches(results: dict) -> list[str]:
    L = ["## Branches of the second approximation", "",
         "Hopf point A: the criticality of the branch leaving the equilibrium at v_cr. `degenerate`: with linear creep "
         "the model is linear inside the flange clearance, so the cubic (first Lyapunov) coefficient vanishes and the "
         "branch leaves A vertically; where it bends once the flange is reached says whether the cycles below v_cr "
         "are there (to lower speeds: subcritical in effect). Special points: the folds B (the lowest fold "
         "on branch I where stable flange-contact cycles begin), C and D (on branch II), in km/h. Coexisting: the "
         "largest number of steady states at one speed at least `branches.fold_tol_kmh` below v_cr (nearer, the "
         "vertical segment at A only adds crossings of "
         "its rows' scatter about v_cr). Corners: located sign changes of dlam/ds where the branch does not turn "
         "(the fold row lies between its neighbours in speed, at a kink of the averaged flange terms); they get no "
         "label.", "",
         "| case | creep | branches | coexisting below v_cr (stable / unstable) | Hopf point A | special points "
         "| corners |",
         "|---|---|---|---|---|---|---|"]
    for case, creep, b in _per_case(results, "bifurcation_order2"):
        co = b.get("coexisting_below_v_cr") or {}
        hopf = "; ".join(f"{h['kind']} {h['v_kmh']:.2f} km/h: {h.get('criticality')}" for h in b.get("hopf_points", []))
        lab = ", ".join(f"{k} {v['v_kmh']:.1f}" for k, v in sorted(b.get("labels", {}).items()) if k != "A")
        corners = sum(d.get("kind") == "fold" and d.get("turning") is False for d in b.get("special_points", []))
        L.append(f"| {case} | {creep} | {b.get('n_branches')} | {co.get('total')} "
                 f"({co.get('stable')} / {co.get('unstable')}) | {hopf} | {lab} | {corners} |")
    return L


def render_series(results: dict) -> list[str]:
    L = ["## Where the expansion stops being asymptotic", "",
         "Median ratio of the size of each order's contribution to the amplitude rates to the previous order's, on "
         "the branch points of the second approximation (`series` of bifurcation_order2.json).", "",
         "| case | creep | order 2 / order 1 (no contact) | order 2 / order 1 (flange contact) | "
         "order 3 / order 2 (flange contact) |",
         "|---|---|---|---|---|"]
    for case, creep, s in _per_case(results, "bifurcation_order2", "series"):
        L.append(f"| {case} | {creep} | {_num(_g(s, 'order2_over_order1', 'median_without_contact'), '{:.3f}')} | "
                 f"{_num(_g(s, 'order2_over_order1', 'median_in_flange_contact'), '{:.2f}')} | "
                 f"{_num(_g(s, 'order3_over_order2', 'median_in_flange_contact'), '{:.2f}')} |")
    return L


def render_validation(results: dict) -> list[str]:
    L = ["## Predicted stability against direct integration", "",
         "Each branch point of the second approximation at the sampled speeds is reconstructed (Eq. 36a) and used as "
         "the initial state of a direct integration of the full model. Nearest-state criterion: the motion stays when "
         "its final first-harmonic modal amplitudes are nearer to the start than to any other predicted steady "
         "state at that speed or to the equilibrium; amplitude criterion: its wheelset amplitudes end within "
         "`stay_tol_rel` of the start's.", "",
         "| case | creep | points | held (nearest state) | stable held | unstable held | indistinguishable | "
         "held (amplitude criterion) |",
         "|---|---|---|---|---|---|---|---|"]
    for case, creep, s in _per_case(results, "validation", "stability"):
        L.append(f"| {case} | {creep} | {s['n_points']} | {_num(s['fraction_held'], '{:.0%}')} | "
                 f"{_num(s['fraction_held_stable'], '{:.0%}')} | {_num(s['fraction_held_unstable'], '{:.0%}')} | "
                 f"{s.get('n_indistinguishable', 0)} | {_num(s.get('fraction_held_amplitude_criterion'), '{:.0%}')} |")
    return L


def render_table1(rows: list[dict] | None) -> list[str]:
    if not rows:
        return []
    L = [f"## Table 1: maximum lateral displacement, Case {PAPER_TABLE1[0]}, {PAPER_TABLE1[1]} creep", "",
         "Every stable cycle of the first and second approximations at the paper's speeds and at the speeds that "
         "sit at the same relative place between our nonlinear and linear critical speeds; direct integration "
         "started on the second-order (else first-order) reconstruction. Errors relative to the direct "
         "integration. A row is one cycle: the two approximations' cycles are paired by their modal amplitudes and "
         "the phase between the two modes (in phase and in antiphase are different cycles).", "",
         "| speed | v (km/h) | cycle | direct integration (mm) | first approx. (mm) | error | second approx. (mm) | "
         "error |",
         "|---|---|---|---|---|---|---|---|"]

    mm = lambda v: _mm(v, "-")  # noqa: E731
    pct = lambda v, note: _pct(v, "{:+.1f} %", note or "-")  # noqa: E731
    for r in rows:
        L.append(f"| {r['speed']} | {float(r['v_kmh']):.2f} | {r['cycle']} | {mm(r['y_max_sim_m'])} "
                 f"({r['sim_status']}) | {mm(r['y_max_first_m'])} | {pct(r['err_first_pct'], r.get('note_first'))} | "
                 f"{mm(r['y_max_second_m'])} | {pct(r['err_second_pct'], r.get('note_second'))} |")
    return L


def render_sensitivity(sens: dict | None) -> list[str]:
    if not sens:
        return []
    L = ["## Which damping drives the difference between the cases", "",
         "Linear creep; each case damping of one case set to the other case's value, one at a time.", "",
         "| case | damping | value (N s/m) | v_cr (km/h) | change (km/h) |", "|---|---|---|---|---|"]
    for c, v in sens["base"].items():
        L.append(f"| {c} | (as configured) | | {v:.2f} | |")
    for s in sens["swapped"]:
        L.append(f"| {s['case']} | {s['key']} | {s['value']:.0f} (case {s['from_case']}) | {_num(s['v_cr_kmh'])} | "
                 f"{_num(s['change_kmh'], '{:+.2f}')} |")
    return L


#: (result name, JSON keys of its status, the status that means "found what it looked for")
STAGE_OUTCOMES = (("expansion", ("status",), "complete"), ("bifurcation_order1", ("status",), "found"),
                  ("bifurcation_order2", ("status",), "found"), ("bifurcation_order3", ("status",), "found"),
                  ("ramp", ("status",), "found"), ("orbits", ("status",), "found"),
                  ("validation", ("stability", "status"), "complete"))


def render_outcomes(results: dict) -> list[str]:
    """Every stage's ``status`` per case and creep law, and the ``reason`` of each that did not find its result
    (a number missing from a table above is explained here, never a silent gap)."""
    cols = [(name, keys, ok) for name, keys, ok in STAGE_OUTCOMES
            if any(name in e for e in results["per_case"].values())]
    L = ["## Stage outcomes", "",
         "`status` of each stage's result file (" + ", ".join(f"{n}: {ok}" for n, _, ok in cols) + " when it found "
         "what it looked for).", "",
         "| case | creep | " + " | ".join(n.replace("bifurcation_", "branches ") for n, _, _ in cols) + " |",
         "|---|---|" + "---|" * len(cols)]
    notes = []
    for (case, creep), e in sorted(results["per_case"].items()):
        cells = []
        for name, keys, ok in cols:
            st = _g(e, name, *keys)
            cells.append("-" if name not in e else st or "(no status)")
            if name in e and st != ok:
                reason = _g(e, name, *keys[:-1], "reason") if len(keys) > 1 else _g(e, name, "reason")
                notes.append(f"- Case {case}, {creep} creep, {name}: **{st or 'no status'}**: "
                             f"{reason or 'written before stages stated their outcome'}")
        L.append(f"| {case} | {creep} | " + " | ".join(cells) + " |")
    L += [""] + (notes or ["Every stage found what it looked for."])
    return L


def detail_sections(results: dict, nl: list[dict], table1_rows: list[dict] | None, sens: dict | None) -> list[str]:
    """The report's tables after the findings: critical speeds by method, errors, branches, series, validation,
    Table 1, sensitivity, stage outcomes (each followed by a blank line)."""
    L = []
    for part in (render_nonlinear(nl), render_errors(results), render_branches(results), render_series(results),
                 render_validation(results), render_table1(table1_rows), render_sensitivity(sens),
                 render_outcomes(results)):
        L += part + [""]
    return L


def findings(results: dict, sens: dict | None, parameters: dict | None = None, nl: list[dict] | None = None
             ) -> list[str]:
    """Statements computed from the results (each cites its numbers); ``nl``: :func:`nonlinear_speeds`, if at hand."""
    out = []
    pc = results["per_case"]
    lin = {k: _g(e, "linear", "v_cr_kmh") for k, e in pc.items()}
    sat = ((sens or {}).get("saturation_at_rest") or {}).get("I")
    if sat and is_finite_number(lin.get(("I", "heuristic"))) and is_finite_number(lin.get(("I", "linear"))):
        a, eq = sat["alpha"], sat["v_cr_linear_scaled_kmh"]
        out.append(f"Case I with heuristic creep hunts at {lin[('I', 'heuristic')]:.2f} km/h against the paper's "
                   "376: at rest the spin creep of the coned wheels already saturates the creep forces "
                   f"(alpha = {a:.4f}, every creep coefficient {100 * (1 - a):.2f} % lower); linear creep with "
                   f"k_creep * alpha hunts at {eq:.2f} km/h, so the saturation at rest accounts for "
                   f"{lin[('I', 'linear')] - eq:.2f} of the {lin[('I', 'linear')] - lin[('I', 'heuristic')]:.2f} km/h "
                   "between the two laws.")
    if sens and len(sens["base"]) >= 2:
        base = sens["base"]
        for c in base:
            sw = [s for s in sens["swapped"] if s["case"] == c and is_finite_number(s["change_kmh"])]
            if sw:
                top = max(sw, key=lambda s: abs(s["change_kmh"]))
                out.append(f"Case {c}: v_cr = {base[c]:.2f} km/h; of the case dampings, {top['key']} moves it most: "
                           f"set to case {top['from_case']}'s {top['value']:.0f} N s/m it becomes "
                           f"{top['v_cr_kmh']:.2f} km/h ({top['change_kmh']:+.1f}).")
    nl = nonlinear_speeds(results) if nl is None else nl
    d_ob = [r["bisect_kmh"] - r["orbits_kmh"] for r in nl
            if is_finite_number(r["bisect_kmh"]) and is_finite_number(r["orbits_kmh"])]
    if d_ob:
        out.append(f"The exact orbit folds and the constant-speed bisection of direct integration agree to within "
                   f"{max(map(abs, d_ob)):.2f} km/h in all {len(d_ob)} case/creep combinations.")
    lag = [(r["orbits_kmh"] - r["ramp_kmh"], r["ramp_halving_diff_kmh"], r["ramp_rate_kmh_per_s"]) for r in nl
           if is_finite_number(r["ramp_kmh"]) and is_finite_number(r["orbits_kmh"])]
    if lag:
        half = [-h for _, h, _ in lag if is_finite_number(h)]
        s = (f"The speed ramp ({lag[0][2]:g} km/h/s) collapses {min(x for x, _, _ in lag):.2f}-"
             f"{max(x for x, _, _ in lag):.2f} km/h below the exact fold: the decaying cycle needs time to leave it, "
             "so the ramp's speed lags the fold")
        if half:
            s += (f"; at half the rate the collapse comes {min(half):.2f}-{max(half):.2f} km/h closer, a lag that "
                  "shrinks with the rate and vanishes in the constant-speed limit (the bisection)")
        out.append(s + ".")
    d2 = [(r["case"], r["creep"], r["order2_kmh"] - r["orbits_kmh"]) for r in nl
          if is_finite_number(r["order2_kmh"]) and is_finite_number(r["orbits_kmh"])]
    if d2:
        out.append("The second approximation's nonlinear critical speed differs from the exact one by "
                   + ", ".join(f"{d:+.1f} km/h (Case {c}, {k})" for c, k, d in d2) + ".")
    ser = [(c, k, _g(e, "bifurcation_order2", "series", "order2_over_order1", "median_in_flange_contact"),
            _g(e, "bifurcation_order2", "series", "order2_over_order1", "median_without_contact"))
           for (c, k), e in sorted(pc.items())]
    ser = [s for s in ser if is_finite_number(s[2])]
    if ser:
        out.append("On flange-contact branches the second-order correction of the amplitude rates is "
                   f"{min(s[2] for s in ser):.0%}-{max(s[2] for s in ser):.0%} of the first-order one (median), "
                   f"against {min(s[3] for s in ser if is_finite_number(s[3])):.1%}-"
                   f"{max(s[3] for s in ser if is_finite_number(s[3])):.1%} "
                   "without contact: the expansion is not asymptotic in flange contact, where the stiff flange "
                   + (f"(K_ry = {float(parameters['K_ry']['value']) / 1e6:.3g} MN/m) " if parameters else "")
                   + "dominates.")
    t1 = pc.get(PAPER_TABLE1, {}).get("table1") or []
    paper_rows = [r for r in t1 if r["speed"].startswith("paper")]
    if paper_rows:
        e2 = [float(r["err_second_pct"]) for r in paper_rows if r["err_second_pct"] not in ("", None)]
        found = {k: sum(r[f"y_max_{k}_m"] not in ("", None) for r in paper_rows) for k in ("first", "second")}
        n = len(paper_rows)
        say = {k: "all" if found[k] == n else "none" if found[k] == 0 else f"{found[k]} of them" for k in found}
        case, creep = PAPER_TABLE1
        speeds = " and ".join(f"{v:g}" for v in published.TABLE1_SPEEDS)
        if not any(found.values()):
            what = "neither approximation finds any of them."
        else:
            err = "" if not e2 else f"{e2[0]:+.1f} %" if len(set(e2)) == 1 else f"{min(e2):+.1f} to {max(e2):+.1f} %"
            what = (f"the first approximation finds {say['first']}, the second {say['second']}"
                    + (f", with errors of {err} against direct integration." if err else "."))
        out.append(f"Table 1 (Case {case}, {creep} creep) at {speeds} km/h: {n} stable cycles; {what}")
    return out
