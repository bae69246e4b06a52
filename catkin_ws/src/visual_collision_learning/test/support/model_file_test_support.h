#pragma once

// Shared by the tests of the text model files (Jacobian grid, collision features): a fresh folder per test, read a
// file's bytes, write edited bytes, and check that a loader refuses a file and leaves it byte for byte as it was.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>

namespace visual_collision_learning {
namespace test_support {

/// The file's bytes ("" when it cannot be read).
inline std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// Replaces the file's content with `bytes`.
inline void writeAll(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

/// s with the first `from` replaced by `to`; a test failure when s has no `from`.
inline std::string replaceOnce(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

/// Writes `bytes` to `path`, then checks that load() throws an Error whose what() contains `names` (the file, as
/// the caller expects it to be named) and `expected`, whose path() is `path`, and that the file is still byte for
/// byte what was written.
template <typename Error, typename Load>
void expectRefusedAndUnchanged(const std::string& path, const std::string& bytes, const std::string& expected,
                               const std::string& names, Load load) {
  writeAll(path, bytes);
  try {
    load();
    ADD_FAILURE() << "loaded a file that should be refused with \"" << expected << "\"";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(names), std::string::npos) << what;
    EXPECT_NE(what.find(expected), std::string::npos) << what;
    EXPECT_EQ(e.path(), path);
  }
  EXPECT_EQ(readAll(path), bytes) << "the loader modified the file";
}

/// A fixture with a fresh folder dir_ = /tmp/<prefix>.XXXXXX, removed after each test, and path_ = dir_/file_name.
class TemporaryFileTest : public ::testing::Test {
 protected:
  TemporaryFileTest(std::string prefix, std::string file_name)
      : prefix_(std::move(prefix)), file_name_(std::move(file_name)) {}
  void SetUp() override {
    std::string tmpl = "/tmp/" + prefix_ + ".XXXXXX";
    ASSERT_NE(::mkdtemp(&tmpl[0]), nullptr);
    dir_ = tmpl;
    path_ = (dir_ / file_name_).string();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path dir_;
  std::string path_;

 private:
  std::string prefix_;
  std::string file_name_;
};

}  // namespace test_support
}  // namespace visual_collision_learning
