# Overlay: the full reproduction with the third approximation as well (branches, validation, comparison).
#   snakemake --configfile config/order3.yaml
# Adds about 8 minutes on 2 cores (measured: the four order-3 branch jobs take 100-324 s each).
branches:
  orders: [1, 2, 3]
