// Analysis tool (not a test): how well the attitude-lag Kalman filter (common/estimation) would estimate the
// velocity of a simulated canyon flight, against the α-β tracker the simulator uses today. It reads a trace of
// `skyshield fly --trace` (true state, the last motion-capture position of each period, the α-β velocity and the
// input applied over the period) and runs one AttitudeLagAxis filter per tilt axis at the control rate: x driven
// by the pitch command (∂v̇x/∂θ = g), y by the roll command (∂v̇y/∂φ = −g). Airborne steps only. It prints the
// velocity error RMS and maximum of both estimators per axis, for each process-noise variant it tried.
//   build/services/skyshield/skyshield fly --scenario deploy/scenarios/canyon.textproto --trace t.csv
//   build/tests/estimation/estimator_trace_check t.csv [tau_s=0.05] [mocap_std_m=0.0003]
// Only the period-end mocap sample is used (one in five of the simulator's 250 Hz samples), so the filter is
// handicapped against a gateway that sees every sample.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimation/axis_models.h"

namespace {

using skyshield::estimation::AttitudeLagAirAxis;
using skyshield::estimation::AttitudeLagAxis;
using skyshield::estimation::LinearGaussianModel;
using skyshield::estimation::LinearKalmanFilter;

struct Row {
  std::map<std::string, double> v;
  bool airborne = false;
};

std::vector<Row> ReadTrace(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    Row row;
    size_t i = 0;
    for (std::string cell; std::getline(cells, cell, ',') && i < names.size(); ++i) {
      if (names[i] == "phase") continue;
      row.v[names[i]] = std::strtod(cell.c_str(), nullptr);
    }
    row.airborne = row.v["ground_contact"] == 0.0;
    rows.push_back(std::move(row));
  }
  return rows;
}

struct Errors {
  double sum_sq = 0.0, max_abs = 0.0;
  int n = 0;
  void Add(double e) {
    sum_sq += e * e;
    max_abs = std::max(max_abs, std::abs(e));
    ++n;
  }
  double Rms() const { return n > 0 ? std::sqrt(sum_sq / n) : NAN; }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: estimator_trace_check TRACE.csv [tau_s] [mocap_std_m]\n";
    return 2;
  }
  const double tau = argc > 2 ? std::stod(argv[2]) : 0.05;
  const double mocap = argc > 3 ? std::stod(argv[3]) : 0.0003;
  const std::vector<Row> rows = ReadTrace(argv[1]);
  if (rows.size() < 3) {
    std::cerr << "estimator_trace_check: " << argv[1] << ": too few rows\n";
    return 2;
  }
  const double T = rows[1].v.at("time_s") - rows[0].v.at("time_s");
  const double g = 9.81;
  struct Axis {
    const char* name;
    const char* input;
    double accel_per_attitude;
  };
  const Axis axes[] = {{"x", "pitch_rad", g}, {"y", "roll_rad", -g}};
  std::printf("trace %s: %zu steps, T = %.3f s, tau = %.3f s, mocap sigma = %.4f m\n", argv[1], rows.size(), T, tau, mocap);
  for (const Axis& axis : axes) {
    Errors alpha_beta;
    for (size_t k = 1; k < rows.size(); ++k) {
      if (rows[k].airborne) alpha_beta.Add(rows[k].v.at(std::string("meas_v") + axis.name + "_mps") - rows[k].v.at(std::string("v") + axis.name + "_mps"));
    }
    std::printf("axis %s  alpha-beta (the simulator's): velocity error RMS %.1f mm/s, max %.1f mm/s\n", axis.name,
                1e3 * alpha_beta.Rms(), 1e3 * alpha_beta.max_abs);
    struct Variant {
      std::string label;
      LinearGaussianModel model;
    };
    std::vector<Variant> variants;
    char label[160];
    for (const double accel_std : {0.1, 0.3, 1.0}) {
      for (const double attitude_std : {0.0005, 0.002}) {
        std::snprintf(label, sizeof label, "attitude lag, sigma_a %.1f m/s^2, sigma_theta %.4f rad", accel_std, attitude_std);
        variants.push_back({label, AttitudeLagAxis(T, tau, axis.accel_per_attitude, accel_std, attitude_std, mocap)});
      }
    }
    // The air as a Gauss-Markov state, correlation time of the scenario's turbulence (0.2 s).
    for (const double air_std : {0.1, 0.35, 1.0}) {
      for (const double accel_std : {0.01, 0.1}) {
        std::snprintf(label, sizeof label, "attitude lag + air state (tau_a 0.2 s, sigma_air %.2f), sigma_a %.2f, sigma_theta 0.0005",
                      air_std, accel_std);
        variants.push_back({label, AttitudeLagAirAxis(T, tau, axis.accel_per_attitude, 0.2, air_std, accel_std, 0.0005, mocap)});
      }
    }
    for (const Variant& variant : variants) {
      {
        LinearKalmanFilter f(variant.model);
        const std::string p = std::string("meas_") + axis.name + "_m";
        const Eigen::Index n = variant.model.F.rows();
        Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n);
        x0(0) = rows[0].v.at(p);
        Eigen::VectorXd p0 = Eigen::VectorXd::Constant(n, 1e-4);
        p0(0) = mocap * mocap;
        f.Reset(x0, p0.asDiagonal());
        Errors kalman;
        for (size_t k = 1; k < rows.size(); ++k) {
          Eigen::VectorXd u(1);
          u(0) = rows[k - 1].v.at(axis.input);  // applied over [k−1, k]
          f.Predict(u);
          Eigen::VectorXd z(1);
          z(0) = rows[k].v.at(p);
          f.Update(z);
          if (rows[k].airborne) kalman.Add(f.state()(1) - rows[k].v.at(std::string("v") + axis.name + "_mps"));
        }
        std::printf("axis %s  Kalman, %s: RMS %.1f mm/s, max %.1f mm/s\n", axis.name, variant.label.c_str(),
                    1e3 * kalman.Rms(), 1e3 * kalman.max_abs);
      }
    }
  }
  return 0;
}
