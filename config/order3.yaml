# Overlay: the full reproduction with the third approximation as well (branches, validation, comparison).
#   snakemake --configfile config/order3.yaml
# Adds about 9 minutes on 2 cores (measured 8 min 42 s on top of a finished default run: `time snakemake
# --configfile config/order3.yaml`; the four order-3 branch jobs take 100-324 s each).
branches:
  orders: [1, 2, 3]
