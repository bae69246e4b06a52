#include "visual_collision_learning/common/text_model_file.h"

#include "visual_collision_learning/common/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace vcl = visual_collision_learning;
namespace fs = std::filesystem;

namespace {

/// A file type of its own, as each model file has: what() is "demo file '<path>': <problem>".
class DemoFileError : public std::runtime_error {
 public:
  DemoFileError(const std::string& path, const std::string& problem)
      : std::runtime_error("demo file '" + path + "': " + problem), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

const vcl::TextFileErrorFactory kDemo = vcl::textFileErrorOf<DemoFileError>("d.txt");

/// The what() of the DemoFileError that f throws, or "(no DemoFileError)".
std::string demoError(const std::function<void()>& f) {
  try {
    f();
  } catch (const DemoFileError& e) {
    EXPECT_EQ(e.path(), "d.txt");
    return e.what();
  }
  return "(no DemoFileError)";
}

std::string number(double v) {
  std::string out;
  vcl::appendNumber(out, v);
  return out;
}
std::string number(float v) {
  std::string out;
  vcl::appendNumber(out, v);
  return out;
}
std::string yaml(double v) {
  std::string out;
  vcl::appendYamlNumber(out, v);
  return out;
}

}  // namespace

TEST(TextModelFile, NumbersAreWrittenWithEnoughDigitsToReadBackBitForBit) {
  // 0.1 is not a double: the nearest one is 0.1000000000000000055511151231257827..., 17 digits 0.10000000000000001.
  EXPECT_EQ(number(0.1), "0.10000000000000001");
  // The nearest float, 0.100000001490116..., to 9 digits.
  EXPECT_EQ(number(0.1f), "0.100000001");
  EXPECT_EQ(number(-312.5), "-312.5");  // exact: no trailing zeros
  EXPECT_EQ(number(-0.0), "-0");
  EXPECT_EQ(number(1.0 / 3.0), "0.33333333333333331");
  EXPECT_EQ(number(1e300), "1.0000000000000001e+300");
  EXPECT_EQ(yaml(2.0), "2");
  EXPECT_EQ(yaml(std::numeric_limits<double>::quiet_NaN()), ".nan");
  EXPECT_EQ(yaml(std::numeric_limits<double>::infinity()), ".inf");
  EXPECT_EQ(yaml(-std::numeric_limits<double>::infinity()), "-.inf");
  EXPECT_TRUE(vcl::startsWith("checksum_fnv1a64: 0", "checksum_fnv1a64: "));
  EXPECT_FALSE(vcl::startsWith("check", "checksum"));
}

TEST(TextModelFile, TheReaderReadsNumberTokensBetweenLiterals) {
  const std::string line = "  - {x: 1.5, y: -0, n: 42, d: [0.10000000000000001, 1e-40]}";
  vcl::TextLineReader r(line, 7, kDemo);
  r.expect("  - {x: ");
  EXPECT_EQ(r.number<float>(), 1.5f);
  EXPECT_EQ(r.position(), 11u);  // just after "1.5"
  r.expect(", y: ");
  const double minus_zero = r.number<double>();
  EXPECT_EQ(minus_zero, 0.0);
  EXPECT_TRUE(std::signbit(minus_zero));
  r.expect(", n: ");
  EXPECT_EQ(r.number<long long>(), 42);
  r.expect(", d: [");
  EXPECT_EQ(r.number<double>(), 0.1);
  r.expect(", ");
  EXPECT_EQ(r.number<float>(), 1e-40f);  // a subnormal float
  r.expect("]}");
  r.end();
  double v = 0.0;
  EXPECT_TRUE(vcl::TextLineReader::parse<double>("-2.5e3", v));
  EXPECT_EQ(v, -2500.0);
  EXPECT_FALSE(vcl::TextLineReader::parse<double>("2.5x", v));  // not the whole token
  int i = 0;
  EXPECT_FALSE(vcl::TextLineReader::parse<int>("3000000000", i));  // out of range
}

TEST(TextModelFile, ABadTokenIsReportedAtItsColumn) {
  // "a: " is columns 1-3, so the token "12x" starts at column 4.
  const std::string line = "a: 12x, b: inf";
  EXPECT_EQ(demoError([&] {
              vcl::TextLineReader r(line, 3, kDemo);
              r.expect("a: ");
              r.number<int>();
            }),
            "demo file 'd.txt': line 3, column 4: '12x' is not a number");
  // Quoting the line; a non-finite value, at column 12.
  EXPECT_EQ(demoError([&] {
              vcl::TextLineReader r(line, 3, kDemo, vcl::TextLineReader::Quote::kLine);
              r.expect("a: ");
              r.token();
              r.expect(", b: ");
              r.number<double>();
            }),
            "demo file 'd.txt': line 3, column 12: non-finite value 'inf' in \"a: 12x, b: inf\"");
  // A literal that is not there, at column 1; a value that is missing; text left over.
  EXPECT_EQ(demoError([&] { vcl::TextLineReader(line, 9, kDemo).expect("b: "); }),
            "demo file 'd.txt': line 9, column 1: expected 'b: '");
  EXPECT_EQ(demoError([&] {
              vcl::TextLineReader r(line, 9, kDemo);
              r.expect("a:");
              r.token();
            }),
            "demo file 'd.txt': line 9, column 3: expected a value");
  EXPECT_EQ(demoError([&] {
              vcl::TextLineReader r(line, 9, kDemo);
              r.expect("a: 12x");
              r.end();
            }),
            "demo file 'd.txt': line 9, column 7: unexpected text after the value");
}

TEST(TextModelFile, TheChecksumLineCoversEveryByteBeforeIt) {
  // Over no bytes at all, FNV-1a is its offset basis 14695981039346656037 = 0xcbf29ce484222325.
  std::string empty;
  vcl::appendChecksumLine(empty);
  EXPECT_EQ(empty, "checksum_fnv1a64: cbf29ce484222325\n");
  {
    vcl::TextFileLines lines(empty, kDemo);
    lines.takeChecksumLine();
    EXPECT_FALSE(lines.hasNext());
  }
  // Over "a\n": (basis ^ 'a') * prime = 0xaf63dc4c8601ec8c (FNV-1a of "a"), then ^ '\n', * prime.
  std::string file = "a\n";
  vcl::appendChecksumLine(file);
  EXPECT_EQ(file, "a\nchecksum_fnv1a64: 089bdc07b544e7b2\n");
  // The same checksum under an edited byte: a mismatch.
  std::string edited = file;
  edited[0] = 'b';
  EXPECT_EQ(demoError([&] {
              vcl::TextFileLines lines(edited, kDemo);
              lines.take("the 'a' line");
              lines.takeChecksumLine();
            }),
            "demo file 'd.txt': checksum mismatch (stored 089bdc07b544e7b2, computed 08a61e07b54dac5d): the file was "
            "edited or is corrupt");
  // A short checksum, and bytes after the checksum line.
  const std::string short_sum = "checksum_fnv1a64: cbf29ce48422232\n";
  EXPECT_EQ(demoError([&] { vcl::TextFileLines(short_sum, kDemo).takeChecksumLine(); }),
            "demo file 'd.txt': line 1 is not 'checksum_fnv1a64: <16 hex digits>'");
  const std::string trailing = empty + "x";
  EXPECT_EQ(demoError([&] { vcl::TextFileLines(trailing, kDemo).takeChecksumLine(); }),
            "demo file 'd.txt': trailing data after the checksum line (line 1)");
}

TEST(TextModelFile, ATruncatedFileSaysWhereItEnds) {
  const std::string bytes = "# a comment\nformat: demo\nversion: 1";  // the third line has no '\n'
  vcl::TextFileLines lines(bytes, kDemo);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines.offset(1), 12u);
  EXPECT_TRUE(lines.partialLastLine());
  lines.takeFormatLine("demo", "demo");  // skips the comment
  EXPECT_EQ(lines.lineNumber(), 2u);
  EXPECT_EQ(demoError([&] { lines.take("the 'version:' line"); }),
            "demo file 'd.txt': truncated: the file ends in the middle of line 3, where the 'version:' line was "
            "expected");
  const std::string whole_lines = "format: demo\n";
  EXPECT_EQ(demoError([&] {
              vcl::TextFileLines l(whole_lines, kDemo);
              l.take("the 'format:' line");
              l.takeChecksumLine();
            }),
            "demo file 'd.txt': truncated: the file ends before line 2, where the 'checksum_fnv1a64:' line was "
            "expected");
}

