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

// "FILE: field 'FIELD' = VALUE: WHY"
[[noreturn]] void throwInput(const std::string& where, const std::string& field, const std::string& value,
                             const std::string& why);
std::string formatValue(double v);

}  // namespace scm
