#include "util/json_fields.h"

#include <cmath>
#include <sstream>

namespace skyshield::util {
namespace {

std::string Describe(const nlohmann::json& value) {
  std::string text = value.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return std::string(value.type_name()) + " " + text;
}

}  // namespace

std::string DescribeJsonSyntaxError(const nlohmann::json::parse_error& e) {
  std::string message = e.what();
  // "[json.exception.parse_error.101] parse error at line 1, column 2: ..." or "... parse error: ...".
  const std::string at = "parse error at ";
  if (const size_t i = message.find(at); i != std::string::npos) return "not valid JSON at " + message.substr(i + at.size());
  const std::string plain = "parse error: ";
  if (const size_t i = message.find(plain); i != std::string::npos) return "not valid JSON: " + message.substr(i + plain.size());
  if (const size_t i = message.find("] "); message.rfind("[json.exception.", 0) == 0 && i != std::string::npos) {
    return "not valid JSON: " + message.substr(i + 2);
  }
  return "not valid JSON: " + message;
}

std::string JoinPath(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

std::string IndexPath(const std::string& path, size_t index) { return path + "[" + std::to_string(index) + "]"; }

void RequireObject(const nlohmann::json& value, const std::string& path) {
  if (!value.is_object()) throw InputError(path.empty() ? "<root>" : path, "expected an object, got " + Describe(value));
}

void RejectUnknownKeys(const nlohmann::json& object, std::initializer_list<const char*> allowed, const std::string& path) {
  for (const auto& item : object.items()) {
    bool known = false;
    for (const char* key : allowed) known = known || item.key() == key;
    if (!known) {
      std::ostringstream expected;
      for (const char* key : allowed) expected << (expected.tellp() > 0 ? ", " : "") << key;
      throw InputError(JoinPath(path, item.key()), "unknown field (expected one of: " + expected.str() + ")");
    }
  }
}

const nlohmann::json& RequireMember(const nlohmann::json& object, const char* key, const std::string& path) {
  const auto it = object.find(key);
  if (it == object.end()) throw InputError(JoinPath(path, key), "missing");
  return *it;
}

double RequireFiniteNumber(const nlohmann::json& value, const std::string& path) {
  if (!value.is_number()) throw InputError(path, "expected a number, got " + Describe(value));
  const double number = value.get<double>();
  if (!std::isfinite(number)) throw InputError(path, "expected a finite number");
  return number;
}

double RequireNumberInRange(const nlohmann::json& value, double min, double max, const std::string& path) {
  const double number = RequireFiniteNumber(value, path);
  if (number < min || number > max) {
    std::ostringstream problem;
    problem << "must be in [" << min << ", " << max << "], got " << number;
    throw InputError(path, problem.str());
  }
  return number;
}

long long RequireIntegerInRange(const nlohmann::json& value, long long min, long long max, const std::string& path) {
  if (!value.is_number_integer()) throw InputError(path, "expected an integer, got " + Describe(value));
  const long long number = value.get<long long>();
  if (number < min || number > max) {
    throw InputError(path, "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " +
                               std::to_string(number));
  }
  return number;
}

Eigen::VectorXd RequireFiniteVector(const nlohmann::json& value, int size, const std::string& path) {
  if (!value.is_array()) throw InputError(path, "expected an array of " + std::to_string(size) + " numbers, got " + Describe(value));
  if (static_cast<int>(value.size()) != size) {
    throw InputError(path, "expected " + std::to_string(size) + " numbers, got " + std::to_string(value.size()));
  }
  Eigen::VectorXd out(size);
  for (int i = 0; i < size; ++i) out(i) = RequireFiniteNumber(value[static_cast<size_t>(i)], IndexPath(path, static_cast<size_t>(i)));
  return out;
}

}  // namespace skyshield::util
