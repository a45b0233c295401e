#pragma once
// Helpers shared by the tests that write files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "engine/errors.hpp"

namespace scm::testing {

// A fresh folder per test and process, removed afterwards, so parallel ctest runs do not collide.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           (prefix + "_" + std::to_string(::getpid()) + "_" + std::string(info ? info->test_suite_name() : "x") +
            "_" + std::string(info ? info->name() : "x"));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  const std::filesystem::path& path() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

inline std::string writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  return path;
}

// The InputError message of f(), or "" with a test failure when f() throws nothing or
// something else.
inline std::string inputErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const scm::InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected scm::InputError, got std::exception: " << e.what();
    return "";
  } catch (...) {
    ADD_FAILURE() << "expected scm::InputError, got a non-standard exception";
    return "";
  }
  ADD_FAILURE() << "expected scm::InputError, nothing was thrown";
  return "";
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace scm::testing
