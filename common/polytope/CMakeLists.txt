skyshield_add_library(polytope
  SOURCES
    convex_polygon.cc
    h_polytope.cc
  DEPS Eigen3::Eigen)
