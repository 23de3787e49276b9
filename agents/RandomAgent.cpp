// Baseline `random`: uniform over MOVE_FORWARD / TURN_LEFT / TURN_RIGHT, never
// calls STOP (so it can only time out), seeded per episode.
#include "agents/AgentRegistry.h"

#include <random>

namespace navbench::agents {
namespace {

class RandomAgent final : public Agent {
 public:
  explicit RandomAgent(uint64_t seedSalt) : seedSalt_(seedSalt) {}

  void reset(const EpisodeStart& start) override {
    // mt19937_64's output sequence is fixed by the C++ standard, and the
    // mapping below is ours, so runs are byte-identical across platforms.
    rng_.seed(start.seed ^ (seedSalt_ * 0x9E3779B97F4A7C15ull));
  }

  sim::Action act(const StepObservation&) override {
    // 2^64 mod 3 = 1: the bias towards action 0 is 2^-64, negligible.
    switch (rng_() % 3) {
      case 0: return sim::Action::MoveForward;
      case 1: return sim::Action::TurnLeft;
      default: return sim::Action::TurnRight;
    }
  }

 private:
  uint64_t seedSalt_;
  std::mt19937_64 rng_;
};

}  // namespace

AgentInfo describeRandomAgent() {
  AgentInfo info;
  info.name = "random";
  info.summary = "uniform over forward/left/right, never stops (lower bound)";
  info.sensors = {false, false};  // blind: nothing to render
  info.configure = [](AgentOptions& o) {
    // `seed` varies the per-episode streams between otherwise equal runs.
    const auto seed = static_cast<uint64_t>(o.getInt("seed", 0));
    return statelessModel([seed] { return std::make_unique<RandomAgent>(seed); });
  };
  return info;
}

}  // namespace navbench::agents
