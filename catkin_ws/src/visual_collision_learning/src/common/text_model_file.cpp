#include "visual_collision_learning/common/text_model_file.h"

#include "visual_collision_learning/common/checksum.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <type_traits>

namespace visual_collision_learning {

const char kChecksumLinePrefix[] = "checksum_fnv1a64: ";

void throwTextFileError(const TextFileErrorFactory& make_error, const std::string& problem) {
  const std::exception_ptr e = make_error ? make_error(problem) : nullptr;
  if (e) std::rethrow_exception(e);
  throw std::logic_error("text model file error without an exception: " + problem);
}

bool startsWith(const std::string& s, const char* prefix) { return s.compare(0, std::strlen(prefix), prefix) == 0; }

namespace {

template <typename T>
void appendDigits(std::string& out, T v, int digits) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, digits);
  out.append(buf, r.ptr);
}

}  // namespace

void appendNumber(std::string& out, double v) { appendDigits(out, v, 17); }

void appendNumber(std::string& out, float v) { appendDigits(out, v, 9); }

void appendYamlNumber(std::string& out, double v) {
  if (std::isnan(v)) {
    out += ".nan";
  } else if (std::isinf(v)) {
    out += v > 0 ? ".inf" : "-.inf";
  } else {
    appendNumber(out, v);
  }
}

void appendNumberList(std::string& out, const float* v, std::size_t n) {
  out += '[';
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) out += ", ";
    appendNumber(out, v[i]);
  }
  out += ']';
}

void TextLineReader::numberList(float* out, std::size_t n) {
  expect("[");
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) expect(", ");
    out[i] = number<float>();
  }
  expect("]");
}

long long TextFileLines::takeKeyInteger(const char* key) {
  TextLineReader r = reader(take(std::string("the '") + key + "' line"));
  r.expect(key);
  const long long v = r.number<long long>();
  r.end();
  return v;
}

void appendChecksumLine(std::string& out) {
  out += kChecksumLinePrefix + toHex64(fnv1a64(out.data(), out.size())) + "\n";
}

std::string readTextModelFile(const std::string& path, const TextFileErrorFactory& make_error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throwTextFileError(make_error, std::string("cannot open for reading: ") + std::strerror(errno));
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throwTextFileError(make_error, "read error");
  if (bytes.empty()) throwTextFileError(make_error, "empty file");
  return bytes;
}

// ---------------------------------------------------------------------------------------------- TextLineReader

TextLineReader::TextLineReader(const std::string& line, std::size_t line_number, TextFileErrorFactory make_error,
                               Quote quote)
    : line_(line), number_(line_number), make_error_(std::move(make_error)), quote_(quote) {}

void TextLineReader::expect(const char* literal) {
  const std::size_t n = std::strlen(literal);
  if (line_.compare(pos_, n, literal) != 0) fail(std::string("expected '") + literal + "'");
  pos_ += n;
}

std::string TextLineReader::token() {
  const std::size_t begin = pos_;
  while (pos_ < line_.size() && line_[pos_] != ',' && line_[pos_] != ']' && line_[pos_] != '}' &&
         line_[pos_] != ' ') {
    ++pos_;
  }
  if (pos_ == begin) fail("expected a value");
  return line_.substr(begin, pos_ - begin);
}

template <typename T>
bool TextLineReader::parse(const std::string& token, T& v) {
  const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
  return r.ec == std::errc() && r.ptr == token.data() + token.size();
}

template <typename T>
T TextLineReader::number() {
  const std::size_t start = pos_;
  const std::string t = token();
  T v = 0;
  if (!parse(t, v)) failAt(start, "'" + t + "' is not a number");
  if constexpr (std::is_floating_point<T>::value) {
    if (!std::isfinite(v)) failAt(start, "non-finite value '" + t + "'");
  }
  return v;
}

template bool TextLineReader::parse<float>(const std::string&, float&);
template bool TextLineReader::parse<double>(const std::string&, double&);
template bool TextLineReader::parse<int>(const std::string&, int&);
template bool TextLineReader::parse<long long>(const std::string&, long long&);
template float TextLineReader::number<float>();
template double TextLineReader::number<double>();
template int TextLineReader::number<int>();
template long long TextLineReader::number<long long>();

void TextLineReader::end() {
  if (pos_ != line_.size()) fail("unexpected text after the value");
}

void TextLineReader::failAt(std::size_t pos, const std::string& problem) const {
  std::ostringstream why;
  why << "line " << number_ << ", column " << pos + 1 << ": " << problem;
  if (quote_ == Quote::kLine) why << " in \"" << line_ << "\"";
  throwTextFileError(make_error_, why.str());
}

// ----------------------------------------------------------------------------------------------- TextFileLines

TextFileLines::TextFileLines(const std::string& bytes, TextFileErrorFactory make_error)
    : bytes_(bytes), make_error_(std::move(make_error)) {
  std::size_t begin = 0;
  while (begin < bytes.size()) {
    const std::size_t nl = bytes.find('\n', begin);
    if (nl == std::string::npos) {
      partial_last_line_ = true;
      break;
    }
    text_.push_back(bytes.substr(begin, nl - begin));
    offset_.push_back(begin);
    begin = nl + 1;
  }
}

const std::string& TextFileLines::take(const std::string& expected) {
  if (next_ >= text_.size()) {
    std::ostringstream why;
    why << "truncated: the file ends " << (partial_last_line_ ? "in the middle of" : "before") << " line "
        << next_ + 1 << ", where " << expected << " was expected";
    fail(why.str());
  }
  return text_[next_++];
}

void TextFileLines::takeFormatLine(const std::string& kind, const std::string& format) {
  const char* expected = "the 'format:' line";
  const std::string* line = &take(expected);
  while (startsWith(*line, "#")) line = &take(expected);
  if (!startsWith(*line, "format: ")) {
    fail("not a " + kind + " file: line " + std::to_string(lineNumber()) + " is not 'format: " + format + "'");
  }
  const std::string found = line->substr(8);
  if (found != format) fail("wrong format '" + found + "', expected '" + format + "'");
}

void TextFileLines::checkVersion(long long found, long long supported) const {
  if (found != supported) {
    fail("unsupported format version " + std::to_string(found) + " (this build reads version " +
         std::to_string(supported) + ")");
  }
}

void TextFileLines::takeChecksumLine() {
  const std::string& line = take("the 'checksum_fnv1a64:' line");
  const std::size_t checksum_offset = offset_[next_ - 1];
  const std::size_t prefix = std::strlen(kChecksumLinePrefix);
  if (!startsWith(line, kChecksumLinePrefix) || line.size() != prefix + 16) {
    fail("line " + std::to_string(lineNumber()) + " is not 'checksum_fnv1a64: <16 hex digits>'");
  }
  if (hasNext() || partial_last_line_) {
    fail("trailing data after the checksum line (line " + std::to_string(lineNumber()) + ")");
  }
  const std::string stored = line.substr(prefix);
  const std::string actual = toHex64(fnv1a64(bytes_.data(), checksum_offset));
  if (stored != actual) {
    fail("checksum mismatch (stored " + stored + ", computed " + actual + "): the file was edited or is corrupt");
  }
}

}  // namespace visual_collision_learning
