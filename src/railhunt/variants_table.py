"""The model variants table: gathered from the variants' results, rendered as markdown lines and a TeX table.

:func:`gather` turns the per-job JSON results into one plain dict (``rows``: one per variant, case and creep
law; ``high_conicity``: one per variant, case, creep law and conicity); :func:`render_markdown` and
:func:`render_tex` render it. The report includes them as they are.
"""

from __future__ import annotations

import math

from .article import tex_escape

BASELINE = "baseline"


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def gather(results: dict, names, hc_names, cases, creeps, labels: dict, options: dict) -> dict:
    """One dict of the table from ``results["<variant>/<case>/<creep>/<stage>"]`` (the stages' JSON).

    Differences are taken against the baseline row of the same case and creep law.
    """
    rows = []
    for n in names:
        for c in cases:
            for k in creeps:
                lin = results[f"{n}/{c}/{k}/linear"]
                orb = results[f"{n}/{c}/{k}/orbits"]
                rows.append({"variant": n, "label": labels[n], "options": options[n], "case": c, "creep": k,
                             "v_cr_kmh": lin.get("v_cr_kmh"), "f_hopf_hz": lin.get("f_hopf_hz"),
                             "v_nl_orbits_kmh": orb.get("v_nl_kmh")})
    base = {(r["case"], r["creep"]): r for r in rows if r["variant"] == BASELINE}
    for r in rows:
        b = base[(r["case"], r["creep"])]
        for key in ("v_cr_kmh", "f_hopf_hz", "v_nl_orbits_kmh"):
            r[f"d_{key}"] = r[key] - b[key] if _finite(r[key]) and _finite(b[key]) else None
    hc = []
    for n in hc_names:
        for c in cases:
            for k in creeps:
                for row in results[f"{n}/{c}/{k}/high_conicity"]["rows"]:
                    hc.append({"variant": n, "label": labels.get(n, n), "case": c, "creep": k, **row})
    return {"rows": rows, "high_conicity": hc, "cases": list(cases), "creeps": list(creeps),
            "names": list(names), "high_conicity_names": list(hc_names), "labels": dict(labels)}


def _cell(v, d, fmt: str, dfmt: str) -> str:
    if not _finite(v):
        return "-"
    s = fmt.format(v)
    return s if d is None or not _finite(d) else f"{s} ({dfmt.format(d)})"


def _speed(r, key, d=True):
    return _cell(r[key], r[f"d_{key}"] if d and r["variant"] != BASELINE else None, "{:.2f}", "{:+.2f}")


def _freq(r):
    return _cell(r["f_hopf_hz"], r["d_f_hopf_hz"] if r["variant"] != BASELINE else None, "{:.3f}", "{:+.3f}")


def _by(table: dict):
    """Rows keyed by (variant, case, creep)."""
    return {(r["variant"], r["case"], r["creep"]): r for r in table["rows"]}


def _speed_rows(table: dict):
    """(first row, cells) per variant and case: v_cr, f_Hopf, v_nl of each creep law."""
    by = _by(table)
    for n in table["names"]:
        for c in table["cases"]:
            cells = []
            for k in table["creeps"]:
                r = by[(n, c, k)]
                cells += [_speed(r, "v_cr_kmh"), _freq(r), _speed(r, "v_nl_orbits_kmh")]
            yield by[(n, c, table["creeps"][0])], cells


def _hc_cells(table: dict):
    """(case, creep, conicity) -> {variant: row} of the high-conicity check."""
    out: dict = {}
    for r in table["high_conicity"]:
        out.setdefault((r["case"], r["creep"], r["conicity"]), {})[r["variant"]] = r
    return out


