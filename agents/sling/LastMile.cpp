#include "agents/sling/LastMile.h"

#include "agents/DetWorker.h"
#include "core/Error.h"

#include <cmath>

namespace navbench::sling {

namespace {

constexpr double kDeg = M_PI / 180.0;

class LastMileModel;

/// One episode: the wrapped agent's state, the goal's keypoints and depth,
/// and the target while one is known.
class LastMileState final : public agents::Agent {
 public:
  explicit LastMileState(const LastMileModel& model);
  void reset(const agents::EpisodeStart& start) override;
  sim::Action act(const agents::StepObservation& obs) override;

  const LastMileModel& model;
  std::unique_ptr<agents::Agent> inner;
  perception::Features goal;
  cv::Mat goal_depth;
  bool has_target = false;
  GoalTarget target;
  int since_estimate = 0;   // steps since the target was last confirmed
  int since_candidate = 0;  // steps since the candidate was estimated
  int since_check = 0;      // steps since the last estimate was tried
  Protocol protocol;                     // the episode's camera and steps
  bool started = false;                  // a step was taken this episode
  sim::Action last = sim::Action::Stop;  // the previous step's action, for dead reckoning
  // An estimate is acted on once a second one agrees with it (or with the
  // target): a repeated texture can fool one frame, rarely two in a row.
  bool has_candidate = false;
  GoalTarget candidate;

  void observe(const GoalTarget& e, const LastMileConfig& c) {
    const auto near = [&](const GoalTarget& t) {
      return std::hypot(e.forward - t.forward, e.left - t.left) <= c.confirm_m;
    };
    if ((has_target && near(target)) || (has_candidate && near(candidate))) {
      has_target = true;
      target = e;
      since_estimate = 0;
      has_candidate = false;
    } else {
      has_candidate = true;
      candidate = e;
      since_candidate = 0;
    }
  }
};

class LastMileModel final : public agents::AgentModel {
 public:
  LastMileModel(std::shared_ptr<const agents::AgentModel> inner_model, const LastMileConfig& c)
      : inner(std::move(inner_model)), config(c), matcher(matcherConfig(c)) {
    if (!inner) fail("sling: no agent to wrap");
  }
  static perception::KeypointMatcherConfig matcherConfig(const LastMileConfig& c) {
    perception::KeypointMatcherConfig k;
    k.detector = perception::Detector::Orb;
    k.max_features = c.max_features;
    return k;
  }

  std::unique_ptr<agents::Agent> newAgent() const override { return std::make_unique<LastMileState>(*this); }

