skyshield_add_library(zonotope
  SOURCES
    box.cc
    containment.cc
    containment_2d.cc
    convex_prism.cc
    disjointness.cc
    glpk_problem.cc
    halfspace_representation.cc
    minkowski_difference.cc
    order_reduction.cc
    sadraddini_tedrake.cc
    zonotope.cc
  DEPS Eigen3::Eigen glpk::glpk)
