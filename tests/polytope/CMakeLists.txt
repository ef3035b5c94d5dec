skyshield_add_test(polytope_test
  SOURCES convex_polygon_test.cc h_polytope_test.cc
  DEPS skyshield::polytope)
