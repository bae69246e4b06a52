#include "visual_collision_learning/jacobian/jacobian_grid_io.h"

#include "visual_collision_learning/common/atomic_file.h"
#include "visual_collision_learning/common/checksum.h"

#include "visual_collision_learning/jacobian/config_error.h"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <vector>

namespace visual_collision_learning {
namespace jacobian {

namespace {

const char kHeaderComment[] = "# visual_collision_learning image-Jacobian grid (q in rad, J in px/rad, dx = J dq)";
const char kCellPrefix[] = "  - ";
const char kChecksumKey[] = "checksum_fnv1a64: ";


/// %.17g (enough digits for every double to read back bit for bit), independent of the C locale; YAML's spelling of
/// the non-finite values.
void putDouble(std::string& out, double v) {
  if (std::isnan(v)) {
    out += ".nan";
  } else if (std::isinf(v)) {
    out += v > 0 ? ".inf" : "-.inf";
  } else {
    char buf[40];
    const auto r = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, 17);
    out.append(buf, r.ptr);
  }
}

bool startsWith(const std::string& s, const char* prefix) { return s.compare(0, std::strlen(prefix), prefix) == 0; }

/// Reads one line of the format left to right; every mismatch throws a JacobianGridFileError naming the line.
class LineReader {
 public:
  LineReader(const std::string& path, const std::string& line, int line_number)
      : path_(path), line_(line), number_(line_number) {}

  void expect(const char* literal) {
    const std::size_t n = std::strlen(literal);
    if (line_.compare(pos_, n, literal) != 0) fail(std::string("expected '") + literal + "'");
    pos_ += n;
  }

  double number() {
    const std::string token = nextToken();
    if (token == ".nan") return std::numeric_limits<double>::quiet_NaN();
    if (token == ".inf") return std::numeric_limits<double>::infinity();
    if (token == "-.inf") return -std::numeric_limits<double>::infinity();
    double v = 0.0;
    const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
    if (r.ec != std::errc() || r.ptr != token.data() + token.size() || !std::isfinite(v)) {
      fail("'" + token + "' is not a number");
    }
    return v;
  }

  long long integer() {
    const std::string token = nextToken();
    long long v = 0;
    const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
    if (r.ec != std::errc() || r.ptr != token.data() + token.size()) fail("'" + token + "' is not an integer");
    return v;
  }

  int smallInt(long long lo, long long hi, const char* what) {
    const long long v = integer();
    if (v < lo || v > hi) fail(std::string(what) + " " + std::to_string(v) + " is out of range");
    return static_cast<int>(v);
  }

  bool boolean() {
    const std::string token = nextToken();
    if (token == "true") return true;
    if (token == "false") return false;
    fail("'" + token + "' is not true or false");
    return false;
  }

  void end() {
    if (pos_ != line_.size()) fail("unexpected text after the value");
  }

  [[noreturn]] void fail(const std::string& problem) const {
    std::ostringstream why;
    why << "line " << number_ << ", column " << pos_ + 1 << ": " << problem << " in \"" << line_ << "\"";
    throw JacobianGridFileError(path_, why.str());
  }

 private:
  std::string nextToken() {
    const std::size_t begin = pos_;
    while (pos_ < line_.size() && line_[pos_] != ',' && line_[pos_] != ']' && line_[pos_] != '}' &&
           line_[pos_] != ' ') {
      ++pos_;
    }
    if (pos_ == begin) fail("expected a value");
    return line_.substr(begin, pos_ - begin);
  }