TEST(TextModelFile, TheFormatAndVersionLinesAreChecked) {
  const std::string other = "format: other\n";
  EXPECT_EQ(demoError([&] { vcl::TextFileLines(other, kDemo).takeFormatLine("demo", "demo"); }),
            "demo file 'd.txt': wrong format 'other', expected 'demo'");
  const std::string no_format = "# c\nn1: 11\n";
  EXPECT_EQ(demoError([&] { vcl::TextFileLines(no_format, kDemo).takeFormatLine("demo", "demo"); }),
            "demo file 'd.txt': not a demo file: line 2 is not 'format: demo'");
  vcl::TextFileLines lines(other, kDemo);
  lines.checkVersion(1, 1);
  EXPECT_EQ(demoError([&] { lines.checkVersion(2, 1); }),
            "demo file 'd.txt': unsupported format version 2 (this build reads version 1)");
}

TEST(TextModelFile, ReadingAFileRefusesMissingAndEmptyFiles) {
  char tmpl[] = "/tmp/text_model_file_test.XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const fs::path dir = tmpl;
  const std::string path = (dir / "d.txt").string();
  const vcl::TextFileErrorFactory errors = vcl::textFileErrorOf<DemoFileError>(path);
  try {
    vcl::readTextModelFile(path, errors);
    ADD_FAILURE() << "read a missing file";
  } catch (const DemoFileError& e) {
    EXPECT_EQ(std::string(e.what()), "demo file '" + path + "': cannot open for reading: No such file or directory");
  }
  { std::ofstream(path, std::ios::binary); }
  try {
    vcl::readTextModelFile(path, errors);
    ADD_FAILURE() << "read an empty file";
  } catch (const DemoFileError& e) {
    EXPECT_EQ(std::string(e.what()), "demo file '" + path + "': empty file");
  }
  { std::ofstream(path, std::ios::binary) << "a\n"; }
  EXPECT_EQ(vcl::readTextModelFile(path, errors), "a\n");
  fs::remove_all(dir);
}

