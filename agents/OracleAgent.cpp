// Baseline `oracle`: a privileged shortest-path follower that calls STOP once
// it is within stop_radius of the goal. It is the upper bound of the table.
//
// By default it stops on the 3-D Euclidean distance, the very quantity the
// success criterion tests, so an oracle STOP inside the radius is always a
// success; stopping on the geodesic instead (stop_on: geodesic) never stops
// earlier, so it only walks further for the same success.
#include "agents/AgentRegistry.h"

#include "core/Error.h"

#include <cmath>

namespace navbench::agents {
namespace {

class OracleAgent final : public Agent {
 public:
  OracleAgent(double stopRadius, bool onGeodesic) : stopRadius_(stopRadius), onGeodesic_(onGeodesic) {}

  bool privileged() const override { return true; }

  void reset(const EpisodeStart& start) override {
    if (!start.privileged) fail("oracle agent started without privileged information");
    info_ = start.privileged;
  }

  sim::Action act(const StepObservation&) override {
    NAVBENCH_ASSERT(info_ != nullptr);
    const double distance = onGeodesic_ ? info_->geodesicToGoal() : info_->euclideanToGoal();
    if (distance <= stopRadius_) return sim::Action::Stop;
    // The follower answers STOP when it has arrived or no path exists.
    return info_->shortestPathAction();
  }

 private:
  double stopRadius_;
  bool onGeodesic_;
  PrivilegedInfo* info_ = nullptr;
};

}  // namespace

AgentInfo describeOracleAgent() {
  AgentInfo info;
  info.name = "oracle";
  info.summary = "privileged shortest-path follower, STOP within 1 m (upper bound)";
  info.privileged = true;
  info.sensors = {false, false};  // follows ground truth, never looks
  info.configure = [](AgentOptions& o) {
    const double radius = o.getDouble("stop_radius", 1.0);
    if (radius <= 0.0) fail("{}: option 'stop_radius' must be > 0 (meters), got {}", o.source(), radius);
    const bool on_geodesic = o.getChoice("stop_on", "euclidean", {"euclidean", "geodesic"}) == "geodesic";
    return statelessModel([radius, on_geodesic] { return std::make_unique<OracleAgent>(radius, on_geodesic); });
  };
  return info;
}

}  // namespace navbench::agents
