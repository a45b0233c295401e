#include "engine/errors.hpp"

#include <cmath>
#include <sstream>

namespace scm {

void throwInput(const std::string& where, const std::string& field, const std::string& value,
                const std::string& why) {
  std::string msg = where.empty() ? std::string() : where + ": ";
  msg += "field '" + field + "'";
  if (!value.empty()) msg += " = " + value;
  msg += ": " + why;
  throw InputError(msg);
}

ParameterError::ParameterError(std::string p, std::string v, std::string w)
    : InputError("parameter '" + p + "'" + (v.empty() ? std::string() : " = " + v) + ": " + w),
      parameter(std::move(p)),
      value(std::move(v)),
      why(std::move(w)) {}

void throwParameter(const std::string& parameter, const std::string& value, const std::string& why) {
  throw ParameterError(parameter, value, why);
}

void throwRun(const std::string& body, double time, const std::string& why) {
  throw RunError("body '" + body + "' at t = " + formatValue(time) + " s: " + why);
}

std::string formatValue(double v) {
  if (std::isnan(v)) return "NaN";
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace scm
