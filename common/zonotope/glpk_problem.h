#pragma once

// A minimal owner of a GLPK problem for the library's feasibility LPs; not part of the public API.
// GLPK (GNU Linear Programming Kit, Debian's libglpk) is used through its simplex method with the
// terminal output off; every solution it returns is re-checked by the caller in double precision.

#include <vector>

#include <glpk.h>

namespace skyshield::zonotope::internal {

class GlpkProblem {
 public:
  GlpkProblem(int rows, int cols);
  ~GlpkProblem();
  GlpkProblem(const GlpkProblem&) = delete;
  GlpkProblem& operator=(const GlpkProblem&) = delete;

  /// 0-based row and column indices; each (row, col) at most once.
  void SetRowFixed(int row, double value);
  void SetRowUpper(int row, double upper);
  void SetRowRange(int row, double lower, double upper);
  void SetColLower(int col, double lower);
  void SetColRange(int col, double lower, double upper);
  void SetColFixed(int col, double value);
  void SetColFree(int col);
  void SetObjective(int col, double coefficient);
  void Add(int row, int col, double value);

  /// Loads the matrix and runs the (presolved) primal simplex, minimising the objective (zero by default).
  /// @return true iff GLPK reports an optimal (or, for the zero objective, feasible) solution.
  bool Solve();
  double ColValue(int col) const;

 private:
  glp_prob* lp_;
  std::vector<int> ia_{0};
  std::vector<int> ja_{0};
  std::vector<double> ar_{0.0};
};

}  // namespace skyshield::zonotope::internal
