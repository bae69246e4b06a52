// The one list of phases: phases:=, the driver's config sections and the console progress come from it.
#include "visual_collision_learning/experiment/phase.h"

#include "visual_collision_learning/common/config_error.h"
#include "visual_collision_learning/experiment/phases/avoidance_phase.h"
#include "visual_collision_learning/experiment/phases/body_acquisition_phase.h"
#include "visual_collision_learning/experiment/phases/collision_learning_phase.h"
#include "visual_collision_learning/experiment/phases/jacobian_learning_phase.h"
#include "visual_collision_learning/experiment/phases/reaching_phase.h"

#include <algorithm>
#include <sstream>

namespace visual_collision_learning {
namespace experiment {

const std::vector<PhaseInfo>& phaseRegistry() {
  static const std::vector<PhaseInfo> registry = {
      {"body_acquisition", "where the body is: small random probes, SIFT motion clustering (paper Sec. 4.2)",
       &makeBodyAcquisitionPhase},
      {"jacobian_learning", "how commands move it: the image Jacobian over a joint grid (paper Sec. 3.2, 4.2)",
       &makeJacobianLearningPhase},
      {"collision_learning", "what a collision looks like: switched models, memorised features (paper Sec. 3.3, 4.3)",
       &makeCollisionLearningPhase},
      {"reaching", "how to move: value iteration on the image grid, dq = J^-1 dx (paper Sec. 3.4, 4.4, Fig. 9)",
       &makeReachingPhase},
      {"avoidance", "around a box: blocked transitions learnt on contact, planned around (paper Sec. 4.4, Fig. 10)",
       &makeAvoidancePhase},
  };
  return registry;
}

namespace {

std::string knownNames() {
  std::string names;
  for (const PhaseInfo& p : phaseRegistry()) names += (names.empty() ? "" : ", ") + p.name;
  return names;
}

}  // namespace

const PhaseInfo& findPhase(const std::string& name) {
  for (const PhaseInfo& p : phaseRegistry()) {
    if (p.name == name) return p;
  }
  throw ConfigError("phases", "unknown phase '" + name + "' (known: " + knownNames() + ", or all)");
}

std::vector<std::string> parsePhaseList(const std::string& text) {
  std::vector<std::string> names;
  std::stringstream list(text);
  for (std::string name; std::getline(list, name, ',');) {
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t") + 1);
    if (name.empty()) continue;
    if (name == "all") {
      for (const PhaseInfo& p : phaseRegistry()) names.push_back(p.name);
      continue;
    }
    findPhase(name);
    names.push_back(name);
  }
  if (names.empty()) throw ConfigError("phases", "no phase to run (known: " + knownNames() + ", or all)");
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (std::count(names.begin(), names.end(), names[i]) > 1) {
      throw ConfigError("phases", "phase '" + names[i] + "' is listed twice");
    }
  }
  return names;
}

}  // namespace experiment
}  // namespace visual_collision_learning
