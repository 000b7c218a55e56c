"""Every number Kim & Seok (2010) state, as printed, with where they state it.

The one place for the paper's numbers: the report compares ours with them, the calibration and the
identification take their targets from here (by key), and the tests read them from here.

Keys are ``quantity/case/creep`` (e.g. ``v_cr/II/heuristic``) or ``table1/<speed>/<cycle>/<method>`` for
Table 1 (Case II, heuristic creep; amplitudes in m, errors in percent of the direct integration).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Published:
    key: str
    quantity: str
    value: float | int | str | None
    unit: str
    where: str


#: the case and creep law of the paper's Table 1
TABLE1_CASE = ("II", "heuristic")
#: the speeds of the paper's Table 1 (km/h) and the names of its two cycles (small, large amplitude)
TABLE1_SPEEDS = (525.5, 550.0)
TABLE1_CYCLES = ("I", "II")

_T1 = "Sec. 6.2, Table 1"


def _table1() -> tuple[Published, ...]:
    # (speed, cycle, method): value as printed; None = "could not be obtained using the first approximation"
    amp = {(525.5, "I", "direct"): 1.741e-3, (525.5, "I", "first"): 2.55e-3, (525.5, "I", "second"): 1.784e-3,
           (525.5, "II", "direct"): 1.06e-2, (525.5, "II", "first"): 1.062e-2, (525.5, "II", "second"): 1.039e-2,
           (550.0, "I", "direct"): 2.07e-3, (550.0, "I", "first"): "not obtained", (550.0, "I", "second"): 2.153e-3,
           (550.0, "II", "direct"): 1.08e-2, (550.0, "II", "first"): 1.07e-2, (550.0, "II", "second"): 1.062e-2}
    err = {(525.5, "I", "first"): 46, (525.5, "I", "second"): 2.4, (525.5, "II", "first"): 0.2,
           (525.5, "II", "second"): 2.0, (550.0, "I", "second"): 4.0, (550.0, "II", "first"): 0.5,
           (550.0, "II", "second"): 0.9}
    names = {"direct": "direct integration", "first": "first approximation", "second": "second approximation"}
    out = []
    for (v, cyc, m), val in amp.items():
        out.append(Published(f"table1/{v:g}/{cyc}/{m}", f"Table 1 at {v:g} km/h, cycle {cyc}: y_max, {names[m]}",
                             val, "m", _T1))
        if (v, cyc, m) in err:
            out.append(Published(f"table1/{v:g}/{cyc}/{m}_err", f"Table 1 at {v:g} km/h, cycle {cyc}: error of the "
                                 f"{names[m]}", err[(v, cyc, m)], "%", _T1))
    return tuple(out)


PUBLISHED: tuple[Published, ...] = (
    Published("v_cr/I/linear", "linear critical (hunting) speed, Case I, linear creep", 377, "km/h", "Sec. 6.1, 6.3"),
    Published("v_cr/I/heuristic", "linear critical speed, Case I, heuristic creep", 376, "km/h", "Sec. 6.1, 6.3"),
    Published("v_cr/II/linear", "linear critical speed, Case II, linear creep", 644, "km/h", "Sec. 6.3, Fig. 10(a)"),
    Published("v_cr/II/heuristic", "linear critical speed, Case II, heuristic creep", 641, "km/h",
              "Sec. 6.3, Fig. 10(b)"),
    Published("hopf/I/linear", "type of the Hopf bifurcation at v_cr (point A), Case I, linear creep", "subcritical",
              "", "Sec. 6.3, Fig. 8"),
    Published("v_nl/I/linear", "nonlinear critical speed (fold B, second approximation), Case I, linear creep", 367,
              "km/h", "Sec. 6.3, Fig. 8 (366 in the next paragraph)"),
    Published("v_nl/I/heuristic", "nonlinear critical speed, Case I, heuristic creep", 295, "km/h", "Sec. 6.3, Fig. 9"),
    Published("v_nl/II/linear", "nonlinear critical speed, Case II, linear creep", 627, "km/h", "Sec. 6.3, Fig. 10(a)"),
    Published("v_nl/II/heuristic", "nonlinear critical speed, Case II, heuristic creep", 480, "km/h",
              "Sec. 6.3, Fig. 10(b)"),
    Published("branches/I/linear", "number of branches, Case I, linear creep", 3, "", "Sec. 6.3, Fig. 8"),
    Published("branches/I/heuristic", "number of branches, Case I, heuristic creep", 3, "", "Sec. 6.3, Fig. 9"),
    Published("branches/II/linear", "number of branches, Case II, linear creep", 2, "", "Sec. 6.3, Fig. 10(a)"),
    Published("branches/II/heuristic", "number of branches, Case II, heuristic creep", 3, "", "Sec. 6.3, Fig. 10(b)"),
    Published("coexist/I/linear", "largest number of coexisting limit cycles below v_cr, Case I, linear creep", 8, "",
              "Sec. 6.3"),
    Published("coexist_stable/I/linear", "of which stable", 3, "", "Sec. 6.3"),
    Published("fundamental_db/I", "fundamental above the higher harmonics at the hunting speed", 30, "dB (at least)",
              "Sec. 6.1, Fig. 3"),
    Published("table1/err1_max", "Table 1: largest error of the first approximation", 46, "% (about)",
              "Sec. 6.2, Table 1"),
    Published("table1/err2_max", "Table 1: largest error of the second approximation", 4, "% (about)",
              "Sec. 6.2, Table 1"),
) + _table1()

BY_KEY: dict[str, Published] = {p.key: p for p in PUBLISHED}


def value(key: str):
    """The printed value of ``key``; ``KeyError`` names the known keys of that kind."""
    try:
        return BY_KEY[key].value
    except KeyError:
        kind = key.split("/", 1)[0]
        known = ", ".join(k for k in BY_KEY if k.startswith(kind + "/")) or ", ".join(BY_KEY)
        raise KeyError(f"{key!r} is not a published number; known: {known}") from None
