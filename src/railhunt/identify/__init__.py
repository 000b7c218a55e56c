"""Identification of the paper's vehicle from its two linear-creep critical speeds.

The parameters the paper does not print (``zhai``, ``std``, ``derived`` tags) and the creep factor are fitted,
inside documented physical ranges, to exactly two published numbers: the linear critical speeds of Case I and
Case II with linear creep. Every other published number stays a prediction. :mod:`.space` maps the free
parameters onto a unit cube, :mod:`.speeds` computes a critical speed fast, :mod:`.vehicle` builds the residual,
:mod:`.fit` solves from many starts and measures identifiability, :mod:`.stage` runs the whole study.
"""
