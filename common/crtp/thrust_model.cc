#include "crtp/thrust_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "crtp/commander_packets.h"

namespace skyshield::crtp {

void ThrustModelConfig::Validate() const {
  const auto check = [](double value, const char* name) {
    if (!std::isfinite(value) || value < 0.0) {
      throw std::invalid_argument(std::string("ThrustModelConfig: ") + name + " must be finite and >= 0, got " +
                                  std::to_string(value));
    }
  };
  check(a, "a");
  check(b, "b");
  check(c, "c");
  if (a == 0.0 && b == 0.0) {
    throw std::invalid_argument("ThrustModelConfig: a and b are both 0 (thrust independent of the command)");
  }
  if (motor_count < 1) {
    throw std::invalid_argument("ThrustModelConfig: motor_count must be >= 1, got " + std::to_string(motor_count));
  }
}

ThrustModel::ThrustModel(const ThrustModelConfig& config) : config_(config) { config_.Validate(); }

double ThrustModel::MotorThrustNewtons(double pwm) const { return (config_.a * pwm + config_.b) * pwm + config_.c; }

double ThrustModel::ThrustNewtonsFromCommand(uint16_t command) const {
  if (command == 0) return 0.0;  // motors off
  const double pwm = std::fmin(static_cast<double>(command), static_cast<double>(kMaxThrust));
  return config_.motor_count * MotorThrustNewtons(pwm);
}

double ThrustModel::MaxThrustNewtons() const {
  return config_.motor_count * MotorThrustNewtons(static_cast<double>(kMaxThrust));
}

uint16_t ThrustModel::CommandFromThrustNewtons(double total_n) const {
  if (!std::isfinite(total_n)) {
    throw std::invalid_argument("ThrustModel::CommandFromThrustNewtons: total_n must be finite, got " +
                                std::to_string(total_n));
  }
  if (total_n <= 0.0) return 0;
  if (total_n >= MaxThrustNewtons()) return kMaxThrust;
  // Per motor F = f_T / n; a·pwm² + b·pwm + (c − F) = 0. Positive root written as
  // 2(F − c) / (b + √(b² + 4a(F − c))): no cancellation near F = c, and exact for a = 0.
  const double excess_n = total_n / config_.motor_count - config_.c;
  if (excess_n <= 0.0) return 1;  // below what a running motor gives: the smallest non-zero command
  const double pwm = 2.0 * excess_n / (config_.b + std::sqrt(config_.b * config_.b + 4.0 * config_.a * excess_n));
  const double rounded = std::round(pwm);
  if (rounded < 1.0) return 1;
  if (rounded > kMaxThrust) return kMaxThrust;
  return static_cast<uint16_t>(rounded);
}

}  // namespace skyshield::crtp
