"""The cross-check in words and tables: a report section (markdown lines), a TeX table, the standalone summary.

Everything is rendered from the ``crosscheck.json`` files of a run (:func:`collect`), so the main
report can include the section without running anything: ``markdown_section(collect(run_dir))``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

FILE = "crosscheck.json"


def collect(run_dir: Path | str, combos) -> dict:
    """``{(case, creep): crosscheck.json}`` for the combinations of a run that have one."""
    out = {}
    for case, creep in combos:
        p = Path(run_dir) / case / creep / FILE
        if p.exists():
            out[(case, creep)] = json.loads(p.read_text())
    return out


def _f(v, fmt: str = "{:.2f}") -> str:
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else fmt.format(v)


def _ok(flag) -> str:
    return "yes" if flag else "**no**"


def _widths(cc: dict) -> list[float]:
    return [w["width_m"] for w in cc["widths"]]


def _lowest_pair(wentry: dict):
    pairs = [p for p in wentry["folds"]["pairs"] if p.get("auto")]
    low = [p for p in pairs if p["railhunt"]["turn"] == "min"]
    return min(low or pairs, key=lambda p: p["railhunt"]["v_kmh"]) if (low or pairs) else None


def markdown_section(results: dict, level: int = 2) -> list[str]:
    """The report's cross-check section: Hopf points, folds at equal width, convergence in the width, time."""
    h = "#" * level
    if not results:
        return [f"{h} Cross-check against AUTO-07p", "", "Not run (`snakemake crosscheck`; needs `apt-get install "
                "auto-07p gfortran`).", ""]
    any_cc = next(iter(results.values()))
    tol = any_cc["tolerances"]
    st = any_cc["widths"][0]["auto_settings"]
    L = [f"{h} Cross-check against AUTO-07p", "",
         "The same 62-state model, printed as C from the same symbolic derivation, continued by AUTO-07p "
         f"(orthogonal collocation, NTST = {st['ntst']}, NCOL = {st['ncol']}, adaptive mesh, analytic Jacobian) "
         "and by railhunt (shooting with RK4, pseudo-arclength). Both solve the identical problem: the flange dead "
         "band blended over delta +- w (C^2, exact outside that interval, so the equilibrium and the Hopf point "
         "do not move). Tolerances: Hopf speed "
         f"{tol['hopf_kmh']} km/h and frequency {tol['hopf_hz']} Hz against the linear stage; folds {tol['fold_kmh']} "
         f"km/h and periods {tol['period_rel']} (relative) between the tools at equal width; Floquet stability "
         "identical at every compared point.", ""]
    L += [f"{h}# Hopf point", "",
          "| case | creep | AUTO (km/h) | linear stage (km/h) | difference (km/h) | AUTO (Hz) | linear stage (Hz) | "
          "difference (Hz) | within tolerance |", "|---|---|---|---|---|---|---|---|---|"]
    for (c, k), cc in results.items():
        x = cc["hopf"]
        L.append(f"| {c} | {k} | {_f(x.get('auto_v_kmh'), '{:.5f}')} | {_f(x['linear_v_kmh'], '{:.5f}')} | "
                 f"{_f(x.get('diff_kmh'), '{:+.1e}')} | {_f(x.get('auto_f_hz'), '{:.6f}')} | "
                 f"{_f(x['linear_f_hz'], '{:.6f}')} | {_f(x.get('diff_hz'), '{:+.1e}')} | {_ok(x['pass'])} |")
    L += ["", f"{h}# Folds and periods at equal smoothing width", "",
          "Lowest fold of cycles of each tool; the period difference is the largest over every AUTO point, "
          "against railhunt's cycle at the same speed; stability compares AUTO's Floquet verdict with railhunt's "
          "at every AUTO point away from a stability change and off railhunt's neutral family.", "",
          "| case | creep | width (m) | fold AUTO (km/h) | fold railhunt (km/h) | difference (km/h) | "
          "period at the fold (rel.) | periods along the branch (rel., points) | stability (points, disagreeing) | "
          "AUTO restarts | within tolerance |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for (c, k), cc in results.items():
        for w in cc["widths"]:
            p = _lowest_pair(w)
            pt = w["points"]
            ok = w["folds"]["pass"] and pt["pass"]
            L.append(f"| {c} | {k} | {w['width_m']:.0e} | {_f(p and p['auto']['v_kmh'], '{:.4f}')} | "
                     f"{_f(p and p['railhunt']['v_kmh'], '{:.4f}')} | {_f(p and p['diff_kmh'], '{:+.1e}')} | "
                     f"{_f(p and p['period_rel_diff'], '{:+.1e}')} | {_f(pt['max_period_rel_diff'], '{:+.1e}')} "
                     f"({pt['n_period_compared']}) | {pt['n_stability_compared']}, "
                     f"{len(pt['stability_disagreements'])} | {len(w['auto_restarts'])} | {_ok(ok)} |")
    ws = sorted({w for cc in results.values() for w in _widths(cc)}, reverse=True)
    L += ["", f"{h}# The fold as the smoothing vanishes", "",
          "AUTO's lowest fold at each width, the limit w -> 0 of the fit v(w) = v0 + a w^q through them, and "
          "railhunt's fold of the exact (unsmoothed) dead band from the `orbits` stage on the same branch (the one "
          "from the critical Hopf point); the last column is the exact v_nl, the lowest fold of every branch, "
          "with its branch where that is another one.", "",
          "| case | creep | " + " | ".join(f"w = {w:.0e} m" for w in ws) + " | limit (exponent q) | "
          "exact, same branch | limit - exact (km/h) | exact v_nl |",
          "|---|---|" + "---|" * len(ws) + "---|---|---|---|"]
    for (c, k), cc in results.items():
        cv = cc["convergence"]
        byw = {r["width_m"]: r for r in cv["rows"]}
        cells = [_f(byw.get(w, {}).get("auto_fold_kmh"), "{:.3f}") for w in ws]
        fit = cv.get("auto_fit")
        lim = f"{fit['limit_kmh']:.3f} ({fit['exponent']:.2f})" if fit else "- (needs 3 widths)"
        other = cv.get("exact_v_nl_branch") not in (None, "hopf")
        vnl = _f(cv.get("exact_v_nl_kmh")) + (f" ({cv['exact_v_nl_branch']} branch)" if other else "")
        L.append(f"| {c} | {k} | " + " | ".join(cells) + f" | {lim} | {_f(cv['exact_fold_kmh'])} | "
                 f"{_f(cv.get('auto_limit_minus_exact_kmh'), '{:+.3f}')} | {vnl} |")
    L += ["", f"{h}# Cost", "",
          "Both tools on the same branch (Hopf point to the stop speed, at the compared width), one after the other "
          "in one job: ratio AUTO / railhunt of the wall time and of the CPU time (the CPU ratio does not depend on "
          "the load of the machine).", "",
          "| case | creep | width (m) | AUTO points | railhunt points | wall-time ratio | CPU-time ratio |",
          "|---|---|---|---|---|---|---|"]
    for (c, k), cc in results.items():
        t = cc["timing"]
        L.append(f"| {c} | {k} | {t['width_m']:.0e} | {t['auto_points']} | {t['railhunt_points']} | "
                 f"{_f(t['wall_ratio'], '{:.1f}')} | {_f(t['cpu_ratio'], '{:.1f}')} |")
    failed = [(c, k, ch) for (c, k), cc in results.items() for ch in cc["checks"] if not ch["pass"]]
    L += ["", "All checks within tolerance." if not failed else "Checks outside tolerance (findings, see "
          "docs/crosscheck.md):", ""]
    for c, k, ch in failed:
        L.append(f"- Case {c}, {k}: {ch['item']} = {_f(ch['value'], '{:.3g}')} (tolerance {ch['tolerance']})")
    return L + [""] if failed else L


def tex_table(results: dict) -> str:
    """A TeX tabular of the cross-check: Hopf difference, folds at the compared width, limit, exact fold, cost."""
    L = [r"\begin{tabular}{llrrrrrr}", r"\hline",
         r"case & creep & $\Delta v_\mathrm{Hopf}$ & $w$ & fold AUTO & fold railhunt & AUTO, $w \to 0$ & exact \\",
         r" & & (km/h) & (m) & (km/h) & (km/h) & (km/h) & (km/h) \\", r"\hline"]
    for (c, k), cc in results.items():
        wcmp = min(cc["widths"], key=lambda w: abs(w["width_m"] - cc["compare_width_m"]))
        p = _lowest_pair(wcmp)
        fit = cc["convergence"].get("auto_fit")
        L.append(f"{c} & {k} & {_f(cc['hopf'].get('diff_kmh'), '{:+.1e}')} & {wcmp['width_m']:.0e} & "
                 f"{_f(p and p['auto']['v_kmh'], '{:.3f}')} & {_f(p and p['railhunt']['v_kmh'], '{:.3f}')} & "
                 f"{_f(fit and fit['limit_kmh'], '{:.2f}')} & {_f(cc['convergence']['exact_fold_kmh'])} \\\\")
    L += [r"\hline", r"\end{tabular}", ""]
    return "\n".join(L)


def article_tex(results: dict) -> str:
    """``crosscheck.tex`` of the article: the table in a float with its caption, or one sentence when the run
    does not include the cross-check (``crosscheck.report: false``)."""
    head = "% generated by railhunt.crosscheck.report: do not edit\n"
    if not results:
        return head + ("This run does not include the cross-check against AUTO-07p: run the target "
                       "\\texttt{crosscheck}, then set \\texttt{crosscheck.report} to true.\n")
    return head + ("\\begin{table}[htbp]\\centering\\small\n" + tex_table(results)
                   + "\\caption{railhunt against AUTO-07p on the same smoothed model: Hopf speed (AUTO minus the "
                   "linear stage), the lowest fold of cycles of both tools at the compared smoothing width $w$, "
                   "AUTO's fold extrapolated to $w \\to 0$ and railhunt's exact fold ($w = 0$) on the same branch, "
                   "the one from the critical Hopf point (the exact $v_{nl}$ can lie on another branch: report.md).}"
                   "\\label{tab:crosscheck}\n"
                   "\\end{table}\n")


def summary_markdown(results: dict, run: str) -> str:
    """``results/<run>/crosscheck.md``: the section as a document of its own."""
    lines = [f"# railhunt against AUTO-07p (run `{run}`)", ""] + markdown_section(results, level=1)[2:]
    return "\n".join(lines).rstrip() + "\n"
