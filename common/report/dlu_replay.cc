#include "report/dlu_replay.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "learning/disturbance_learning_unit.h"
#include "util/csv_text.h"

namespace skyshield::report {

using learning::BoundsKind;
using learning::DisturbanceBounds;
using learning::DisturbanceLearningUnit;
using learning::HoverLinearModel;
using learning::Input;
using learning::kInputSize;
using learning::kStateNames;
using learning::kStateSize;
using learning::MakeHoverLinearModel;
using learning::State;
using util::ParseCsvNumber;
using util::SplitCsvLine;
using util::TrimBlanks;

namespace {

constexpr int kColumns = kStateSize + kInputSize;

// JSON helpers: every failure names the key.
template <typename T>
T Get(const nlohmann::json& j, const std::string& key) {
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument("DLU config: key '" + key + "' has the wrong type: " + e.what());
  }
}

void CheckNumber(const nlohmann::json& j, const std::string& key) {
  if (!j.at(key).is_number()) {
    throw std::invalid_argument("DLU config: key '" + key + "' must be a number");
  }
}

State GetState(const nlohmann::json& j, const std::string& key) {
  const nlohmann::json& v = j.at(key);
  if (!v.is_array() || v.size() != kStateSize) {
    throw std::invalid_argument("DLU config: key '" + key + "' must be an array of 6 numbers");
  }
  State s;
  for (int i = 0; i < kStateSize; ++i) {
    if (!v[i].is_number()) {
      throw std::invalid_argument("DLU config: key '" + key + "' must be an array of 6 numbers");
    }
    s(i) = v[i].get<double>();
  }
  return s;
}

void CheckKeys(const nlohmann::json& j, const std::string& where,
               const std::vector<std::string>& allowed) {
  if (!j.is_object()) throw std::invalid_argument("DLU config: '" + where + "' must be an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const auto& a : allowed) ok = ok || it.key() == a;
    if (!ok) throw std::invalid_argument("DLU config: unknown key '" + where + it.key() + "'");
  }
}

double GetDouble(const nlohmann::json& j, const std::string& key) {
  CheckNumber(j, key);
  return j.at(key).get<double>();
}

int GetInt(const nlohmann::json& j, const std::string& key) {
  if (!j.at(key).is_number_integer()) {
    throw std::invalid_argument("DLU config: key '" + key + "' must be an integer");
  }
  // Read wide, then range-checked: get<int>() of 10¹² or of an unsigned 2⁶⁴ − 1 would narrow silently.
  if (j.at(key).is_number_unsigned() && j.at(key).get<uint64_t>() > static_cast<uint64_t>(std::numeric_limits<int>::max())) {
    throw std::invalid_argument("DLU config: key '" + key + "' is out of range");
  }
  const int64_t value = j.at(key).get<int64_t>();
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
    throw std::invalid_argument("DLU config: key '" + key + "' is out of range");
  }
  return static_cast<int>(value);
}

nlohmann::json Share(double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); }

double Ratio(double num, std::int64_t den) {
  return den == 0 ? std::nan("") : num / static_cast<double>(den);
}

}  // namespace

CsvFormatError::CsvFormatError(int line, int column, const std::string& column_name,
                               const std::string& message)
    : std::runtime_error("line " + std::to_string(line) +
                         (column > 0 ? ", column " + std::to_string(column) : std::string()) +
                         (column_name.empty() ? std::string() : " (" + column_name + ")") + ": " +
                         message),
      line_(line),
      column_(column) {}

const std::array<const char*, 9>& DluCsvColumns() {
  static const std::array<const char*, 9> kNames = {"x_m",    "y_m",      "z_m",
                                                    "vx_mps", "vy_mps",   "vz_mps",
                                                    "thrust_n", "roll_rad", "pitch_rad"};
  return kNames;
}

DluRecording ParseDluCsv(std::istream& in) {
  DluRecording rec;
  std::string line;
  int line_no = 0;
  bool first_content = true;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string trimmed = TrimBlanks(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const std::vector<std::string> fields = SplitCsvLine(trimmed);
    double probe;
    if (first_content && !fields.empty() && !ParseCsvNumber(fields[0], &probe)) {
      // A header: must be exactly the column names.
      first_content = false;
      if (static_cast<int>(fields.size()) != kColumns) {
        throw CsvFormatError(line_no, 0, "", "header has " + std::to_string(fields.size()) +
                                             " columns, expected 9");
      }
      for (int c = 0; c < kColumns; ++c) {
        if (fields[c] != DluCsvColumns()[c]) {
          throw CsvFormatError(line_no, c + 1, "", "header is '" + fields[c] + "', expected '" +
                                                   DluCsvColumns()[c] + "'");
        }
      }
      continue;
    }
    first_content = false;
    if (static_cast<int>(fields.size()) != kColumns) {
      throw CsvFormatError(line_no, 0, "", "expected 9 columns (" + std::string(DluCsvColumns()[0]) +
                                           ",...," + DluCsvColumns()[8] + "), found " +
                                           std::to_string(fields.size()));
    }
    double v[kColumns];
    for (int c = 0; c < kColumns; ++c) {
      if (!ParseCsvNumber(fields[c], &v[c])) {
        throw CsvFormatError(line_no, c + 1, DluCsvColumns()[c],
                             "'" + fields[c] + "' is not a number");
      }
      if (!std::isfinite(v[c])) {
        throw CsvFormatError(line_no, c + 1, DluCsvColumns()[c], "'" + fields[c] + "' is not finite");
      }
    }
    rec.states.push_back((State() << v[0], v[1], v[2], v[3], v[4], v[5]).finished());
    rec.inputs.push_back(Input(v[6], v[7], v[8]));
    rec.line_numbers.push_back(line_no);
  }
  if (in.bad()) throw CsvFormatError(line_no, 0, "", "read error");
  return rec;
}