  const std::string& path_;
  const std::string& line_;
  int number_;
  std::size_t pos_ = 0;
};

/// The complete ('\n'-terminated) lines of a file, with their byte offsets.
struct Lines {
  std::vector<std::string> text;
  std::vector<std::size_t> offset;
  bool partial_last_line = false;  ///< bytes after the last '\n'
};

Lines splitLines(const std::string& bytes) {
  Lines lines;
  std::size_t begin = 0;
  while (begin < bytes.size()) {
    const std::size_t nl = bytes.find('\n', begin);
    if (nl == std::string::npos) {
      lines.partial_last_line = true;
      break;
    }
    lines.text.push_back(bytes.substr(begin, nl - begin));
    lines.offset.push_back(begin);
    begin = nl + 1;
  }
  return lines;
}

}  // namespace

void saveJacobianGrid(const JacobianGrid& grid, const std::string& path) {
  const JacobianGridSpec& spec = grid.spec();
  std::string out;
  out.reserve(200 + 160 * static_cast<std::size_t>(spec.cellCount()));
  out += kHeaderComment;
  out += "\nformat: ";
  out += kJacobianGridFormat;
  out += "\nversion: " + std::to_string(kJacobianGridFormatVersion);
  out += "\nspec: {n1: " + std::to_string(spec.n1) + ", n2: " + std::to_string(spec.n2) + ", q_min: [";
  putDouble(out, spec.q_min[0]);
  out += ", ";
  putDouble(out, spec.q_min[1]);
  out += "], q_max: [";
  putDouble(out, spec.q_max[0]);
  out += ", ";
  putDouble(out, spec.q_max[1]);
  out += "]}\ncell_count: " + std::to_string(spec.cellCount()) + "\ncells:\n";
  for (int i = 0; i < spec.n1; ++i) {
    for (int j = 0; j < spec.n2; ++j) {
      const JacobianCell& c = grid.cell(i, j);
      out += kCellPrefix;
      out += "{i: " + std::to_string(i) + ", j: " + std::to_string(j) + ", valid: " + (c.valid ? "true" : "false") +
             ", samples: " + std::to_string(c.samples) + ", residual_rms_px: ";
      putDouble(out, c.residual_rms_px);
      out += ", condition: ";
      putDouble(out, c.condition);
      out += ", online_updates: " + std::to_string(c.online_updates) + ", J: [";
      putDouble(out, c.J(0, 0));
      out += ", ";
      putDouble(out, c.J(0, 1));
      out += ", ";
      putDouble(out, c.J(1, 0));
      out += ", ";
      putDouble(out, c.J(1, 1));
      out += "]}\n";
    }
  }
  out += kChecksumKey + toHex64(fnv1a64(out.data(), out.size())) + "\n";

  try {
    writeFileAtomically(path, out);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("saveJacobianGrid: ") + e.what());
  }
}

