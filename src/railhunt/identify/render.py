"""The identification's section of the report (markdown) and of the paper (TeX)."""

from __future__ import annotations

import math
from collections.abc import Mapping

from ..article import tex_escape


def _g(x, fmt="{:.4g}"):
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else fmt.format(x)


def _value_fmt(v: float) -> str:
    return f"{v:.4g}"


def solutions_table(ident: Mapping, runs: list[str]) -> tuple[list[str], list[list[str]]]:
    """Header and rows: each free parameter's baseline, range, value in each run's vehicle, and identifiability."""
    sols = ident["solutions"][:len(runs)]
    idf = {d["parameter"]: d for d in ident["identifiability"]}
    head = ["parameter", "baseline", "range", *runs, "span of all solutions", "sensitivity (km/h per range)"]
    rows = []
    for f in ident["free"]:
        k = f["keys"][0]
        d = idf.get(f["name"], {})
        rows.append([f["name"], _value_fmt(f["baseline"]), f"{_value_fmt(f['range'][0])}-{_value_fmt(f['range'][1])}"
                     + (" (log)" if f["scale"] == "log" else ""), *(_value_fmt(s["values"][k]) for s in sols),
                     _g(d.get("span"), "{:.0%}"), _g(d.get("sensitivity"), "{:.0f}")])
    return head, rows


def sensitivity_rows(vnl: Mapping[str, Mapping], n: int = 5) -> tuple[list[str], list[list[str]]]:
    head = ["case", "creep", "baseline v_cr / v_nl (km/h)", "parameter", "d v_nl (km/h)", "d v_cr (km/h)"]
    rows = []
    for ck, vs in vnl.items():
        c, k = ck.split("/")
        b = vs["baseline"]
        for i, r in enumerate(vs["rows"][:n]):
            rows.append([c if i == 0 else "", k if i == 0 else "",
                         f"{_g(b.get('v_cr_kmh'), '{:.2f}')} / {_g(b.get('v_nl_kmh'), '{:.2f}')}" if i == 0 else "",
                         r["parameter"], _g(r["d_v_nl_kmh"], "{:+.1f}"), _g(r["d_v_cr_kmh"], "{:+.1f}")])
    return head, rows


def _wide(ident: Mapping) -> list[str]:
    """The free parameters that span more than half their range over the solutions."""
    return [d["parameter"] for d in ident["identifiability"] if d["span"] > 0.5]


def _verdict(wide: list[str]) -> str:
    """What the spread of two or more solutions says, given the parameters that span more than half their range."""
    return ("two critical speeds do not identify the vehicle" if wide else
            "every free parameter is pinned to within half its range")


_ONE_SOLUTION = "one solution says nothing about identifiability"


def _spread(p: Mapping) -> str:
    """A prediction's spread over the vehicles: median and range, or that there is one vehicle."""
    return "one vehicle" if p["n"] == 1 else f"median; {p['min']:.1f} to {p['max']:.1f} over the {p['n']} vehicles"


def findings(ident: Mapping, vnl: Mapping[str, Mapping]) -> list[str]:
    """Statements about the identification, each with its numbers."""
    out = []
    n = ident["n_distinct_verified"]
    free = ident["free"]
    fitted = f"({', '.join(f'{k} = {v:g}' for k, v in ident['targets'].items())} km/h)"
    if n == 1:
        out.append(f"1 vehicle inside the physical ranges reproduces both fitted speeds {fitted} to "
                   f"{ident.get('tol_kmh', 0.01):g} km/h; {_ONE_SOLUTION} (more starts, identify.n_starts, would "
                   "show the spread).")
    elif n:
        wide = _wide(ident)
        out.append(f"{n} distinct vehicles inside the physical ranges reproduce both fitted speeds {fitted} to "
                   f"{ident.get('tol_kmh', 0.01):g} km/h; {len(wide)} of the {len(free)} free parameters span more "
                   f"than half their range over them ({', '.join(wide) or 'none'}): {_verdict(wide)}.")
    for k, p in ident["predictions"].items():
        if p["n"]:
            out.append(f"Predicted, not fitted: {k} = {p['median']:.1f} km/h ({_spread(p)}) against the paper's "
                       f"{p['paper']}.")
    for ck, vs in vnl.items():
        top = [r for r in vs["rows"] if r["d_v_nl_kmh"] is not None][:3]
        if top:
            out.append(f"Case {ck}: v_nl moves most with " + ", ".join(
                f"{r['parameter']} ({r['d_v_nl_kmh']:+.1f} km/h per {100 * vs['step_of_range']:.0f} % of its range; "
                f"v_cr {r['d_v_cr_kmh']:+.1f})" for r in top) + ".")
    return out


def summary(ident: Mapping) -> str:
    """The identification in one statement for the report's findings (its section lists them one by one)."""
    n = ident["n_distinct_verified"]
    if not n:
        return ("The identification (next section) found no vehicle inside the physical ranges that reproduces both "
                "fitted speeds.")
    said = (f"1 vehicle reproduces both fitted speeds ({_ONE_SOLUTION})" if n == 1
            else f"{n} distinct vehicles reproduce both fitted speeds: {_verdict(_wide(ident))}")
    pred = [f"{k} = {p['median']:.1f} km/h ({_spread(p) + '; ' if n > 1 else ''}paper {p['paper']})"
            for k, p in ident["predictions"].items() if p["n"]]
    predict = "it predicts" if n == 1 else "they predict"
    return f"The identification (next section): {said}" + (f"; not fitted, {predict} " + " and ".join(pred)
                                                           if pred else "") + "."