void DluReplayConfig::Validate() const {
  dlu.Validate();
  MakeHoverLinearModel(dt_s, mass_kg, gravity_mps2);
}

DluReplayConfig ParseDluReplayConfigJson(const nlohmann::json& j, DluReplayConfig base) {
  CheckKeys(j, "",
            {"horizon", "k_sigma", "restrictive", "learned_dimensions", "worst_case_lower",
             "worst_case_upper", "min_training_samples", "log_capacity", "center_targets", "sgd",
             "calibration", "bound_rule", "validity_calibration",
             "dt_s", "mass_kg", "gravity_mps2"});
  DluReplayConfig c = base;
  if (j.contains("horizon")) c.dlu.horizon = GetInt(j, "horizon");
  if (j.contains("k_sigma")) c.dlu.k_sigma = GetDouble(j, "k_sigma");
  if (j.contains("restrictive")) c.dlu.restrictive = Get<bool>(j, "restrictive");
  if (j.contains("learned_dimensions")) {
    const nlohmann::json& dims = j.at("learned_dimensions");
    if (!dims.is_array()) {
      throw std::invalid_argument("DLU config: key 'learned_dimensions' must be an array of integers");
    }
    c.dlu.learned_dimensions.clear();
    for (const nlohmann::json& d : dims) {
      // An index beyond int (2³², or an unsigned 2⁶⁴ − 1) would narrow to a valid-looking one: refused here,
      // the range 0 … 5 is DluConfig::Validate's.
      if (!d.is_number_integer() || (d.is_number_unsigned() ? d.get<uint64_t>() > 1000u : d.get<int64_t>() < -1000 || d.get<int64_t>() > 1000)) {
        throw std::invalid_argument(
            "DLU config: key 'learned_dimensions' must be an array of small integers");
      }
      c.dlu.learned_dimensions.push_back(static_cast<int>(d.get<int64_t>()));
    }
  }
  if (j.contains("worst_case_lower")) c.dlu.worst_case_lower = GetState(j, "worst_case_lower");
  if (j.contains("worst_case_upper")) c.dlu.worst_case_upper = GetState(j, "worst_case_upper");
  if (j.contains("min_training_samples")) {
    c.dlu.min_training_samples = GetInt(j, "min_training_samples");
  }
  if (j.contains("log_capacity")) c.dlu.log_capacity = GetInt(j, "log_capacity");
  if (j.contains("center_targets")) c.dlu.center_targets = Get<bool>(j, "center_targets");
  if (j.contains("sgd")) {
    const nlohmann::json& s = j.at("sgd");
    CheckKeys(s, "sgd.", {"alpha", "eta0", "power_t", "fit_intercept"});
    if (s.contains("alpha")) c.dlu.sgd.alpha = GetDouble(s, "alpha");
    if (s.contains("eta0")) c.dlu.sgd.eta0 = GetDouble(s, "eta0");
    if (s.contains("power_t")) c.dlu.sgd.power_t = GetDouble(s, "power_t");
    if (s.contains("fit_intercept")) c.dlu.sgd.fit_intercept = Get<bool>(s, "fit_intercept");
  }
  if (j.contains("calibration")) {
    const nlohmann::json& s = j.at("calibration");
    CheckKeys(s, "calibration.",
              {"enabled", "target_coverage", "window", "min_samples", "k_min", "k_max"});
    auto& cal = c.dlu.calibration;
    // The older spelling of bound_rule WINDOWED_COVERAGE.
    if (s.contains("enabled") && Get<bool>(s, "enabled")) c.dlu.bound_rule = learning::BoundRule::kWindowedCoverage;
    if (s.contains("target_coverage")) cal.target_coverage = GetDouble(s, "target_coverage");
    if (s.contains("window")) cal.window = GetInt(s, "window");
    if (s.contains("min_samples")) cal.min_samples = GetInt(s, "min_samples");
    if (s.contains("k_min")) cal.k_min = GetDouble(s, "k_min");
    if (s.contains("k_max")) cal.k_max = GetDouble(s, "k_max");
  }
  if (j.contains("bound_rule")) {
    if (!learning::ParseBoundRule(Get<std::string>(j, "bound_rule"), &c.dlu.bound_rule)) {
      throw std::invalid_argument("DLU config: key 'bound_rule' must be PAPER_K3, WINDOWED_COVERAGE or CALIBRATED");
    }
  }
  if (j.contains("validity_calibration")) {
    const nlohmann::json& s = j.at("validity_calibration");
    CheckKeys(s, "validity_calibration.", {"target_validity", "gamma", "k_min", "k_max"});
    auto& v = c.dlu.validity_calibration;
    if (s.contains("target_validity")) v.target_validity = GetDouble(s, "target_validity");
    if (s.contains("gamma")) v.gamma = GetDouble(s, "gamma");
    if (s.contains("k_min")) v.k_min = GetDouble(s, "k_min");
    if (s.contains("k_max")) v.k_max = GetDouble(s, "k_max");
  }
  if (j.contains("dt_s")) c.dt_s = GetDouble(j, "dt_s");
  if (j.contains("mass_kg")) c.mass_kg = GetDouble(j, "mass_kg");
  if (j.contains("gravity_mps2")) c.gravity_mps2 = GetDouble(j, "gravity_mps2");
  return c;
}

