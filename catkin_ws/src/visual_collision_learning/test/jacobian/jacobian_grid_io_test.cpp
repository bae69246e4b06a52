#include "visual_collision_learning/jacobian/jacobian_grid_io.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>

#include "../support/model_file_test_support.h"

namespace jac = visual_collision_learning::jacobian;
namespace support = visual_collision_learning::test_support;
namespace fs = std::filesystem;

namespace {

using support::readAll;
using support::replaceOnce;

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof(b));
  return b;
}

/// Bit-exact, except that any NaN equals any NaN (the file stores NaN as .nan, without its payload).
bool sameDouble(double a, double b) { return (std::isnan(a) && std::isnan(b)) || bits(a) == bits(b); }

/// A grid full of doubles that a careless printer would not give back: thirds, -0, subnormals, huge values;
/// some cells invalid (NaN J, +inf condition).
jac::JacobianGrid awkwardGrid() {
  jac::JacobianGridSpec spec;
  spec.q_min = Eigen::Vector2d(0.1, 1.0 / 3.0);
  spec.q_max = Eigen::Vector2d(M_PI / 3.0, 2.0 * M_PI / 3.0);
  jac::JacobianGrid grid(spec);
  for (int i = 0; i < spec.n1; ++i) {
    for (int j = 0; j < spec.n2; ++j) {
      jac::JacobianCell c;
      if ((i * 7 + j * 3) % 10 == 0) {
        c.valid = false;
        c.samples = (i + j) % 3;
        c.condition = std::numeric_limits<double>::infinity();
      } else {
        c.valid = true;
        c.J << -312.5 / (i + 1), std::sqrt(2.0) * j, (i == 3 ? -0.0 : 1e-310 * (j + 1)), 1e300 / 3.0 + i;
        c.residual_rms_px = 0.1 * (i + j) / 7.0;
        c.samples = 4;
        c.condition = 2.0 + 1.0 / (i + j + 1.0);
        c.online_updates = i * j;
      }
      grid.setCell(i, j, c);
    }
  }
  return grid;
}

class JacobianGridIo : public support::TemporaryFileTest {
 protected:
  JacobianGridIo() : TemporaryFileTest("jacobian_grid_io_test", "grid.yaml") {}

  /// Writes `bytes` to the file, checks that loading it throws a JacobianGridFileError whose message names the file
  /// and contains `expected`, and that the file is still byte for byte what was written.
  void expectRefused(const std::string& bytes, const std::string& expected) {
    support::expectRefusedAndUnchanged<jac::JacobianGridFileError>(path_, bytes, expected, path_,
                                                                   [&] { jac::loadJacobianGrid(path_); });
  }
};

}  // namespace

TEST_F(JacobianGridIo, RoundTripsBitExactly) {
  const jac::JacobianGrid grid = awkwardGrid();
  jac::saveJacobianGrid(grid, path_);
  ASSERT_EQ(::chmod(path_.c_str(), 0444), 0);  // loading needs no write access
  const jac::JacobianGrid loaded = jac::loadJacobianGrid(path_);

  EXPECT_EQ(loaded.spec().n1, grid.spec().n1);
  EXPECT_EQ(loaded.spec().n2, grid.spec().n2);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(bits(loaded.spec().q_min[k]), bits(grid.spec().q_min[k]));
    EXPECT_EQ(bits(loaded.spec().q_max[k]), bits(grid.spec().q_max[k]));
  }
  ASSERT_EQ(loaded.cells().size(), grid.cells().size());
  for (std::size_t n = 0; n < grid.cells().size(); ++n) {
    const jac::JacobianCell& a = grid.cells()[n];
    const jac::JacobianCell& b = loaded.cells()[n];
    EXPECT_EQ(a.valid, b.valid) << "cell " << n;
    EXPECT_EQ(a.samples, b.samples) << "cell " << n;
    EXPECT_EQ(a.online_updates, b.online_updates) << "cell " << n;
    EXPECT_TRUE(sameDouble(a.residual_rms_px, b.residual_rms_px)) << "cell " << n;
    EXPECT_TRUE(sameDouble(a.condition, b.condition)) << "cell " << n;
    for (int e = 0; e < 4; ++e) EXPECT_TRUE(sameDouble(a.J(e / 2, e % 2), b.J(e / 2, e % 2))) << "cell " << n;
  }
  // -0 kept its sign, the subnormal its value.
  EXPECT_TRUE(std::signbit(loaded.cell(3, 1).J(1, 0)));
  EXPECT_EQ(loaded.cell(0, 1).J(1, 0), 1e-310 * 2);

  // Saving the loaded grid gives the same bytes.
  const std::string again = (dir_ / "again.yaml").string();
  jac::saveJacobianGrid(loaded, again);
  EXPECT_EQ(readAll(again), readAll(path_));
}

TEST_F(JacobianGridIo, WritesTheDocumentedHeaderAndNoTemporaryFile) {
  jac::saveJacobianGrid(jac::JacobianGrid(), path_);
  const std::string text = readAll(path_);
  EXPECT_NE(text.find("\nformat: vcl_jacobian_grid\nversion: 1\nspec: {n1: 11, n2: 11, q_min: [0, "), std::string::npos)
      << text.substr(0, 300);
  EXPECT_NE(text.find("\ncell_count: 121\ncells:\n  - {i: 0, j: 0, valid: false, samples: 0, residual_rms_px: .nan"),
            std::string::npos);
  EXPECT_NE(text.find("\nchecksum_fnv1a64: "), std::string::npos);
  // Overwriting goes through a temporary that is renamed away.
  jac::saveJacobianGrid(awkwardGrid(), path_);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    ++files;
    EXPECT_EQ(entry.path().filename(), "grid.yaml");
  }
  EXPECT_EQ(files, 1);
}

