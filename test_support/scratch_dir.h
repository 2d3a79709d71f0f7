// A fresh temporary folder for one test, made with mkdtemp under the system
// temporary directory (TMPDIR or /tmp), so that tests of different presets
// and parallel ctest runs never share a folder. It is removed when the
// ScratchDir goes out of scope, unless the test has failed by then: then it
// is kept and its path printed, for the post-mortem.
#pragma once

#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

namespace faultbench::testing {

class ScratchDir {
 public:
  /// `label` becomes part of the folder name (faultbench_<label>_XXXXXX).
  explicit ScratchDir(const std::string& label) {
    std::string pattern =
        (std::filesystem::temp_directory_path() / ("faultbench_" + label + "_XXXXXX")).string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::system_error(errno, std::generic_category(), "mkdtemp " + pattern);
    }
    path_ = pattern;
  }
  ~ScratchDir() {
    if (::testing::Test::HasFailure()) {
      std::cerr << "test failed: keeping its temporary folder " << path_.string() << "\n";
      return;
    }
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  operator const std::filesystem::path&() const { return path_; }  // NOLINT: reads as a path
  std::filesystem::path operator/(const std::filesystem::path& p) const { return path_ / p; }
  std::string string() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace faultbench::testing
