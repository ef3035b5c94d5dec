#include "zonotope/glpk_problem.h"

namespace skyshield::zonotope::internal {

GlpkProblem::GlpkProblem(int rows, int cols) : lp_(glp_create_prob()) {
  glp_set_obj_dir(lp_, GLP_MIN);
  if (rows > 0) glp_add_rows(lp_, rows);
  if (cols > 0) glp_add_cols(lp_, cols);
}

GlpkProblem::~GlpkProblem() { glp_delete_prob(lp_); }

void GlpkProblem::SetRowFixed(int row, double value) { glp_set_row_bnds(lp_, row + 1, GLP_FX, value, value); }

void GlpkProblem::SetRowUpper(int row, double upper) { glp_set_row_bnds(lp_, row + 1, GLP_UP, 0.0, upper); }

void GlpkProblem::SetRowRange(int row, double lower, double upper) {
  glp_set_row_bnds(lp_, row + 1, lower < upper ? GLP_DB : GLP_FX, lower, upper);
}

void GlpkProblem::SetColLower(int col, double lower) { glp_set_col_bnds(lp_, col + 1, GLP_LO, lower, 0.0); }

void GlpkProblem::SetColRange(int col, double lower, double upper) {
  glp_set_col_bnds(lp_, col + 1, lower < upper ? GLP_DB : GLP_FX, lower, upper);
}

void GlpkProblem::SetColFixed(int col, double value) { glp_set_col_bnds(lp_, col + 1, GLP_FX, value, value); }

void GlpkProblem::SetColFree(int col) { glp_set_col_bnds(lp_, col + 1, GLP_FR, 0.0, 0.0); }

void GlpkProblem::SetObjective(int col, double coefficient) { glp_set_obj_coef(lp_, col + 1, coefficient); }

void GlpkProblem::Add(int row, int col, double value) {
  ia_.push_back(row + 1);
  ja_.push_back(col + 1);
  ar_.push_back(value);
}

bool GlpkProblem::Solve() {
  glp_term_out(GLP_OFF);
  glp_load_matrix(lp_, static_cast<int>(ia_.size()) - 1, ia_.data(), ja_.data(), ar_.data());
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_OFF;
  glp_scale_prob(lp_, GLP_SF_AUTO);
  glp_adv_basis(lp_, 0);
  // Basic variables may violate their bounds by tol_bnd (relative); the default 1e-7 would swamp the
  // callers' re-checks at tolerances of 1e-9.
  parm.tol_bnd = 1e-11;
  if (glp_simplex(lp_, &parm) != 0) return false;
  const int status = glp_get_status(lp_);
  return status == GLP_OPT || status == GLP_FEAS;
}

double GlpkProblem::ColValue(int col) const { return glp_get_col_prim(lp_, col + 1); }

}  // namespace skyshield::zonotope::internal
