#pragma once

#include <initializer_list>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "util/input_error.h"

namespace skyshield::util {

/// Strict readers for JSON objects at the project's boundaries. Each takes the field's path for the error
/// message (e.g. "params.horizon_steps") and throws InputError naming it on a missing field, a wrong type,
/// a non-finite number, a wrong size or an out-of-range value. Nothing is silently defaulted or coerced.

/// @throws InputError if `value` is not an object.
void RequireObject(const nlohmann::json& value, const std::string& path);
/// @throws InputError for any key of `object` not in `allowed` (catches typos that would otherwise be ignored).
void RejectUnknownKeys(const nlohmann::json& object, std::initializer_list<const char*> allowed, const std::string& path);
/// The member `key` of `object`. @throws InputError if absent.
const nlohmann::json& RequireMember(const nlohmann::json& object, const char* key, const std::string& path);
/// A finite number. @throws InputError if not a number or not finite.
double RequireFiniteNumber(const nlohmann::json& value, const std::string& path);
/// A finite number in [min, max]. @throws InputError otherwise.
double RequireNumberInRange(const nlohmann::json& value, double min, double max, const std::string& path);
/// An integer in [min, max]. @throws InputError if not an integer or out of range.
long long RequireIntegerInRange(const nlohmann::json& value, long long min, long long max, const std::string& path);
/// An array of exactly `size` finite numbers. @throws InputError otherwise.
Eigen::VectorXd RequireFiniteVector(const nlohmann::json& value, int size, const std::string& path);

/// A JSON syntax error in the project's words: "not valid JSON at line 1, column 2: syntax error while
/// parsing object key - invalid literal; ..." (nlohmann's "[json.exception.parse_error.101] parse error"
/// prefix removed, so no library text reaches the user unframed).
std::string DescribeJsonSyntaxError(const nlohmann::json::parse_error& e);

/// Joins a path and a member: JoinPath("params", "dt_s") == "params.dt_s", JoinPath("", "state") == "state".
std::string JoinPath(const std::string& path, const std::string& key);
/// "state[3]".
std::string IndexPath(const std::string& path, size_t index);

}  // namespace skyshield::util
