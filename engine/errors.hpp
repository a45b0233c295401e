#pragma once
// Bad input is reported, never crashed on: every rejected value names where it came from
// (file), what it is (field) and what it was (value).
#include <stdexcept>
#include <string>

namespace scm {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A failure in the middle of a run (a body driven outside what the terrain can hold): its
// message names the body and the time; the caller adds the scene file.
class RunError : public InputError {
 public:
  using InputError::InputError;
};

// "FILE: field 'FIELD' = VALUE: WHY"
[[noreturn]] void throwInput(const std::string& where, const std::string& field, const std::string& value,
                             const std::string& why);

// A model parameter outside its range, as the engine sees it: the parameter by its name in the
// model (docs/equations.md: "b_min", "spacing", "size[0]"), its value and why. The engine knows no
// file: whoever read the value (io, the C++ API) rethrows it with withSource, naming the file and
// the field the value came from. Alone its message is "parameter 'P' = VALUE: WHY".
class ParameterError : public InputError {
 public:
  ParameterError(std::string parameter, std::string value, std::string why);
  const std::string parameter, value, why;
};
[[noreturn]] void throwParameter(const std::string& parameter, const std::string& value, const std::string& why);

// Runs f(); a ParameterError from it becomes the InputError "WHERE: field 'PREFIX+P' = VALUE: WHY".
template <class F>
auto withSource(const std::string& where, const std::string& prefix, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const ParameterError& e) {
    throwInput(where, prefix + e.parameter, e.value, e.why);
  }
}

// "body 'NAME' at t = TIME s: WHY"
[[noreturn]] void throwRun(const std::string& body, double time, const std::string& why);

std::string formatValue(double v);

}  // namespace scm
