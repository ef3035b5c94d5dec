skyshield_add_library(control
  SOURCES
    matrix_checks.cc
    discrete_algebraic_riccati_equation.cc
    linear_quadratic_regulator.cc
    lqr_backup_controller.cc
  DEPS skyshield::dynamics)