DluReplayResult RunDluReplay(const DluReplayConfig& config, const DluRecording& recording) {
  config.Validate();
  if (recording.states.size() != recording.inputs.size()) {
    throw std::invalid_argument("RunDluReplay: " + std::to_string(recording.states.size()) +
                                " states but " + std::to_string(recording.inputs.size()) +
                                " inputs");
  }
  const HoverLinearModel model =
      MakeHoverLinearModel(config.dt_s, config.mass_kg, config.gravity_mps2);
  DisturbanceLearningUnit dlu(config.dlu, model.A_d, model.B_d, model.u_hover);
  DluReplayResult r;
  r.rows = static_cast<std::int64_t>(recording.states.size());
  r.horizon = config.dlu.horizon;
  r.k_sigma = config.dlu.k_sigma;
  r.restrictive = config.dlu.restrictive;
  State width_sum = State::Zero();
  State learned_width_sum = State::Zero();
  for (size_t t = 0; t < recording.states.size(); ++t) {
    const DisturbanceBounds in_force = dlu.PredictBounds();
    const Input& u_prev = recording.inputs[t > 0 ? t - 1 : 0];
    dlu.Observe(recording.states[t], u_prev);
    if (t == 0) continue;
    // w_{t−1} was just scored against `in_force`.
    ++r.scored_steps;
    width_sum += in_force.Width();
    switch (in_force.kind) {
      case BoundsKind::LEARNED:
        ++r.learned_steps;
        learned_width_sum += in_force.Width();
        break;
      case BoundsKind::WARMUP:
        ++r.warmup_steps;
        break;
      case BoundsKind::WORST_CASE:
        ++r.worst_case_steps;
        break;
    }
  }
  r.coverage = dlu.coverage();
  const State envelope_width = config.dlu.worst_case_upper - config.dlu.worst_case_lower;
  for (int i = 0; i < kStateSize; ++i) {
    DluReplayDimension& d = r.dimensions[i];
    d.coverage = r.coverage.in_force.Share(i);
    d.learned_coverage = r.coverage.learned.Share(i);
    d.mean_width = Ratio(width_sum(i), r.scored_steps);
    d.learned_mean_width = Ratio(learned_width_sum(i), r.learned_steps);
    d.worst_case_coverage = r.coverage.worst_case.Share(i);
    d.worst_case_width = envelope_width(i);
  }
  return r;
}

nlohmann::json DluReplayResultToJson(const DluReplayResult& r) {
  nlohmann::json j;
  j["rows"] = r.rows;
  j["scored_steps"] = r.scored_steps;
  j["horizon"] = r.horizon;
  j["k_sigma"] = r.k_sigma;
  j["restrictive"] = r.restrictive;
  j["steps_by_kind"] = {{"LEARNED", r.learned_steps},
                        {"WARMUP", r.warmup_steps},
                        {"WORST_CASE", r.worst_case_steps}};
  j["coverage"] = {{"overall", Share(r.coverage.in_force.Share())},
                   {"overall_learned", Share(r.coverage.learned.Share())},
                   {"overall_worst_case", Share(r.coverage.worst_case.Share())}};
  nlohmann::json dims = nlohmann::json::object();
  for (int i = 0; i < kStateSize; ++i) {
    const DluReplayDimension& d = r.dimensions[i];
    dims[kStateNames[i]] = {{"coverage", Share(d.coverage)},
                            {"learned_coverage", Share(d.learned_coverage)},
                            {"mean_width", Share(d.mean_width)},
                            {"learned_mean_width", Share(d.learned_mean_width)},
                            {"worst_case_coverage", Share(d.worst_case_coverage)},
                            {"worst_case_width", d.worst_case_width}};
  }
  j["dimensions"] = dims;
  return j;
}

}  // namespace skyshield::report