  void actBatch(const std::vector<agents::Agent*>& agents, const std::vector<agents::StepObservation>& obs,
                std::vector<sim::Action>& actions, std::vector<std::string>& errors) const override {
    std::vector<agents::Agent*> inner_agents;
    std::vector<agents::StepObservation> inner_obs;
    std::vector<size_t> inner_index;
    std::vector<size_t> exploring;  // no estimate held: estimated after the wrapped agent acts
    std::vector<agents::StepObservation> frames(obs.size());
    for (size_t i = 0; i < agents.size(); ++i) {
      auto& s = static_cast<LastMileState&>(*agents[i]);
      try {
        if (s.started) {
          if (s.has_target) s.target = deadReckon(s.target, s.last, obs[i].collided, s.protocol);
          if (s.has_candidate) s.candidate = deadReckon(s.candidate, s.last, obs[i].collided, s.protocol);
          ++s.since_estimate;
          ++s.since_candidate;
          ++s.since_check;
        }
        // The frame's keypoints and goal match are shared with the wrapped
        // agent (FeudalNav's goal check computes the same ones).
        frames[i] = obs[i];
        if (!frames[i].memo) frames[i].memo = std::make_shared<FrameMemo>();
        const agents::StepObservation& o = frames[i];
        if (s.has_target || s.has_candidate) {
          estimate(s, o);
          // Estimates not renewed for a while are dropped.
          if (s.has_target && s.since_estimate > config.max_dead_reckoning) s.has_target = false;
          if (s.has_candidate && s.since_candidate > config.max_dead_reckoning) s.has_candidate = false;
          if (s.has_target && driveTowards(s.target, o.depth, config, actions[i])) continue;
        } else {
          exploring.push_back(i);
        }
        inner_agents.push_back(s.inner.get());
        inner_obs.push_back(o);
        inner_index.push_back(i);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    }
    if (!inner_agents.empty()) {
      std::vector<sim::Action> a(inner_agents.size(), sim::Action::Stop);
      std::vector<std::string> e(inner_agents.size());
      inner->actBatch(inner_agents, inner_obs, a, e);
      for (size_t k = 0; k < inner_index.size(); ++k) {
        actions[inner_index[k]] = a[k];
        errors[inner_index[k]] = e[k];
      }
    }
    // With no estimate held, this frame's can only become a candidate, acted
    // on from the next step: it waits for the wrapped agent, whose own goal
    // check may have described and matched the frame already, and is made
    // on such frames or every check_every-th step.
    for (const size_t i : exploring) {
      if (!errors[i].empty()) continue;
      auto& s = static_cast<LastMileState&>(*agents[i]);
      try {
        if (s.since_check >= config.check_every || perception::describedShared(matcher, frames[i].rgb, frames[i].memo.get()))
          estimate(s, frames[i]);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    }
    for (size_t i = 0; i < agents.size(); ++i) {
      auto& s = static_cast<LastMileState&>(*agents[i]);
      s.last = actions[i];
      s.started = true;
    }
  }

  /// This frame's goal estimate, kept when valid.
  void estimate(LastMileState& s, const agents::StepObservation& o) const {
    const perception::PinholeCamera camera = perception::pinholeFromHfov(o.rgb.cols, o.rgb.rows, s.protocol.hfov_deg);
    FrameMemo* memo = o.memo.get();
    const perception::GoalPose g = perception::estimateGoalPose(matcher, perception::describeShared(matcher, o.rgb, memo), o.depth, s.goal,
                                        s.goal_depth, camera, config.pose, memo);
    s.since_check = 0;
    if (g.valid) s.observe({g.forward_m, g.left_m}, config);
  }

  std::shared_ptr<const agents::AgentModel> inner;
  LastMileConfig config;
  perception::KeypointMatcher matcher;
};

LastMileState::LastMileState(const LastMileModel& m) : model(m), inner(m.inner->newAgent()) {}

void LastMileState::reset(const agents::EpisodeStart& start) {
  inner->reset(start);
  protocol = start.protocol;
  goal = model.matcher.describe(start.goal.rgb);
  goal_depth = start.goal.depth.clone();
  has_target = false;
  target = {};
  has_candidate = false;
  candidate = {};
  since_estimate = 0;
  since_candidate = 0;
  since_check = model.config.check_every;  // the first frame is tried
  started = false;
  last = sim::Action::Stop;
}

sim::Action LastMileState::act(const agents::StepObservation& obs) {
  std::vector<sim::Action> actions(1, sim::Action::Stop);
  std::vector<std::string> errors(1);
  model.actBatch({this}, {obs}, actions, errors);
  if (!errors[0].empty()) fail("{}", errors[0]);
  return actions[0];
}

}  // namespace

GoalTarget deadReckon(GoalTarget t, sim::Action action, bool collided, const Protocol& protocol) {
  switch (action) {
    case sim::Action::MoveForward:
      if (!collided) t.forward -= protocol.forward_step_m;  // a collision may slide a little: counted as no move
      return t;
    case sim::Action::TurnLeft:
    case sim::Action::TurnRight: {
      // Turning left by a moves a point's bearing right by a.
      const double a = (action == sim::Action::TurnLeft ? 1.0 : -1.0) * protocol.turn_deg * kDeg;
      return {t.forward * std::cos(a) + t.left * std::sin(a), -t.forward * std::sin(a) + t.left * std::cos(a)};
    }
    default:
      return t;
  }
}

bool driveTowards(const GoalTarget& t, const cv::Mat& depth, const LastMileConfig& config, sim::Action& action) {
  if (std::hypot(t.forward, t.left) <= config.stop_radius_m) {
    action = sim::Action::Stop;
    return true;
  }
  const double bearing = std::atan2(t.left, t.forward);
  if (std::abs(bearing) > config.aim_deg * kDeg) {
    action = bearing > 0 ? sim::Action::TurnLeft : sim::Action::TurnRight;
    return true;
  }
  if (agents::detWindowDepth(depth) <= config.min_clearance_m)  // Det's window, our clearance
    return false;  // blocked: the wrapped agent steers
  action = sim::Action::MoveForward;
  return true;
}

std::shared_ptr<const agents::AgentModel> withLastMile(std::shared_ptr<const agents::AgentModel> inner,
                                                       const LastMileConfig& config) {
  return std::make_shared<LastMileModel>(std::move(inner), config);
}

agents::AgentInfo lastMileAgentInfo(const agents::AgentInfo& inner) {
  agents::AgentInfo info;
  info.name = inner.name + "+sling";
  info.summary = inner.summary + "; SLING's last mile (keypoints + PnP to the goal, no pose)";
  info.privileged = inner.privileged;
  info.uses_pose = inner.uses_pose;
  info.sensors = {true, true};
  info.default_model = inner.default_model;
  info.model_kind = inner.model_kind;
  info.table_columns = inner.table_columns;
  info.configure = [inner](agents::AgentOptions& o) {
    LastMileConfig c;
    c.stop_radius_m = o.getDouble("sling_stop_radius_m", c.stop_radius_m);
    c.aim_deg = o.getDouble("sling_aim_deg", c.aim_deg);
    c.max_dead_reckoning = static_cast<int>(o.getInt("sling_max_dead_reckoning", c.max_dead_reckoning));
    c.check_every = static_cast<int>(o.getInt("sling_check_every", c.check_every));
    c.pose.min_matches = static_cast<int>(o.getInt("sling_min_matches", c.pose.min_matches));
    if (!(c.stop_radius_m > 0.0 && c.stop_radius_m < kProtocol.success_radius_m))
      fail("{}: option 'sling_stop_radius_m' must be in (0, 1) (inside the success radius), got {}", o.source(),
           c.stop_radius_m);
    if (!(c.aim_deg > 0.0 && c.aim_deg < 90.0))
      fail("{}: option 'sling_aim_deg' must be in (0, 90), got {}", o.source(), c.aim_deg);
    if (c.max_dead_reckoning < 0)
      fail("{}: option 'sling_max_dead_reckoning' must be >= 0, got {}", o.source(), c.max_dead_reckoning);
    if (c.check_every < 1)
      fail("{}: option 'sling_check_every' must be at least 1, got {}", o.source(), c.check_every);
    if (c.pose.min_matches < 6)
      fail("{}: option 'sling_min_matches' must be at least 6, got {}", o.source(), c.pose.min_matches);
    const agents::ModelLoader load_inner = inner.configure(o);
    return agents::ModelLoader([load_inner, c] { return withLastMile(load_inner(), c); });
  };
  return info;
}

}  // namespace navbench::sling