def markdown(ident: Mapping, vnl: Mapping[str, Mapping], runs: list[str]) -> list[str]:
    """The report section: fit, solutions of the runs, identifiability, predictions, v_nl sensitivity."""
    L = ["## Which vehicle did the paper compute? The identification", "",
         f"The unprinted parameters ({len(ident['free'])} groups, ranges and sources in `docs/parameters.md`) fitted "
         f"to the paper's two linear-creep critical speeds only ({', '.join(ident['targets'])}); multi-start bounded "
         f"least squares (scipy's dogbox) from {ident['n_starts']} starts (the baseline and a scrambled Sobol' "
         f"sequence): {ident['n_converged']} converged, {ident['n_distinct_verified']} distinct "
         f"solution{'' if ident['n_distinct_verified'] == 1 else 's'} confirmed by the linear stage itself "
         f"(`{ident.get('status')}`{': ' + ident['reason'] if ident.get('reason') else ''}). "
         + (f"The runs {', '.join(runs)} are the solution nearest the textbook baseline, then the most different "
            "ones; each went through the whole pipeline (`config/identified/<run>.yaml`)." if runs else
            "No frozen solution is run through the pipeline here (`identify.runs` is empty)."), ""]
    L += [f"- {s}" for s in findings(ident, vnl)] + [""]
    head, rows = solutions_table(ident, runs)
    L += ["Span: how much of its range a parameter covers over all solutions (100 %: anything goes); sensitivity: "
          "the largest change of a fitted speed over the whole range (local, median over solutions).", "",
          "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    L += ["| " + " | ".join(r) + " |" for r in rows]
    fr = ident.get("frozen") or {}
    if fr:
        L += ["", "Frozen vehicles (`config/identified/`) against this fit: " + "; ".join(
            f"{n}: targets {'reproduced' if f['reproduces_targets'] else 'NOT reproduced'}, RMS distance "
            f"{_g(f['distance_to_nearest'], '{:.3f}')} to solution {f['nearest_solution_rank']}"
            for n, f in fr.items()) + "."]
        edits = frozen_edits(fr)
        L += [edits] if edits else []
    if vnl:
        head, rows = sensitivity_rows(vnl)
        L += ["", "### Which unprinted parameter moves the nonlinear critical speed", "",
              "One at a time at the baseline vehicle: each parameter moved by a tenth of its range; v_nl by the "
              "constant-speed bisection of direct integration.", "",
              "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        L += ["| " + " | ".join(r) + " |" for r in rows]
    return L


def frozen_edits(frozen: Mapping) -> str:
    """The config values that differ from those the frozen vehicles were fitted with: one sentence, or ''."""
    diffs: dict[tuple, list[str]] = {}
    for n, f in frozen.items():
        for d in f.get("differs_from_config", []):
            diffs.setdefault((d["key"], d["frozen"], d["config"]), []).append(n)
    if not diffs:
        return ""
    each = [f"{k} = {_g(a, '{:.6g}')} in {', '.join(ns)} (the config: {_g(b, '{:.6g}')})"
            for (k, a, b), ns in diffs.items()]
    return ("The identified vehicles keep the values they were fitted with, which the config now has otherwise: "
            + "; ".join(each) + ". The fit above is the config's; to run its solutions, freeze them again "
            "(`docs/parameters.md`).")


_tex = tex_escape


def tex(ident: Mapping, vnl: Mapping[str, Mapping], runs: list[str]) -> str:
    """``identification.tex``: the solutions table, the findings and the v_nl sensitivity table."""
    head, rows = solutions_table(ident, runs)
    L = ["% generated by railhunt.identify.render: do not edit",
         "\\begin{table}[htbp]\\centering\\scriptsize",
         "\\resizebox{\\linewidth}{!}{\\begin{tabular}{l" + "r" * (len(head) - 1) + "}\\toprule",
         " & ".join(_tex(h) for h in head) + "\\\\\\midrule"]
    L += [" & ".join(_tex(c) for c in r) + "\\\\" for r in rows]
    L += ["\\bottomrule\\end{tabular}}",
          "\\caption{Identified vehicles: the free parameters of the runs " + _tex(", ".join(runs)) + ", the span of "
          "every solution over each range and the largest sensitivity of the fitted speeds (km/h per range).}",
          "\\label{tab:identified}\\end{table}", "\\begin{itemize}"]
    L += [f"\\item {_tex(s)}" for s in findings(ident, vnl)]
    L += ["\\end{itemize}"]
    if vnl:
        head, rows = sensitivity_rows(vnl)
        L += ["\\begin{table}[htbp]\\centering\\small", "\\begin{tabular}{lllrrr}\\toprule",
              " & ".join(_tex(h) for h in head) + "\\\\\\midrule"]
        L += [" & ".join(_tex(c) for c in r) + "\\\\" for r in rows]
        L += ["\\bottomrule\\end{tabular}",
              "\\caption{The unprinted parameters that move the nonlinear critical speed most (bisection of direct "
              "integration), each moved by a tenth of its range at the baseline vehicle.}",
              "\\label{tab:vnlsens}\\end{table}"]
    return "\n".join(L) + "\n"


def tex_none() -> str:
    """``identification.tex`` of a run without an identification (``identify.report: false``)."""
    return ("% generated by railhunt.identify.render: do not edit\n"
            "This run carries no identification of the original's vehicle (\\texttt{identify.report: false}): every "
            "parameter that the original does not print is the project's baseline (Section~\\ref{sec:deviations}).\n")
