"""The model variants table: gather the variants' linear, orbits and high-conicity results, render (thin wrapper)."""
from railhunt import variants_table
from railhunt.io import atomic_write_text, read_json, write_json
from railhunt.stagelog import stage_log

sm = snakemake  # noqa: F821
with stage_log(sm.log[0], "variants_table") as log:
    # input names are <variant>__<case>__<creep>__<stage>
    results = {k.replace("__", "/"): read_json(v) for k, v in sm.input.items() if k != "code"}
    table = variants_table.gather(results, sm.params.names, sm.params.high_conicity, sm.params.cases,
                                  sm.params.creeps, sm.params.labels, sm.params.options)
    write_json(sm.output.json, table)
    atomic_write_text(sm.output.md, "\n".join(variants_table.render_markdown(table)) + "\n")
    atomic_write_text(sm.output.tex, variants_table.render_tex(table))
    log.info("%d variant rows, %d high-conicity rows", len(table["rows"]), len(table["high_conicity"]))
