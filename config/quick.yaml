# Overlay: the paper run only, orders 1 and 2: for iterating on the model or a parameter.
#   snakemake --configfile config/config.yaml config/quick.yaml
# Leaves out the third approximation (its four branch jobs take 80-220 s each) and the identification study
# (the multi-start fit, the pipeline runs of the identified vehicles, the v_nl sensitivity). Results go to
# results/paper/ like the full run's: the numbers it computes are the full run's.
branches:
  orders: [1, 2]
identify:
  report: false
