skyshield_add_test(zonotope_test
  SOURCES
    blocks_test.cc
    box_test.cc
    containment_lp_test.cc
    containment_test.cc
    convex_prism_test.cc
    disjointness_test.cc
    minkowski_difference_test.cc
    order_reduction_test.cc
    zonotope_test.cc
  DEPS skyshield::zonotope)

skyshield_add_benchmark(zonotope_benchmark SOURCES zonotope_benchmark.cc DEPS skyshield::zonotope)
