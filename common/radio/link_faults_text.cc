#include "radio/link_faults_text.h"

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace skyshield::radio {

namespace {

double Number(const std::string& key, const std::string& value) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size() || !std::isfinite(v)) {
    throw std::invalid_argument("link faults: " + key + "=\"" + value + "\" is not a finite number");
  }
  return v;
}

std::chrono::microseconds Milliseconds(const std::string& key, const std::string& value) {
  const double ms = Number(key, value);
  if (ms < 0.0 || ms > 10000.0) throw std::invalid_argument("link faults: " + key + " must be in [0, 10000] ms, got " + value);
  return std::chrono::microseconds(static_cast<int64_t>(std::llround(ms * 1000.0)));
}

}  // namespace

LinkFaultsSetting ParseLinkFaults(const std::string& text) {
  LinkFaultsSetting setting;
  std::set<std::string> seen;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) continue;
    const size_t eq = item.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("link faults: \"" + item + "\" is not key=value");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (!seen.insert(key).second) throw std::invalid_argument("link faults: " + key + " given twice");
    if (key == "loss" || key == "reorder") {
      const double p = Number(key, value);
      if (p < 0.0 || p > 1.0) throw std::invalid_argument("link faults: " + key + " must be in [0, 1], got " + value);
      (key == "loss" ? setting.faults.loss : setting.faults.reorder) = p;
    } else if (key == "delay_ms") {
      setting.faults.delay = Milliseconds(key, value);
    } else if (key == "jitter_ms") {
      setting.faults.jitter = Milliseconds(key, value);
    } else if (key == "seed") {
      const double seed = Number(key, value);
      if (seed < 0 || seed > 9.0e15 || seed != std::floor(seed)) throw std::invalid_argument("link faults: seed must be a whole number >= 0, got " + value);
      setting.seed = static_cast<uint64_t>(seed);
    } else {
      throw std::invalid_argument("link faults: unknown key \"" + key + "\" (loss, delay_ms, jitter_ms, reorder, seed)");
    }
  }
  ValidateLinkFaults(setting.faults);
  return setting;
}

}  // namespace skyshield::radio