TEST_F(JacobianGridIo, SavingIntoAMissingDirectoryThrows) {
  const std::string bad = (dir_ / "no_such_dir" / "grid.yaml").string();
  try {
    jac::saveJacobianGrid(jac::JacobianGrid(), bad);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

TEST_F(JacobianGridIo, MissingFileIsRefused) {
  try {
    jac::loadJacobianGrid(path_);
    ADD_FAILURE() << "no error";
  } catch (const jac::JacobianGridFileError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path_), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path_));
}

TEST_F(JacobianGridIo, TruncatedFilesAreRefused) {
  jac::saveJacobianGrid(awkwardGrid(), path_);
  const std::string good = readAll(path_);
  // In the header, in the middle of a cell line, just after a cell line, without the checksum line, without the
  // final newline.
  const std::size_t last_line = good.rfind("checksum_fnv1a64");
  const std::size_t cells = good.find("cells:\n") + 7;
  const std::size_t third_cell = good.find("\n  - ", good.find("\n  - ", cells) + 1) + 1;
  for (const std::size_t length :
       {std::size_t{40}, cells + 30, third_cell, good.size() / 2, last_line, good.size() - 1}) {
    SCOPED_TRACE("truncated to " + std::to_string(length) + " of " + std::to_string(good.size()) + " bytes");
    expectRefused(good.substr(0, length), "truncated");
  }
  expectRefused("", "empty file");
}

TEST_F(JacobianGridIo, AnEditedValueFailsTheChecksum) {
  jac::saveJacobianGrid(awkwardGrid(), path_);
  const std::string good = readAll(path_);
  // One digit of cell (0, 1)'s J(0, 0) = -312.5 changed.
  const std::string edited = replaceOnce(good, "J: [-312.5, 1.4142135623730951", "J: [-312.4, 1.4142135623730951");
  expectRefused(edited, "checksum mismatch");
  // So is a changed sample count, and a changed checksum.
  expectRefused(replaceOnce(good, "valid: true, samples: 4", "valid: true, samples: 5"), "checksum mismatch");
  const std::size_t at = good.rfind("checksum_fnv1a64: ") + 18;
  std::string bad_sum = good;
  bad_sum[at] = bad_sum[at] == '0' ? '1' : '0';
  expectRefused(bad_sum, "checksum mismatch");
}

TEST_F(JacobianGridIo, WrongVersionOrFormatIsRefused) {
  jac::saveJacobianGrid(awkwardGrid(), path_);
  const std::string good = readAll(path_);
  expectRefused(replaceOnce(good, "\nversion: 1\n", "\nversion: 2\n"),
                "unsupported format version 2 (this build reads version 1)");
  expectRefused(replaceOnce(good, "format: vcl_jacobian_grid", "format: vcl_noise_store"),
                "wrong format 'vcl_noise_store'");
  expectRefused("n1: 11\nn2: 11\n", "not a Jacobian grid file");
}

TEST_F(JacobianGridIo, WrongCellCountIsRefused) {
  jac::saveJacobianGrid(jac::JacobianGrid(), path_);
  const std::string good = readAll(path_);
  expectRefused(replaceOnce(good, "cell_count: 121", "cell_count: 120"),
                "wrong cell count: cell_count is 120 but the spec's n1 x n2 = 11 x 11 = 121");
  // The last cell line removed: the checksum line comes after 120 cells.
  const std::size_t last_cell = good.rfind("  - {i: 10, j: 10");
  const std::size_t end_of_cell = good.find('\n', last_cell) + 1;
  expectRefused(good.substr(0, last_cell) + good.substr(end_of_cell), "wrong cell count: 120 cell lines");
  // A cell line duplicated.
  const std::string line = good.substr(last_cell, end_of_cell - last_cell);
  expectRefused(good.substr(0, end_of_cell) + line + good.substr(end_of_cell), "more cell lines than cell_count");
}

TEST_F(JacobianGridIo, NaNWhereNotAllowedIsRefused) {
  jac::saveJacobianGrid(awkwardGrid(), path_);
  const std::string good = readAll(path_);
  expectRefused(replaceOnce(good, "J: [-312.5, 1.4142135623730951", "J: [.nan, 1.4142135623730951"),
                "cell (0, 1) is valid but its J is not finite");
  expectRefused(replaceOnce(good, "q_min: [0.10000000000000001,", "q_min: [.nan,"),
                "spec out of range: jacobian_grid.q_min[0]: must be finite");
  expectRefused(replaceOnce(good, "J: [-312.5, 1.4142135623730951", "J: [nan, 1.4142135623730951"),
                "'nan' is not a number");
}

TEST_F(JacobianGridIo, MalformedLinesAndTrailingDataAreRefused) {
  jac::saveJacobianGrid(jac::JacobianGrid(), path_);
  const std::string good = readAll(path_);
  expectRefused(replaceOnce(good, "{i: 0, j: 1,", "{i: 0, j: 2,"), "cell (0, 2) where (0, 1) belongs");
  expectRefused(replaceOnce(good, "{i: 0, j: 1, valid: false", "{i: 0, j: 1, valid: maybe"),
                "'maybe' is not true or false");
  expectRefused(good + "extra\n", "trailing data after the checksum line");
  expectRefused(replaceOnce(good, "spec: {n1: 11", "spec: {n1: 1"), "spec out of range: jacobian_grid.n1");
}
