#pragma once

#include "visual_collision_learning/experiment/config_source.h"
#include "visual_collision_learning/experiment/ports.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace experiment {

/// One phase of the experiment (body acquisition, Jacobian learning, ...): a ROS-free procedure that
/// talks to the arm, perception and the scene through the ports of a PhaseContext only, so the same code
/// runs against ROS (ExperimentDriver), against a fake arm in a unit test, and in one process against
/// sim::Simulator and the vision core.
class Phase {
 public:
  virtual ~Phase() = default;
  /// Runs to the end. @throws PortError (a port gave up) or ConfigError (a config value does not fit the
  /// arm, e.g. probes larger than its joint range); the driver stops the run with the message.
  virtual void run(PhaseContext& context) = 0;
};

/// A phase's entry in the registry: its name (phases:=), a line for people, and its factory, which reads
/// the phase's section of the config and throws ConfigError naming a missing or bad value.
struct PhaseInfo {
  std::string name;
  std::string summary;
  std::function<std::unique_ptr<Phase>(ConfigSource& config)> make;
};

/// Every phase, in the order `all` runs them.
const std::vector<PhaseInfo>& phaseRegistry();

/// The registry entry named `name`. @throws ConfigError("phases", ...) listing the known names.
const PhaseInfo& findPhase(const std::string& name);

/// Parses a phases:= value: names separated by commas (blanks trimmed, empty items skipped) or "all".
/// @throws ConfigError("phases", ...) for an unknown name, a repeated one, or an empty list.
std::vector<std::string> parsePhaseList(const std::string& text);

/// Clears the workspace of obstacles through the scene port, or, on a real arm (no scene port), asks the
/// person at the arm to (a warning on the console).
void clearWorkspace(PhaseContext& context);

/// The phases of one run, made from their config sections by the registry's factories.
struct PlannedPhase {
  std::string name;
  std::unique_ptr<Phase> phase;
};

/// Makes every phase named in `names` with `section(name)`, its config section, before anything runs, so
/// a bad value stops the run before the first command. @throws ConfigError naming the value.
std::vector<PlannedPhase> makePhases(const std::vector<std::string>& names,
                                     const std::function<ConfigSource&(const std::string& name)>& section);

/// Runs the phases in order, each announced on the console. @throws std::runtime_error "phase <name>: <why>"
/// when one fails; the phases before it have finished (and their learners have saved their models).
void runPhases(std::vector<PlannedPhase>& phases, PhaseContext& context);

}  // namespace experiment
}  // namespace visual_collision_learning
