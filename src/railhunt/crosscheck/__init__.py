"""Cross-check of railhunt against AUTO-07p: the same vehicle, the same smoothed flange, both tools' branches.

* :mod:`.problem`: the vehicle as an AUTO equation file (the model's C code from
  :mod:`railhunt.model.ccode` and AUTO's user routines);
* :mod:`.auto`: finding AUTO, running its Python command language in a working directory, reading
  its b./d./s. output;
* :mod:`.driver`: Hopf points of an equilibrium and branches of cycles, for any equation file;
* :mod:`.stage`: one job (case, creep law, smoothing width): railhunt's branch and AUTO's, timed;
* :mod:`.compare`: Hopf points, folds, periods and stability, the limit of the fold as the width vanishes;
* :mod:`.report`: the report section, a TeX table and ``crosscheck.md``.
"""
