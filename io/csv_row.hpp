#pragma once
// One CSV row built in a stack buffer and written with one fwrite: the series writers run every
// step, and std::to_chars is several times faster than fprintf's "%.10g" while giving the same
// characters (the standard defines its precision form as printf's).
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

namespace scm::io {

class CsvRow {
 public:
  CsvRow& number(double v) {  // as "%.10g"
    comma();
    if (room() > 32) n_ = std::size_t(std::to_chars(buf_ + n_, buf_ + kSize, v, std::chars_format::general, 10).ptr - buf_);
    return *this;
  }
  CsvRow& integer(std::int64_t v) {
    comma();
    if (room() > 24) n_ = std::size_t(std::to_chars(buf_ + n_, buf_ + kSize, v).ptr - buf_);
    return *this;
  }
  CsvRow& text(const std::string& s) {
    comma();
    const std::size_t k = std::min(s.size(), room() > 1 ? room() - 1 : 0);
    std::memcpy(buf_ + n_, s.data(), k);
    n_ += k;
    return *this;
  }
  // Writes the row and its newline; false when the stream failed.
  bool write(std::FILE* f) {
    buf_[n_++] = '\n';
    const bool ok = std::fwrite(buf_, 1, n_, f) == n_;
    n_ = 0;
    first_ = true;
    return ok;
  }

 private:
  static constexpr std::size_t kSize = 1024;
  std::size_t room() const { return kSize - 1 - n_; }  // one byte kept for the newline
  void comma() {
    if (!first_ && room() > 0) buf_[n_++] = ',';
    first_ = false;
  }
  char buf_[kSize];
  std::size_t n_ = 0;
  bool first_ = true;
};

}  // namespace scm::io
