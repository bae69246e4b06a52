#include "visual_collision_learning/jacobian/jacobian_grid_io.h"

#include "visual_collision_learning/common/atomic_file.h"
#include "visual_collision_learning/common/text_model_file.h"

#include "visual_collision_learning/jacobian/config_error.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace visual_collision_learning {
namespace jacobian {

namespace {

const char kHeaderComment[] = "# visual_collision_learning image-Jacobian grid (q in rad, J in px/rad, dx = J dq)";
const char kCellPrefix[] = "  - ";

// The value grammar of this format, on the shared line reader (built with Quote::kLine: every error quotes the
// line). Errors point just after the offending token.

/// A finite double, or YAML's .nan / .inf / -.inf.
double number(TextLineReader& r) {
  const std::string token = r.token();
  if (token == ".nan") return std::numeric_limits<double>::quiet_NaN();
  if (token == ".inf") return std::numeric_limits<double>::infinity();
  if (token == "-.inf") return -std::numeric_limits<double>::infinity();
  double v = 0.0;
  if (!TextLineReader::parse(token, v) || !std::isfinite(v)) r.fail("'" + token + "' is not a number");
  return v;
}

long long integer(TextLineReader& r) {
  const std::string token = r.token();
  long long v = 0;
  if (!TextLineReader::parse(token, v)) r.fail("'" + token + "' is not an integer");
  return v;
}

int smallInt(TextLineReader& r, long long lo, long long hi, const char* what) {
  const long long v = integer(r);
  if (v < lo || v > hi) r.fail(std::string(what) + " " + std::to_string(v) + " is out of range");
  return static_cast<int>(v);
}

bool boolean(TextLineReader& r) {
  const std::string token = r.token();
  if (token == "true") return true;
  if (token == "false") return false;
  r.fail("'" + token + "' is not true or false");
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
  appendYamlNumber(out, spec.q_min[0]);
  out += ", ";
  appendYamlNumber(out, spec.q_min[1]);
  out += "], q_max: [";
  appendYamlNumber(out, spec.q_max[0]);
  out += ", ";
  appendYamlNumber(out, spec.q_max[1]);
  out += "]}\ncell_count: " + std::to_string(spec.cellCount()) + "\ncells:\n";
  for (int i = 0; i < spec.n1; ++i) {
    for (int j = 0; j < spec.n2; ++j) {
      const JacobianCell& c = grid.cell(i, j);
      out += kCellPrefix;
      out += "{i: " + std::to_string(i) + ", j: " + std::to_string(j) + ", valid: " + (c.valid ? "true" : "false") +
             ", samples: " + std::to_string(c.samples) + ", residual_rms_px: ";
      appendYamlNumber(out, c.residual_rms_px);
      out += ", condition: ";
      appendYamlNumber(out, c.condition);
      out += ", online_updates: " + std::to_string(c.online_updates) + ", J: [";
      appendYamlNumber(out, c.J(0, 0));
      out += ", ";
      appendYamlNumber(out, c.J(0, 1));
      out += ", ";
      appendYamlNumber(out, c.J(1, 0));
      out += ", ";
      appendYamlNumber(out, c.J(1, 1));
      out += "]}\n";
    }
  }
  appendChecksumLine(out);

  try {
    writeFileAtomically(path, out);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("saveJacobianGrid: ") + e.what());
  }
}

JacobianGrid loadJacobianGrid(const std::string& path) {
  const TextFileErrorFactory errors = textFileErrorOf<JacobianGridFileError>(path);
  const std::string bytes = readTextModelFile(path, errors);
  TextFileLines lines(bytes, errors);
  // A reader of the line just taken; its errors quote the line.
  auto reader = [&](const std::string& line) { return lines.reader(line, TextLineReader::Quote::kLine); };

  lines.takeFormatLine("Jacobian grid", kJacobianGridFormat);
  {
    TextLineReader r = reader(lines.take("the 'version:' line"));
    r.expect("version: ");
    const long long version = integer(r);
    r.end();
    lines.checkVersion(version, kJacobianGridFormatVersion);
  }

  JacobianGridSpec spec;
  {
    TextLineReader r = reader(lines.take("the 'spec:' line"));
    r.expect("spec: {n1: ");
    spec.n1 = smallInt(r, std::numeric_limits<int>::min(), std::numeric_limits<int>::max(), "n1");
    r.expect(", n2: ");
    spec.n2 = smallInt(r, std::numeric_limits<int>::min(), std::numeric_limits<int>::max(), "n2");
    r.expect(", q_min: [");
    spec.q_min[0] = number(r);
    r.expect(", ");
    spec.q_min[1] = number(r);
    r.expect("], q_max: [");
    spec.q_max[0] = number(r);
    r.expect(", ");
    spec.q_max[1] = number(r);
    r.expect("]}");
    r.end();
    try {
      spec.validate();
    } catch (const ConfigError& e) {
      throw JacobianGridFileError(path, std::string("spec out of range: ") + e.what());
    }
  }
  {
    TextLineReader r = reader(lines.take("the 'cell_count:' line"));
    r.expect("cell_count: ");
    const long long count = integer(r);
    r.end();
    if (count != spec.cellCount()) {
      throw JacobianGridFileError(path, "wrong cell count: cell_count is " + std::to_string(count) +
                                            " but the spec's n1 x n2 = " + std::to_string(spec.n1) + " x " +
                                            std::to_string(spec.n2) + " = " + std::to_string(spec.cellCount()));
    }
  }
  {
    TextLineReader r = reader(lines.take("the 'cells:' line"));
    r.expect("cells:");
    r.end();
  }

  JacobianGrid grid(spec);
  for (int k = 0; k < spec.cellCount(); ++k) {
    const int i = k / spec.n2;
    const int j = k % spec.n2;
    if (lines.hasNext() && !startsWith(lines.peek(), kCellPrefix)) {
      throw JacobianGridFileError(path, "wrong cell count: " + std::to_string(k) + " cell lines, cell_count is " +
                                            std::to_string(spec.cellCount()) + " (line " +
                                            std::to_string(lines.next() + 1) + " is not a cell)");
    }
    TextLineReader r =
        reader(lines.take("cell line " + std::to_string(k + 1) + " of " + std::to_string(spec.cellCount())));
    r.expect(kCellPrefix);
    r.expect("{i: ");
    const int fi = smallInt(r, 0, spec.n1 - 1, "i");
    r.expect(", j: ");
    const int fj = smallInt(r, 0, spec.n2 - 1, "j");
    if (fi != i || fj != j) {
      r.fail("cell (" + std::to_string(fi) + ", " + std::to_string(fj) + ") where (" + std::to_string(i) + ", " +
             std::to_string(j) + ") belongs (cells are row-major)");
    }
    JacobianCell cell;
    r.expect(", valid: ");
    cell.valid = boolean(r);
    r.expect(", samples: ");
    cell.samples = smallInt(r, 0, std::numeric_limits<int>::max(), "samples");
    r.expect(", residual_rms_px: ");
    cell.residual_rms_px = number(r);
    r.expect(", condition: ");
    cell.condition = number(r);
    r.expect(", online_updates: ");
    cell.online_updates = smallInt(r, 0, std::numeric_limits<int>::max(), "online_updates");
    r.expect(", J: [");
    for (int e = 0; e < 4; ++e) {
      if (e > 0) r.expect(", ");
      cell.J(e / 2, e % 2) = number(r);
    }
    r.expect("]}");
    r.end();
    if (cell.valid && !cell.J.allFinite()) {
      r.fail("cell (" + std::to_string(i) + ", " + std::to_string(j) +
             ") is valid but its J is not finite (NaN or inf)");
    }
    grid.setCell(i, j, cell);
  }
  if (lines.hasNext() && startsWith(lines.peek(), kCellPrefix)) {
    throw JacobianGridFileError(
        path, "wrong cell count: more cell lines than cell_count = " + std::to_string(spec.cellCount()));
  }
  lines.takeChecksumLine();
  return grid;
}

}  // namespace jacobian
}  // namespace visual_collision_learning
