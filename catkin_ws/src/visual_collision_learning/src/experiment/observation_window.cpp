#include "visual_collision_learning/experiment/observation_window.h"

#include <stdexcept>

namespace visual_collision_learning {
namespace experiment {

ObservationWindow::ObservationWindow(std::size_t depth) : depth_(depth) {
  if (depth_ == 0) throw std::invalid_argument("ObservationWindow: depth must be >= 1 command");
}

void ObservationWindow::beforeSend() { settle(depth_ - 1); }

void ObservationWindow::sent() { entries_.emplace_back(); }

void ObservationWindow::observe(Wait wait) {
  entries_.push_back(std::move(wait));
  if (depth_ == 1) settle(0);
}

void ObservationWindow::drain() { settle(0); }

void ObservationWindow::settle(std::size_t keep) {
  while (entries_.size() > keep) {
    // The first command with a wait vouches for itself and every command before it.
    std::size_t k = 0;
    while (k < entries_.size() && !entries_[k]) ++k;
    if (k == entries_.size()) {  // moves alone: nothing to wait for, and nothing later can vouch for them any more
      entries_.erase(entries_.begin(), entries_.end() - static_cast<std::ptrdiff_t>(keep));
      return;
    }
    Wait wait = std::move(entries_[k]);
    entries_.erase(entries_.begin(), entries_.begin() + static_cast<std::ptrdiff_t>(k + 1));
    wait();  // may throw (a port gave up): the phase ends, the remaining waits are dropped
  }
}

}  // namespace experiment
}  // namespace visual_collision_learning
