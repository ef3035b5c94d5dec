skyshield_add_test(zonotope_test
  SOURCES
    blocks_test.cc
    box_test.cc
    containment_lp_test.cc
    containment_test.cc
    convex_prism_test.cc
    disjointness_test.cc
    golden_test.cc
    minkowski_difference_test.cc
    order_reduction_test.cc
    zonotope_test.cc
  DEPS skyshield::zonotope nlohmann_json::nlohmann_json)
# Reference answers made by tests/golden/zonotope/make_golden.py.
target_compile_definitions(zonotope_test PRIVATE
  SKYSHIELD_ZONOTOPE_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../golden/zonotope")

skyshield_add_benchmark(zonotope_benchmark SOURCES zonotope_benchmark.cc DEPS skyshield::zonotope)
