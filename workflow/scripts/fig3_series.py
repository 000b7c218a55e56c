"""Stage `fig3_series`: y_w11(t) of the first three approximations at the hunting speed (thin wrapper)."""
import numpy as np

from railhunt import stagerun
from railhunt.io import write_npz
from railhunt.multiscale import stage
from railhunt.stagelog import Watch

sm = snakemake  # noqa: F821
with stagerun.start(sm, "fig3_series") as st, Watch(st.log, sm.params.budget_s, stage="fig3_series") as watch:
    ser = stage.fig3_series(st.model(), st.p, dict(np.load(sm.input.modes)), dict(sm.params.settings), watch)
    st.log.info("max |y_w11| of the orders 1-3: %s m", [float(ser[f"max_abs_y_m_order{k}"]) for k in (1, 2, 3)])
    write_npz(sm.output.approx, **ser, param_hash=st.hash)
