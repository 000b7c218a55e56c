"""Stage `report`: report.md with every published number beside ours, and the article's generated TeX."""

from railhunt import article, comparison, cost, published, report, variants_table
from railhunt.crosscheck import report as cc_report
from railhunt.identify import render as id_render
from railhunt.io import atomic_write_text, read_json
from railhunt.stagelog import stage_log

sm = snakemake  # noqa: F821
run = sm.wildcards.run
tex = dict(zip(article.SOURCES, sm.output.tex))
files = {k: v for k, v in sm.input.items() if k != "code"}
with stage_log(sm.log[0], "report", run=run):
    res = report.collect(files, run, sm.params.cases, sm.params.creeps)
    sens = read_json(sm.input.sensitivity)
    ident = read_json(files["identify"]) if "identify" in files else None
    vnl = {f"{c}/{k}": read_json(files[f"vnlsens_{c}_{k}"]) for c in sm.params.cases for k in sm.params.creeps
           if f"vnlsens_{c}_{k}" in files}
    ids = {n: read_json(files[f"idsummary_{n}"]) for n in sm.params.id_runs}
    cc = {(c, k): read_json(files[f"crosscheck_{c}_{k}"]) for c, k in sm.params.crosscheck}
    evidence = comparison.Evidence(sensitivity=sens, vnl_sensitivity=vnl, identify=ident,
                                   k_creep=float(sm.params.parameters["k_creep"]["value"]))
    rows = comparison.rows(report.summary(res), ids, evidence, targets=sm.params.targets)
    t1 = res["per_case"].get(report.PAPER_TABLE1, {}).get("table1")
    nl = report.nonlinear_speeds(res)
    found = report.findings(res, sens, sm.params.parameters, nl=nl)
    cost_rows, cost_shared = cost.collect(files, sm.params.cases, sm.params.creeps, sm.params.orders, cc)
    cost_found = cost.finding(cost_rows)
    found += [cost_found] if cost_found else []
    prov = report.provenance_summary(sm.params.parameters)
    figs = [(f, f"figures/{f}.png") for f in sm.params.figures]
    sections = report.detail_sections(res, nl, t1, sens)[:-1] + [""] + cost.render_markdown(cost_rows, cost_shared)
    if cc:
        sections += [""] + cc_report.markdown_section(cc)
    if "variants" in files:
        sections += [""] + variants_table.render_markdown(read_json(files["variants"]))
    if ident is not None:
        sections = id_render.markdown(ident, vnl, list(sm.params.id_runs)) + [""] + sections
        found.append(id_render.summary(ident))  # the section below lists its findings one by one
    text = report.render_markdown(res, rows, figs, prov, findings=found, sections=sections,
                                  with_identified=bool(ids))
    atomic_write_text(sm.output.md, text)
    macros = {"k_creep": f"{sm.params.parameters['k_creep']['value']:g}"}
    for r in nl:
        for key in ("orbits_kmh", "bisect_kmh", "ramp_kmh", "order1_kmh", "order2_kmh"):
            macros[f"vnl_{key}/{r['case']}/{r['creep']}"] = report._num(r[key])
    for (c, k), e in res["per_case"].items():
        if e.get("linear"):
            macros[f"f_hopf/{c}/{k}"] = f"{e['linear']['f_hopf_hz']:.4f}"
    macros.update(article.text_numbers(res, nl, published.PUBLISHED, cost.summary(cost_rows), sm.params.parameters,
                                       sens, t1, cost.verdict(cost_rows)))
    macros.update(article.settings_numbers(sm.params.settings, sm.params.parameters, res))
    atomic_write_text(tex["numbers"], report.render_tex(res, rows, macros))
    atomic_write_text(tex["comparison"], comparison.tex(rows, with_identified=bool(ids)))
    atomic_write_text(tex["identification"], id_render.tex(ident, vnl, list(sm.params.id_runs)) if ident
                      else id_render.tex_none())
    atomic_write_text(tex["crosscheck"], cc_report.article_tex(cc))
    atomic_write_text(tex["parameters"], article.parameters_tex(sm.params.parameters, sm.params.case_params))
    atomic_write_text(tex["nonlinear"], article.nonlinear_tex(nl))
    atomic_write_text(tex["table1"], article.table1_tex(t1))
    atomic_write_text(tex["cost"], cost.render_tex(cost_rows))
    atomic_write_text(tex["conclusions"], article.conclusions_tex(found))
