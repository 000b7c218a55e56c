"""Figure captions: what is plotted, which figure of the paper it redraws, and what to look for.

The one place for them: the report (markdown) and the paper (TeX) both take their captions from here.
Keys are figure names (``fig08``) or name prefixes with a case and creep law appended (``rootlocus_I_linear``).
"""

from __future__ import annotations

#: figure name (or prefix) -> (title, caption)
CAPTIONS: dict[str, tuple[str, str]] = {
    "fig03": ("Fig. 3: spectra of the approximations",
              "Amplitude spectra (dB) of the lateral displacement y_w11 of the leading wheelset at the hunting speed, "
              "from the first, second and third approximations and from direct integration (Case I; linear creep "
              "left, heuristic right). Redraws the paper's Fig. 3. Look for the fundamental at the Hopf frequency and "
              "the higher harmonics that the higher orders add; the paper states the fundamental is at least 30 dB "
              "above them."),
    "fig04": ("Fig. 4: limit cycles at the hunting speed",
              "Phase portraits (y_w11 in mm, dy_w11/dt in mm/s) of the hunting cycle reached by direct integration at "
              "the linear critical speed, linear and heuristic creep (Case I). Redraws the paper's Fig. 4. Look for "
              "the flattening where the flange is reached (|y| > flange clearance)."),
    "fig05": ("Fig. 5: integrations from stable steady states",
              "Direct integrations of the full model started on three stable steady states of the second "
              "approximation (Case II, heuristic creep): start (circle) and end (triangle) of the trajectory. "
              "Redraws the paper's Fig. 5. Look for the trajectory staying on the predicted cycle."),
    "fig06": ("Fig. 6: integrations from unstable steady states",
              "As Fig. 5, from three unstable steady states. Redraws the paper's Fig. 6. Look for the trajectory "
              "leaving the predicted cycle for another attractor."),
    "fig07": ("Fig. 7: steady amplitudes and phase difference",
              "Steady states of the second approximation over 250-750 km/h, Case I: modal amplitudes a1, a2 and the "
              "phase difference theta-hat, linear and heuristic creep; solid stable, dashed unstable. Redraws the "
              "paper's Fig. 7. Look for the branches and where their stability changes."),
    "fig08": ("Fig. 8: bifurcation diagram, Case I, linear creep",
              "Largest y_w11 of the steady states of the second approximation against speed, Case I with linear "
              "creep; solid stable, dashed unstable; A the Hopf point at v_cr, B the lowest fold where "
              "stable flange-contact cycles begin (the nonlinear critical speed unless they begin lower elsewhere), "
              "C and D the folds of branch II. Redraws the paper's Fig. 8. Look for how far B lies below A "
              "(paper: 367 and 377 km/h)."),
    "fig09": ("Fig. 9: bifurcation diagram, Case I, heuristic creep",
              "As Fig. 8 with heuristic creep. Redraws the paper's Fig. 9 (paper: B at 295, A at 376 km/h)."),
    "fig10": ("Fig. 10: bifurcation diagrams, Case II",
              "As Fig. 8 for Case II, linear (a) and heuristic (b) creep, with a zoom on the region where the "
              "branches are. Redraws the paper's Fig. 10 (paper: v_cr 644 and 641, v_nl 627 and 480 km/h)."),
    "rootlocus": ("Root locus",
                  "Real part of the oscillatory eigenvalues of the linearised model against speed; the critical pair "
                  "and its shadow highlighted. Not drawn in the paper, which reports the hunting speed only. Look for "
                  "the critical pair crossing zero at v_cr and the shadow pair close to it."),
    "orbits": ("Exact periodic orbits",
               "Periodic orbits of the full 62-state model by shooting and continuation in speed: largest y_w11 "
               "against speed, stability from the Floquet multipliers; folds give the exact nonlinear critical "
               "speed. Not in the paper: the ground truth for its Figs. 8-10."),
    "compare": ("Approximations against the exact orbits",
                "Top: the exact periodic orbits over the steady states of each approximation and the speed ramp. "
                "Bottom: the relative error in y_max of each approximation against the exact cycle at the same speed. "
                "Look for where the expansion stops being asymptotic (flange contact)."),
    "study": ("Parameter study",
              "Linear and nonlinear critical speeds over the grid of two parameters of the `study` section."),
}


def caption(name: str) -> tuple[str, str]:
    """(title, caption) of a figure name such as ``fig08`` or ``orbits_II_heuristic``."""
    if name in CAPTIONS:
        return CAPTIONS[name]
    kind, _, rest = name.partition("_")
    if kind in CAPTIONS:
        title, text = CAPTIONS[kind]
        case, _, creep = rest.partition("_")
        return f"{title}, Case {case}, {creep} creep" if creep else f"{title}, {rest}", text
    raise KeyError(f"no caption for figure {name!r}; add one to railhunt.captions.CAPTIONS")
