// Argument and configuration checks that throw std::invalid_argument with a message saying what
// was expected and what was got (doc/design.md, Errors: misuse and bad configuration throw).
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tsa {

/// Renders a value for an error message (numbers with enough digits to tell them apart).
template <typename T>
std::string DescribeValue(const T& value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

/// Throws std::invalid_argument("<what>: expected <expected>, got <got>") unless `condition` holds.
/// `what` names the field or argument, `expected` says what a valid value is.
template <typename T>
void Require(bool condition, const std::string& what, const std::string& expected, const T& got) {
  if (!condition) {
    throw std::invalid_argument(what + ": expected " + expected + ", got " + DescribeValue(got));
  }
}

/// Requires a finite value strictly greater than zero.
inline void RequirePositive(double value, const std::string& what) {
  Require(std::isfinite(value) && value > 0.0, what, "a finite value > 0", value);
}

/// Requires a finite value greater than or equal to zero.
inline void RequireNonNegative(double value, const std::string& what) {
  Require(std::isfinite(value) && value >= 0.0, what, "a finite value >= 0", value);
}

/// Requires a finite value in the closed interval [low, high].
inline void RequireInRange(double value, double low, double high, const std::string& what) {
  Require(std::isfinite(value) && value >= low && value <= high, what,
          "a finite value in [" + DescribeValue(low) + ", " + DescribeValue(high) + "]", value);
}

/// For Options::IsValid(std::string* why): stores `reason` in `why` (if given) and returns false.
inline bool Invalid(std::string* why, const std::string& reason) {
  if (why != nullptr) *why = reason;
  return false;
}

/// Runs `options.IsValid(&why)` and throws std::invalid_argument naming `what` when it fails.
template <typename OptionsT>
void RequireValid(const OptionsT& options, const std::string& what) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(what + ": " + why);
}

}  // namespace tsa
