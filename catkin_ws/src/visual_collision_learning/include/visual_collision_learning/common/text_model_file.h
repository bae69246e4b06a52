#pragma once

// The pieces shared by the line-based text model files (the Jacobian grid, the collision features): numbers
// printed so that they read back bit for bit, a line reader that throws the caller's own exception type, a file
// split into lines with byte offsets, and the closing "checksum_fnv1a64: <16 hex digits>" line. ROS-free.

#include <cstddef>
#include <exception>
#include <functional>
#include <string>
#include <vector>

namespace visual_collision_learning {

/// Makes the exception a reader throws for `problem` (the file's own type, e.g. Error(path, problem)).
using TextFileErrorFactory = std::function<std::exception_ptr(const std::string& problem)>;

/// The factory for an exception type constructed as Error(path, problem).
template <typename Error>
TextFileErrorFactory textFileErrorOf(const std::string& path) {
  return [path](const std::string& problem) { return std::make_exception_ptr(Error(path, problem)); };
}

/// Throws what make_error(problem) makes (std::logic_error when it makes nothing).
[[noreturn]] void throwTextFileError(const TextFileErrorFactory& make_error, const std::string& problem);

/// Whether s begins with prefix.
bool startsWith(const std::string& s, const char* prefix);

/// Appends v with 17 significant digits (%.17g; a float: 9, %.9g), independent of the C locale: enough digits
/// for every value to read back bit for bit. Not the shortest such spelling: the file formats fix these digits.
/// Non-finite values come out as std::to_chars spells them ("nan", "inf", "-inf").
void appendNumber(std::string& out, double v);
void appendNumber(std::string& out, float v);
/// appendNumber, except that NaN and the infinities are written in YAML's spelling: .nan, .inf, -.inf.
void appendYamlNumber(std::string& out, double v);

/// Appends "[v0, v1, ...]": n floats as appendNumber writes them (a SIFT descriptor's line).
void appendNumberList(std::string& out, const float* v, std::size_t n);

/// What the last line of every model file begins with.
extern const char kChecksumLinePrefix[];  // "checksum_fnv1a64: "
/// Appends "checksum_fnv1a64: <16 lower-case hex digits>\n": the 64-bit FNV-1a of all of `out` so far.
void appendChecksumLine(std::string& out);

/// The whole file. Throws make_error("cannot open for reading: <strerror>"), ("read error") or ("empty file").
std::string readTextModelFile(const std::string& path, const TextFileErrorFactory& make_error);

/// Reads one line left to right. Every mismatch throws make_error("line <n>, column <c>: <problem>"), followed
/// by ` in "<the line>"` when constructed with Quote::kLine; columns are 1-based bytes.
/// The line must outlive the reader.
class TextLineReader {
 public:
  enum class Quote { kNone, kLine };

  TextLineReader(const std::string& line, std::size_t line_number, TextFileErrorFactory make_error,
                 Quote quote = Quote::kNone);

  /// Skips `literal`; else fails "expected '<literal>'".
  void expect(const char* literal);
  /// The next value: the bytes up to ',', ']', '}', ' ' or the end of the line; fails "expected a value" when
  /// there are none. The position is then just after it.
  std::string token();
  /// The next token as a T (float, double, int or long long), the whole token in std::from_chars' syntax; a
  /// floating-point value must be finite. Fails, at the token's first column, "'<token>' is not a number" or
  /// "non-finite value '<token>'".
  template <typename T>
  T number();
  /// Whether the whole of `token` reads as a T (std::from_chars, in range); v is then that value.
  template <typename T>
  static bool parse(const std::string& token, T& v);
  /// "[v0, v1, ...]" of exactly n floats into out (the line appendNumberList writes); fails as number() does, or
  /// "expected ', '" / "expected ']'" when the count differs.
  void numberList(float* out, std::size_t n);
  /// Fails "unexpected text after the value" unless the whole line has been read.
  void end();

  /// 0-based byte position of what is read next.
  std::size_t position() const { return pos_; }
  /// Throws for `problem` at the current position.
  [[noreturn]] void fail(const std::string& problem) const { failAt(pos_, problem); }
  /// Throws for `problem` at 0-based byte position pos.
  [[noreturn]] void failAt(std::size_t pos, const std::string& problem) const;

 private:
  const std::string& line_;
  std::size_t number_;
  TextFileErrorFactory make_error_;
  Quote quote_;
  std::size_t pos_ = 0;
};

/// The complete ('\n'-terminated, without it) lines of a file and their byte offsets, taken one after the other.
/// `bytes` must outlive this.
class TextFileLines {
 public:
  TextFileLines(const std::string& bytes, TextFileErrorFactory make_error);

  /// Complete lines; bytes after the last '\n' are not one (partialLastLine()).
  std::size_t size() const { return text_.size(); }
  const std::string& text(std::size_t i) const { return text_.at(i); }
  /// Byte offset of line i in the file.
  std::size_t offset(std::size_t i) const { return offset_.at(i); }
  /// Whether bytes follow the last '\n'.
  bool partialLastLine() const { return partial_last_line_; }

  /// 0-based index of the next line to take (= how many were taken).
  std::size_t next() const { return next_; }
  bool hasNext() const { return next_ < text_.size(); }
  /// The next line, not taken; requires hasNext().
  const std::string& peek() const { return text_.at(next_); }
  /// 1-based number of the line taken last.
  std::size_t lineNumber() const { return next_; }
  /// The next line. When there is none, fails "truncated: the file ends {before | in the middle of} line <n>,
  /// where <expected> was expected".
  const std::string& take(const std::string& expected);

  /// Takes the first line that is not a '#' comment, which must be "format: <format>": else fails "not a <kind>
  /// file: line <n> is not 'format: <format>'" or "wrong format '<found>', expected '<format>'".
  void takeFormatLine(const std::string& kind, const std::string& format);
  /// Fails "unsupported format version <found> (this build reads version <supported>)" unless they are equal.
  void checkVersion(long long found, long long supported) const;
  /// Takes the last line, "checksum_fnv1a64: <16 hex digits>" over every byte before it: else fails "line <n> is
  /// not 'checksum_fnv1a64: <16 hex digits>'", "trailing data after the checksum line (line <n>)" or "checksum
  /// mismatch (stored <s>, computed <c>): the file was edited or is corrupt" (or as take() when it is missing).
  void takeChecksumLine();
  /// The next line, "<key><integer>" and nothing else (key with its ": "), e.g. takeKeyInteger("count: ").
  long long takeKeyInteger(const char* key);

  /// A reader of `line` numbered lineNumber() that throws through this file's error factory.
  TextLineReader reader(const std::string& line, TextLineReader::Quote quote = TextLineReader::Quote::kNone) const {
    return TextLineReader(line, lineNumber(), make_error_, quote);
  }
  /// Throws make_error(problem).
  [[noreturn]] void fail(const std::string& problem) const { throwTextFileError(make_error_, problem); }

 private:
  const std::string& bytes_;
  TextFileErrorFactory make_error_;
  std::vector<std::string> text_;
  std::vector<std::size_t> offset_;
  bool partial_last_line_ = false;
  std::size_t next_ = 0;
};

}  // namespace visual_collision_learning
