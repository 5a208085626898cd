#pragma once
/// \file errors.hpp
/// Errors raised by tblad. Bad input always names the field and what is allowed;
/// the bindings translate InputError to Python's ValueError and SimulationError to RuntimeError.
#include <stdexcept>
#include <string>
#include <sstream>
#include <cmath>

namespace tblad {

/// Invalid user input: `field` names the argument or case-file field, the message says what is allowed.
class InputError : public std::invalid_argument {
 public:
  InputError(const std::string& field, const std::string& message)
      : std::invalid_argument(field + ": " + message), field_(field) {}
  const std::string& field() const noexcept { return field_; }

 private:
  std::string field_;
};

/// A run that cannot go on (NaN, singular matrix, no convergence): the message says when and where.
class SimulationError : public std::runtime_error {
 public:
  explicit SimulationError(const std::string& message) : std::runtime_error(message) {}
};

namespace check {
inline void positive(const std::string& field, double value, const std::string& unit) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    std::ostringstream s;
    s << "must be a finite number > 0 " << unit << ", got " << value;
    throw InputError(field, s.str());
  }
}
inline void non_negative(const std::string& field, double value, const std::string& unit) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    std::ostringstream s;
    s << "must be a finite number >= 0 " << unit << ", got " << value;
    throw InputError(field, s.str());
  }
}
inline void finite(const std::string& field, double value, const std::string& unit) {
  if (!std::isfinite(value)) {
    std::ostringstream s;
    s << "must be a finite number " << unit << ", got " << value;
    throw InputError(field, s.str());
  }
}
}  // namespace check
}  // namespace tblad
