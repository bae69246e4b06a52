#include "visual_collision_learning/experiment/phase.h"

#include <chrono>
#include <cstdio>

namespace visual_collision_learning {
namespace experiment {

void clearWorkspace(PhaseContext& context) {
  if (context.scene) {
    context.scene->setObstacles({});
  } else {
    context.progress.warn("no scene port (a real arm?): make sure the workspace is clear of obstacles");
  }
}

std::vector<PlannedPhase> makePhases(const std::vector<std::string>& names,
                                     const std::function<ConfigSource&(const std::string& name)>& section) {
  std::vector<PlannedPhase> phases;
  for (const std::string& name : names) phases.push_back({name, findPhase(name).make(section(name))});
  return phases;
}

void runPhases(std::vector<PlannedPhase>& phases, PhaseContext& context) {
  for (std::size_t k = 0; k < phases.size(); ++k) {
    const PhaseInfo& info = findPhase(phases[k].name);
    context.progress.info("phase " + std::to_string(k + 1) + "/" + std::to_string(phases.size()) + ": " + info.name +
                          " - " + info.summary);
    const auto start = std::chrono::steady_clock::now();
    try {
      phases[k].phase->run(context);
    } catch (const std::exception& e) {
      throw std::runtime_error("phase " + info.name + ": " + e.what());
    }
    char line[160];
    std::snprintf(line, sizeof(line), "phase %s done in %.1f s", info.name.c_str(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    context.progress.info(line);
  }
}

}  // namespace experiment
}  // namespace visual_collision_learning
