#include "visual_collision_learning/planning/planner_model.h"

#include "visual_collision_learning/common/atomic_file.h"
#include "visual_collision_learning/common/text_model_file.h"
#include "visual_collision_learning/planning/config_error.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace visual_collision_learning {
namespace planning {

namespace {

const char kHeaderComment[] =
    "# visual_collision_learning planner model (image grid in px, blocked transitions by cell and action)";

const char* const kActionNames[kActionCount] = {"up", "down", "left", "right"};

}  // namespace

std::string gridMismatch(const ImageGrid& file, int m1, int m2, const ImageGrid* fixed) {
  auto text = [](const ImageGrid& g) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "%d x %d cells over x [%.6g, %.6g], y [%.6g, %.6g] px", g.m1, g.m2, g.x_min,
                  g.x_max, g.y_min, g.y_max);
    return std::string(buf);
  };
  const double tolerance = 1e-9;
  if (fixed != nullptr) {
    const bool same = file.m1 == fixed->m1 && file.m2 == fixed->m2 && std::abs(file.x_min - fixed->x_min) <= tolerance &&
                      std::abs(file.x_max - fixed->x_max) <= tolerance && std::abs(file.y_min - fixed->y_min) <= tolerance &&
                      std::abs(file.y_max - fixed->y_max) <= tolerance;
    return same ? "" : "for another grid: its grid is " + text(file) + ", the configured one " + text(*fixed);
  }
  if (file.m1 == m1 && file.m2 == m2) return "";
  return "for another grid: its grid is " + text(file) + ", the configured one has " + std::to_string(m1) + " x " +
         std::to_string(m2) + " cells";
}

void savePlannerModel(const PlannerModel& model, const std::string& path) {
  const ImageGrid& g = model.grid;
  std::string out = kHeaderComment;
  out += "\nformat: ";
  out += kPlannerModelFormat;
  out += "\nversion: " + std::to_string(kPlannerModelFormatVersion) + "\ngrid: {x_min: ";
  appendNumber(out, g.x_min);
  out += ", x_max: ";
  appendNumber(out, g.x_max);
  out += ", y_min: ";
  appendNumber(out, g.y_min);
  out += ", y_max: ";
  appendNumber(out, g.y_max);
  out += ", m1: " + std::to_string(g.m1) + ", m2: " + std::to_string(g.m2) + "}\n";
  out += "blocked_count: " + std::to_string(model.blocked.size()) + "\nblocked:\n";
  for (const auto& [cell, action] : model.blocked) {
    out += "  - {cell: " + std::to_string(cell) + ", action: " + kActionNames[static_cast<int>(action)] + "}\n";
  }
  appendChecksumLine(out);
  try {
    writeFileAtomically(path, out);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("savePlannerModel: ") + e.what());
  }
}

PlannerModel loadPlannerModel(const std::string& path) {
  const TextFileErrorFactory errors = textFileErrorOf<PlannerModelFileError>(path);
  const std::string bytes = readTextModelFile(path, errors);
  TextFileLines lines(bytes, errors);
  auto reader = [&](const std::string& line) { return lines.reader(line, TextLineReader::Quote::kLine); };

  lines.takeFormatLine("planner model", kPlannerModelFormat);
  {
    TextLineReader r = reader(lines.take("the 'version:' line"));
    r.expect("version: ");
    const long long version = r.number<long long>();
    r.end();
    lines.checkVersion(version, kPlannerModelFormatVersion);
  }
  PlannerModel model;
  {
    TextLineReader r = reader(lines.take("the 'grid:' line"));
    r.expect("grid: {x_min: ");
    model.grid.x_min = r.number<double>();
    r.expect(", x_max: ");
    model.grid.x_max = r.number<double>();
    r.expect(", y_min: ");
    model.grid.y_min = r.number<double>();
    r.expect(", y_max: ");
    model.grid.y_max = r.number<double>();
    r.expect(", m1: ");
    model.grid.m1 = r.number<int>();
    r.expect(", m2: ");
    model.grid.m2 = r.number<int>();
    r.expect("}");
    r.end();
    try {
      model.grid.validate();
    } catch (const ConfigError& e) {
      throw PlannerModelFileError(path, std::string("grid out of range: ") + e.what());
    }
  }
  long long count = 0;
  {
    TextLineReader r = reader(lines.take("the 'blocked_count:' line"));
    r.expect("blocked_count: ");
    count = r.number<long long>();
    r.end();
    if (count < 0 || count > 4LL * model.grid.cellCount()) {
      throw PlannerModelFileError(path, "blocked_count " + std::to_string(count) + " is out of range");
    }
  }
  {
    TextLineReader r = reader(lines.take("the 'blocked:' line"));
    r.expect("blocked:");
    r.end();
  }
  for (long long k = 0; k < count; ++k) {
    TextLineReader r = reader(lines.take("a blocked transition"));
    r.expect("  - {cell: ");
    const std::size_t at = r.position();
    const int cell = r.number<int>();
    if (cell < 0 || cell >= model.grid.cellCount()) r.failAt(at, "cell " + std::to_string(cell) + " is outside the grid");
    r.expect(", action: ");
    const std::size_t action_at = r.position();
    const std::string name = r.token();
    int action = 0;
    while (action < kActionCount && name != kActionNames[action]) ++action;
    if (action == kActionCount) r.failAt(action_at, "unknown action '" + name + "' (up, down, left or right)");
    if (!neighbour(model.grid, cell, static_cast<Action>(action))) {
      r.failAt(action_at, "'" + name + "' from cell " + std::to_string(cell) + " leaves the grid: no transition to block");
    }
    r.expect("}");
    r.end();
    model.blocked.emplace_back(cell, static_cast<Action>(action));
  }
  lines.takeChecksumLine();
  return model;
}

}  // namespace planning
}  // namespace visual_collision_learning
