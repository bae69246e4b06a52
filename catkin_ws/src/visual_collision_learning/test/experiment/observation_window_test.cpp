// The window that lets the open-loop phases send ahead of the learners: waits in send order, a bounded lead.
#include "visual_collision_learning/experiment/observation_window.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace ex = visual_collision_learning::experiment;

namespace {

/// Sends `commands` through a window of `depth`: even ones observed, odd ones only sent (repositioning moves).
/// Records the order of the waits and how many commands were sent when each ran.
struct Sender {
  std::vector<int> waited;
  std::vector<int> sent_when_waited;
  int sent = 0;
  std::size_t most_unobserved = 0;

  void go(std::size_t depth, int commands, bool all_observed) {
    ex::ObservationWindow window(depth);
    for (int k = 0; k < commands; ++k) {
      window.beforeSend();
      ++sent;  // the command goes out
      if (all_observed || k % 2 == 0) {
        window.observe([this, k]() {
          waited.push_back(k);
          sent_when_waited.push_back(sent);
        });
      } else {
        window.sent();
      }
      most_unobserved = std::max(most_unobserved, window.unobserved());
    }
    window.drain();
    EXPECT_EQ(window.unobserved(), 0u);
  }
};

}  // namespace

TEST(ObservationWindow, DepthOneWaitsForEachCommandBeforeTheNext) {
  Sender r;
  r.go(1, 6, true);
  EXPECT_EQ(r.waited, (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(r.sent_when_waited, (std::vector<int>{1, 2, 3, 4, 5, 6}));
}

TEST(ObservationWindow, WaitsRunInSendOrderAndNeverMoreThanDepthCommandsAreUnobserved) {
  Sender r;
  r.go(4, 20, true);
  std::vector<int> all(20);
  for (int k = 0; k < 20; ++k) all[k] = k;
  EXPECT_EQ(r.waited, all);  // every observation, once, in order: a burst loses nothing
  for (std::size_t k = 0; k < r.waited.size(); ++k) {
    EXPECT_LE(r.sent_when_waited[k] - r.waited[k] - 1, 3) << "command " << k << " waited for too late";
  }
  EXPECT_EQ(r.most_unobserved, 4u);
  EXPECT_EQ(r.sent_when_waited.front(), 4);  // the first wait runs before the fifth command
}

TEST(ObservationWindow, AnObservationVouchesForTheMovesSentBeforeIt) {
  Sender r;
  r.go(4, 20, false);  // observed: 0, 2, 4, ...
  EXPECT_EQ(r.waited, (std::vector<int>{0, 2, 4, 6, 8, 10, 12, 14, 16, 18}));
  EXPECT_LE(r.most_unobserved, 4u);
  // Before command k goes out, at most 3 are unobserved: the wait for k - 4 (or a later one) has run.
  for (std::size_t k = 0; k + 1 < r.waited.size(); ++k) EXPECT_LE(r.sent_when_waited[k] - r.waited[k] - 1, 3);
}

TEST(ObservationWindow, MovesAloneAreNeverWaitedForAndAThrowingWaitStopsTheRest) {
  ex::ObservationWindow moves(2);
  for (int k = 0; k < 5; ++k) {
    moves.beforeSend();
    moves.sent();
  }
  moves.drain();  // nothing to wait for: returns
  ex::ObservationWindow window(2);
  int ran = 0;
  window.observe([&]() { throw std::runtime_error("no answer"); });
  window.observe([&]() { ++ran; });
  EXPECT_THROW(window.beforeSend(), std::runtime_error);
  EXPECT_EQ(ran, 0);
  EXPECT_THROW(ex::ObservationWindow(0), std::invalid_argument);
}