TEST(TextModelFile, AFactoryThatMakesNothingIsALogicError) {
  const vcl::TextFileErrorFactory nothing = [](const std::string&) { return std::exception_ptr(); };
  EXPECT_THROW(vcl::throwTextFileError(nothing, "p"), std::logic_error);
  EXPECT_THROW(vcl::throwTextFileError(vcl::TextFileErrorFactory(), "p"), std::logic_error);
}

TEST(TextModelFile, ANumberListIsWrittenAsAYamlFlowSequence) {
  std::string out;
  const float v[3] = {0.5f, -2.0f, 1e-3f};
  visual_collision_learning::appendNumberList(out, v, 3);
  EXPECT_EQ(out, "[0.5, -2, 0.00100000005]");
  out.clear();
  visual_collision_learning::appendNumberList(out, v, 0);
  EXPECT_EQ(out, "[]");
}

TEST(TextModelFile, AModelFileMakesItsMissingFolderAndIsWrittenWhole) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("vcl_model_file_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const std::string path = (dir / "models" / "m.yml").string();
  visual_collision_learning::writeModelFile(path, "format: x\n");
  EXPECT_EQ(visual_collision_learning::readWholeFile(path), "format: x\n");
  // A folder that cannot be made: a file stands where it should be.
  const std::string blocked = (dir / "models" / "m.yml" / "n.yml").string();
  try {
    visual_collision_learning::writeModelFile(blocked, "x");
    ADD_FAILURE() << "wrote under a file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot make its folder"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(TextModelFile, ANumberListAndAKeyIntegerReadBackWhatWasWritten) {
  std::string line = "d: ";
  const float v[3] = {0.5f, -2.0f, 1e-3f};
  visual_collision_learning::appendNumberList(line, v, 3);
  const auto errors = [](const std::string& problem) {
    return std::make_exception_ptr(std::runtime_error(problem));
  };
  visual_collision_learning::TextLineReader r(line, 1, errors);
  r.expect("d: ");
  float back[3];
  r.numberList(back, 3);
  r.end();
  EXPECT_EQ(back[0], v[0]);
  EXPECT_EQ(back[2], v[2]);
  visual_collision_learning::TextLineReader short_list(line, 1, errors);
  short_list.expect("d: ");
  float four[4];
  EXPECT_THROW(short_list.numberList(four, 4), std::runtime_error);  // "expected ', '"
  const std::string bytes = "count: 12\ncount: x\n";
  visual_collision_learning::TextFileLines lines(bytes, errors);
  EXPECT_EQ(lines.takeKeyInteger("count: "), 12);
  EXPECT_THROW(lines.takeKeyInteger("count: "), std::runtime_error);
}
