# The experiment's measures (paper §VI, DESIGN §7), DDS-free and computed from samples alone: the safe-ratio grid,
# flight traces, per-flight metrics and analyses, and the per-mode summary.
skyshield_add_library(metrics
  SOURCES safe_ratio_grid.cc flight_trace.cc flight_metrics.cc verdict_validity.cc flight_analysis.cc mode_summary.cc estimate_accuracy.cc
  DEPS skyshield::config skyshield::loop skyshield::dynamics skyshield::learning skyshield::mission skyshield::util
       Eigen3::Eigen)