JacobianGrid loadJacobianGrid(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw JacobianGridFileError(path, std::string("cannot open for reading: ") + std::strerror(errno));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw JacobianGridFileError(path, "read error");
  if (bytes.empty()) throw JacobianGridFileError(path, "empty file");

  const Lines lines = splitLines(bytes);
  std::size_t next = 0;
  // The next complete line, or a "truncated" error saying what was expected there.
  auto take = [&](const std::string& expected) -> const std::string& {
    if (next >= lines.text.size()) {
      std::ostringstream why;
      why << "truncated: the file ends " << (lines.partial_last_line ? "in the middle of" : "before") << " line "
          << next + 1 << ", where " << expected << " was expected";
      throw JacobianGridFileError(path, why.str());
    }
    return lines.text[next++];
  };
  auto line_number = [&]() { return static_cast<int>(next); };  // 1-based number of the line just taken

  std::string line = take("the 'format:' line");
  while (startsWith(line, "#")) line = take("the 'format:' line");
  if (!startsWith(line, "format: ")) {
    throw JacobianGridFileError(path, "not a Jacobian grid file: line " + std::to_string(line_number()) +
                                          " is not 'format: " + kJacobianGridFormat + "'");
  }
  if (line.substr(8) != kJacobianGridFormat) {
    throw JacobianGridFileError(path, "wrong format '" + line.substr(8) + "', expected '" + kJacobianGridFormat + "'");
  }
  {
    const std::string& v = take("the 'version:' line");
    LineReader r(path, v, line_number());
    r.expect("version: ");
    const long long version = r.integer();
    r.end();
    if (version != kJacobianGridFormatVersion) {
      throw JacobianGridFileError(path, "unsupported format version " + std::to_string(version) +
                                            " (this build reads version " + std::to_string(kJacobianGridFormatVersion) +
                                            ")");
    }
  }

  JacobianGridSpec spec;
  {
    const std::string& s = take("the 'spec:' line");
    LineReader r(path, s, line_number());
    r.expect("spec: {n1: ");
    spec.n1 = r.smallInt(std::numeric_limits<int>::min(), std::numeric_limits<int>::max(), "n1");
    r.expect(", n2: ");
    spec.n2 = r.smallInt(std::numeric_limits<int>::min(), std::numeric_limits<int>::max(), "n2");
    r.expect(", q_min: [");
    spec.q_min[0] = r.number();
    r.expect(", ");
    spec.q_min[1] = r.number();
    r.expect("], q_max: [");
    spec.q_max[0] = r.number();
    r.expect(", ");
    spec.q_max[1] = r.number();
    r.expect("]}");
    r.end();
    try {
      spec.validate();
    } catch (const ConfigError& e) {
      throw JacobianGridFileError(path, std::string("spec out of range: ") + e.what());
    }
  }
  {
    const std::string& c = take("the 'cell_count:' line");
    LineReader r(path, c, line_number());
    r.expect("cell_count: ");
    const long long count = r.integer();
    r.end();
    if (count != spec.cellCount()) {
      throw JacobianGridFileError(path, "wrong cell count: cell_count is " + std::to_string(count) +
                                            " but the spec's n1 x n2 = " + std::to_string(spec.n1) + " x " +
                                            std::to_string(spec.n2) + " = " + std::to_string(spec.cellCount()));
    }
  }
  {
    LineReader r(path, take("the 'cells:' line"), line_number());
    r.expect("cells:");
    r.end();
  }

  JacobianGrid grid(spec);
  for (int k = 0; k < spec.cellCount(); ++k) {
    const int i = k / spec.n2;
    const int j = k % spec.n2;
    const std::string expected = "cell line " + std::to_string(k + 1) + " of " + std::to_string(spec.cellCount());
    if (next < lines.text.size() && !startsWith(lines.text[next], kCellPrefix)) {
      throw JacobianGridFileError(path, "wrong cell count: " + std::to_string(k) + " cell lines, cell_count is " +
                                            std::to_string(spec.cellCount()) + " (line " + std::to_string(next + 1) +
                                            " is not a cell)");
    }
    const std::string& text = take(expected);
    LineReader r(path, text, line_number());
    r.expect(kCellPrefix);
    r.expect("{i: ");
    const int fi = r.smallInt(0, spec.n1 - 1, "i");
    r.expect(", j: ");
    const int fj = r.smallInt(0, spec.n2 - 1, "j");
    if (fi != i || fj != j) {
      r.fail("cell (" + std::to_string(fi) + ", " + std::to_string(fj) + ") where (" + std::to_string(i) + ", " +
             std::to_string(j) + ") belongs (cells are row-major)");
    }
    JacobianCell cell;
    r.expect(", valid: ");
    cell.valid = r.boolean();
    r.expect(", samples: ");
    cell.samples = r.smallInt(0, std::numeric_limits<int>::max(), "samples");
    r.expect(", residual_rms_px: ");
    cell.residual_rms_px = r.number();
    r.expect(", condition: ");
    cell.condition = r.number();
    r.expect(", online_updates: ");
    cell.online_updates = r.smallInt(0, std::numeric_limits<int>::max(), "online_updates");
    r.expect(", J: [");
    for (int e = 0; e < 4; ++e) {
      if (e > 0) r.expect(", ");
      cell.J(e / 2, e % 2) = r.number();
    }
    r.expect("]}");
    r.end();
    if (cell.valid && !cell.J.allFinite()) {
      r.fail("cell (" + std::to_string(i) + ", " + std::to_string(j) +
             ") is valid but its J is not finite (NaN or inf)");
    }
    grid.setCell(i, j, cell);
  }
  if (next < lines.text.size() && startsWith(lines.text[next], kCellPrefix)) {
    throw JacobianGridFileError(
        path, "wrong cell count: more cell lines than cell_count = " + std::to_string(spec.cellCount()));
  }

  const std::string& checksum_line = take("the 'checksum_fnv1a64:' line");
  const std::size_t checksum_offset = lines.offset[next - 1];
  if (!startsWith(checksum_line, kChecksumKey) || checksum_line.size() != std::strlen(kChecksumKey) + 16) {
    throw JacobianGridFileError(
        path, "line " + std::to_string(line_number()) + " is not 'checksum_fnv1a64: <16 hex digits>'");
  }
  if (next != lines.text.size() || lines.partial_last_line) {
    throw JacobianGridFileError(path,
                                "trailing data after the checksum line (line " + std::to_string(line_number()) + ")");
  }
  const std::string stored = checksum_line.substr(std::strlen(kChecksumKey));
  const std::string actual = toHex64(fnv1a64(bytes.data(), checksum_offset));
  if (stored != actual) {
    throw JacobianGridFileError(
        path, "checksum mismatch (stored " + stored + ", computed " + actual + "): the file was edited or is corrupt");
  }
  return grid;
}

}  // namespace jacobian
}  // namespace visual_collision_learning
