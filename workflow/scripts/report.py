"""Stage `report`: report.md with every published number beside ours, and the paper's generated TeX."""
from pathlib import Path

from railhunt import report
from railhunt.io import atomic_write_text, read_json
from railhunt.stagelog import stage_log

sm = snakemake  # noqa: F821
run_dir = Path(sm.output.md).parent
with stage_log(sm.log[0], "report", run=run_dir.name):
    res = report.collect(run_dir, sm.params.cases, sm.params.creeps)
    sens = read_json(sm.input.sensitivity)
    rows = report.comparison_rows(res)
    t1 = res["per_case"].get(report.PAPER_TABLE1, {}).get("table1")
    nl = report.nonlinear_speeds(res)
    found = report.findings(res, sens, sm.params.parameters, nl=nl)
    prov = report.provenance_summary(sm.params.parameters)
    figs = [(f, f"figures/{f}.png") for f in sm.params.figures]
    text = report.render_markdown(res, rows, figs, prov, findings=found,
                                  sections=report.detail_sections(res, nl, t1, sens)[:-1])
    atomic_write_text(sm.output.md, text)
    macros = {"k_creep": f"{sm.params.parameters['k_creep']['value']:g}"}
    for r in nl:
        for key in ("orbits_kmh", "bisect_kmh", "ramp_kmh", "order1_kmh", "order2_kmh"):
            macros[f"vnl_{key}/{r['case']}/{r['creep']}"] = report._num(r[key])
    for (c, k), e in res["per_case"].items():
        if e.get("linear"):
            macros[f"f_hopf/{c}/{k}"] = f"{e['linear']['f_hopf_hz']:.4f}"
    atomic_write_text(sm.output.numbers, report.render_tex(res, rows, macros))
    atomic_write_text(sm.output.results, report.render_results_tex(res, nl, t1, [f for f in sm.params.figures if f.startswith("fig")]))
    atomic_write_text(sm.output.conclusions, report.render_conclusions_tex(found))
