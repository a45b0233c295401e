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

// "body 'NAME' at t = TIME s: WHY"
[[noreturn]] void throwRun(const std::string& body, double time, const std::string& why);

// "FILE: field 'FIELD' = VALUE: WHY"
[[noreturn]] void throwInput(const std::string& where, const std::string& field, const std::string& value,
                             const std::string& why);
std::string formatValue(double v);

}  // namespace scm