def render_markdown(table: dict) -> list[str]:
    """The variants section as markdown lines."""
    creeps = table["creeps"]
    head = "| variant | switches | case | " + " | ".join(
        f"v_cr {k} | f_Hopf {k} (Hz) | v_nl orbits {k}" for k in creeps) + " |"
    L = ["## Model variants", "",
         "Each switch of the model alone and all together (docs/model.md, \"Model variants\"): linear critical "
         "speed v_cr (km/h), Hopf frequency and the exact nonlinear critical speed (the lowest fold of the periodic "
         "orbits of the full model, km/h); in parentheses the change from the baseline of the same case and creep "
         "law.", "", head, "|" + "---|" * (3 + 3 * len(creeps))]
    for r0, cells in _speed_rows(table):
        L.append(f"| {r0['label']} | {r0['options']} | {r0['case']} | " + " | ".join(cells) + " |")
    hc = _hc_cells(table)
    names = table["high_conicity_names"]
    L += ["", "High conicity: the largest real part (1/s) of the eigenvalues of the wheel-rail contact modes (50 Hz "
          "and above) over the speed grid, with the frequency (Hz) and speed (km/h) where it occurs; a positive "
          "value is an instability of these ~190 Hz modes. In brackets the largest real part of all eigenvalues "
          "over the same grid.", "",
          "| case | creep | conicity | " + " | ".join(table["labels"].get(n, n) for n in names) + " |",
          "|" + "---|" * (3 + len(names))]
    for (c, k, lam), cells in hc.items():
        L.append(f"| {c} | {k} | {lam:g} | " + " | ".join(_hc_md(cells[n]) if n in cells else "-" for n in names)
                 + " |")
    return L


def _hc_md(r: dict) -> str:
    all_modes = r.get("max_re_all_per_s")
    tail = f" [{all_modes:+.2f}]" if _finite(all_modes) else ""
    return f"{r['max_re_per_s']:+.3f} ({r['freq_hz']:.0f} Hz, {r['v_kmh']:.0f} km/h){tail}"


_tex = tex_escape


def render_tex(table: dict) -> str:
    """The variants tables as TeX (booktabs), every number from the results."""
    creeps = table["creeps"]
    L = ["% generated by railhunt.variants_table: do not edit", "\\begin{table}[h]\\centering\\small",
         "\\begin{tabular}{ll" + "rrr" * len(creeps) + "}\\toprule",
         " & & " + " & ".join(f"\\multicolumn{{3}}{{c}}{{{k} creep}}" for k in creeps) + "\\\\",
         "variant & case & " + " & ".join("$v_{cr}$ & $f_\\mathrm{Hopf}$ & $v_{nl}$" for _ in creeps) + "\\\\\\midrule"]
    for r0, cells in _speed_rows(table):
        L.append(f"{_tex(r0['label'])} & {r0['case']} & " + " & ".join(cells) + "\\\\")
    L += ["\\bottomrule\\end{tabular}",
          "\\caption{Model variants: linear critical speed $v_{cr}$ (km/h), Hopf frequency (Hz) and exact nonlinear "
          "critical speed $v_{nl}$ (lowest fold of the periodic orbits, km/h); in parentheses the change from the "
          "baseline.}", "\\end{table}"]
    names = table["high_conicity_names"]
    L += ["\\begin{table}[h]\\centering\\small", "\\begin{tabular}{llr" + "r" * len(names) + "}\\toprule",
          "case & creep & conicity & " + " & ".join(_tex(table["labels"].get(n, n)) for n in names) + "\\\\\\midrule"]
    for (c, k, lam), cells in _hc_cells(table).items():
        L.append(f"{c} & {k} & {lam:g} & " + " & ".join(
            f"${cells[n]['max_re_per_s']:+.3f}$" if n in cells else "--" for n in names) + "\\\\")
    L += ["\\bottomrule\\end{tabular}",
          "\\caption{Largest real part (1/s) of the eigenvalues of the wheel-rail contact modes (50~Hz and above) "
          "over the speed grid at high conicity: positive values are unstable contact modes.}", "\\end{table}"]
    return "\n".join(L) + "\n"
