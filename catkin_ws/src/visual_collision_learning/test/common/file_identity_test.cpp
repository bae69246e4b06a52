#include "visual_collision_learning/common/file_identity.h"

#include "visual_collision_learning/common/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace vcl = visual_collision_learning;
namespace fs = std::filesystem;

namespace {

class FileIdentityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vcl_file_identity_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    path_ = (dir_ / "store.yml").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string path_;
};

TEST_F(FileIdentityTest, MissingFileHasNone) { EXPECT_FALSE(vcl::fileIdentity(path_).has_value()); }

TEST_F(FileIdentityTest, UnchangedFileKeepsItsIdentity) {
  vcl::writeFileAtomically(path_, "abc");
  const auto first = vcl::fileIdentity(path_);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->size, 3);
  std::ifstream(path_).get();  // reading does not change it
  EXPECT_EQ(vcl::fileIdentity(path_), first);
}

TEST_F(FileIdentityTest, AtomicReplacementWithTheSameBytesIsAnotherFile) {
  vcl::writeFileAtomically(path_, "abc");
  const auto first = vcl::fileIdentity(path_);
  vcl::writeFileAtomically(path_, "abc");  // a new inode, even if size and mtime happened to match
  const auto second = vcl::fileIdentity(path_);
  ASSERT_TRUE(second.has_value());
  EXPECT_NE(first, second);
  EXPECT_NE(first->inode, second->inode);
}

TEST_F(FileIdentityTest, InPlaceRewriteIsAnotherVersion) {
  vcl::writeFileAtomically(path_, "abc");
  const auto first = vcl::fileIdentity(path_);
  std::ofstream(path_, std::ios::app) << "d";
  const auto second = vcl::fileIdentity(path_);
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(first->inode, second->inode);
  EXPECT_NE(first, second);
  EXPECT_EQ(second->size, 4);
}

TEST_F(FileIdentityTest, RemovedFileHasNoneAgain) {
  vcl::writeFileAtomically(path_, "abc");
  fs::remove(path_);
  EXPECT_FALSE(vcl::fileIdentity(path_).has_value());
}

TEST_F(FileIdentityTest, ChangedFileReaderReadsOnlyANewVersion) {
  vcl::ChangedFileReader reader;
  int reads = 0;
  const auto count = [&reads](const std::string&) { ++reads; };
  vcl::writeFileAtomically(path_, "abc");
  EXPECT_TRUE(reader.readIfChanged(path_, count));
  EXPECT_FALSE(reader.readIfChanged(path_, count));
  EXPECT_EQ(reads, 1);
  vcl::writeFileAtomically(path_, "abd");
  EXPECT_TRUE(reader.readIfChanged(path_, count));
  EXPECT_EQ(reads, 2);
}

TEST_F(FileIdentityTest, ChangedFileReaderTriesAgainAfterAFailedReadAndAlwaysForAMissingFile) {
  vcl::ChangedFileReader reader;
  int reads = 0;
  const auto fail = [&reads](const std::string& path) { ++reads; throw std::runtime_error("cannot parse " + path); };
  const auto count = [&reads](const std::string&) { ++reads; };
  EXPECT_THROW(reader.readIfChanged(path_, fail), std::runtime_error);  // missing
  EXPECT_THROW(reader.readIfChanged(path_, fail), std::runtime_error);  // still missing: tried again
  vcl::writeFileAtomically(path_, "abc");
  EXPECT_THROW(reader.readIfChanged(path_, fail), std::runtime_error);
  EXPECT_TRUE(reader.readIfChanged(path_, count));  // the same file, but its last read failed
  EXPECT_FALSE(reader.readIfChanged(path_, count));
  EXPECT_EQ(reads, 4);
  fs::remove(path_);
  EXPECT_TRUE(reader.readIfChanged(path_, count));  // gone: read (and `read` says so)
}

}  // namespace
