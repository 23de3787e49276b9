#include "demos/ClickExpert.h"

#include "core/Error.h"
#include "core/SeededRng.h"
#include "agents/CameraModel.h"
#include "demos/SeenMap.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace navbench::demos {

namespace {


/// Frontier cells grouped into 8-connected clusters.
std::vector<std::vector<int32_t>> clusters(const std::vector<int32_t>& frontier, int cols) {
  std::map<int32_t, int> index;
  for (size_t i = 0; i < frontier.size(); ++i) index[frontier[i]] = static_cast<int>(i);
  std::vector<int> group(frontier.size(), -1);
  std::vector<std::vector<int32_t>> out;
  for (size_t s = 0; s < frontier.size(); ++s) {
    if (group[s] >= 0) continue;
    out.emplace_back();
    std::vector<size_t> stack{s};
    group[s] = static_cast<int>(out.size() - 1);
    while (!stack.empty()) {
      const int32_t ci = frontier[stack.back()];
      stack.pop_back();
      out.back().push_back(ci);
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          auto it = index.find(ci + dr * cols + dc);
          if (it == index.end() || group[static_cast<size_t>(it->second)] >= 0) continue;
          group[static_cast<size_t>(it->second)] = group[s];
          stack.push_back(static_cast<size_t>(it->second));
        }
    }
  }
  return out;
}

}  // namespace

ExpertRun runExpert(sim::Simulator& sim, const nav::NavigableSpace& space, const nav::Geodesic& planning,
                    const sim::Pose& start, uint64_t seed, const ExpertConfig& c,
                    const std::function<std::string(const Eigen::Vector3f&)>& room_of) {
  const int island = space.islandOf(start.position);
  if (island < 0) fail("click expert: start ({}, {}, {}) is not navigable", start.position.x(), start.position.y(),
                       start.position.z());
  std::mt19937_64 rng(mixSeed(seed));
  SeenMap seen(space, island, 6.0f, c.near_seen);
  const sim::Observation* obs = &sim.reset(start);
  if (obs->depth.empty()) fail("click expert: the simulator renders no depth");
  seen.observe(sim.pose(), obs->depth, sim.config().camera);
  const float cam_h = sim.config().camera_height;
  std::map<int32_t, int> visits;  // decisions made per agent cell
  std::vector<int32_t> dropped;   // targets given up on
  int32_t target = -1;
  int since_target = 0;
  int turns_in_place = 0;  // decisions since the last forward step
  int locked_side = 0;     // +1 right, -1 left while cornered
  ExpertRun run;
  const int cols = space.cols();
  auto cellOf = [&](const Eigen::Vector3f& p) { return space.rowOf(p.z()) * cols + space.colOf(p.x()); };
  const int level = space.islands()[static_cast<size_t>(island)].level;
  auto centre = [&](int32_t ci) { return space.cellCenter(level, ci % cols, ci / cols); };
  // Where the expert walks to for a frontier cell: the nearest point of the
  // planning space, off the walls the frontier often runs along.
  auto goal = [&](int32_t ci) {
    const Eigen::Vector3f p = centre(ci);
    return planning.space().snap(p, 1.0f).value_or(p);
  };

  while (run.actions < c.max_actions && (c.max_decisions <= 0 || static_cast<int>(run.decisions.size()) < c.max_decisions)) {
    if (seen.coverage() >= c.explored) break;
    // Plans from the nearest point of the planning space (the agent may stand
    // closer to a wall than the planning clearance).
    const Eigen::Vector3f here = planning.space().snap(sim.pose().position, 3.0f).value_or(sim.pose().position);
    // Keep the target while it is a frontier, unreached and not overdue.
    const std::vector<int32_t> frontier = seen.frontier();
    const bool still = target >= 0 && std::find(frontier.begin(), frontier.end(), target) != frontier.end();
    if (!still || (goal(target) - here).norm() < c.reached || since_target > c.patience) {
      if (target >= 0 && since_target > c.patience) dropped.push_back(target);
      target = -1;
      since_target = 0;
      // Far frontiers first; near ones only when nothing else is left.
      const auto groups = clusters(frontier, cols);
      for (const float min_d : {c.min_target_distance, 0.0f}) {
        double best = -1.0;
        for (const auto& cluster : groups) {
          Eigen::Vector3f mean = Eigen::Vector3f::Zero();
          for (int32_t ci : cluster) mean += centre(ci);
          mean /= static_cast<float>(cluster.size());
          int32_t rep = cluster.front();
          for (int32_t ci : cluster)
            if ((centre(ci) - mean).norm() < (centre(rep) - mean).norm()) rep = ci;
          if (std::find(dropped.begin(), dropped.end(), rep) != dropped.end()) continue;
          const float d = planning.distance(here, goal(rep));
          if (!std::isfinite(d) || d < min_d) continue;
          const auto v = visits.find(rep);
          const double score =
              static_cast<double>(cluster.size()) / (d + 1.0) / (1.0 + (v == visits.end() ? 0 : v->second));
          if (score > best) {
            best = score;
            target = rep;
          }
        }
        if (target >= 0) break;
      }
      if (target < 0) break;  // nothing left to explore
    }
    ++since_target;
    ++visits[cellOf(sim.pose().position)];
    std::vector<Eigen::Vector3f> path = planning.path(here, goal(target)).points;
    // Off the planning space (closer to a wall than its clearance) the path
    // starts with the step away from the wall, not where the snap landed.
    if (!path.empty() && (path.front() - sim.pose().position).norm() > 0.01f)
      path.insert(path.begin(), sim.pose().position);
    Decision d;
    d.pose = sim.pose();
    if (room_of) d.room = room_of(d.pose.position);
    d.click = agents::pathClick(path, d.pose, cam_h, obs->depth, c, rng);
    const double sx = static_cast<double>(obs->depth.cols) / c.click_camera.width;
    const double sy = static_cast<double>(obs->depth.rows) / c.click_camera.height;
    auto det = [&](const agents::Click& k) { return agents::detWorkerActions({k.u * sx, k.v * sy}, obs->depth); };
    d.actions = det(d.click);
    // Which side the path goes: the turn a side-edge click should make.
    bool path_right =
        agents::rightOfHeading(d.pose, path.size() > 1 ? path[std::min<size_t>(2, path.size() - 1)] : here);
    // Turning in place for a while (cornered, every step would bump): keep
    // turning one way until a step is free, instead of swinging back and
    // forth as the path's side flips.
    const bool cornered = turns_in_place >= c.stuck_turns;
    if (cornered && locked_side == 0) locked_side = path_right ? 1 : -1;
    if (cornered) path_right = locked_side > 0;
    const double edge_u = (path_right ? 0.85 : 0.15) * c.click_camera.width;
    if (cornered) {
      d.click = {edge_u, 0.5 * c.click_camera.height};
      d.actions = det(d.click);
    }
    if (d.actions.count == 0) {
      // Blocked ahead and aimed at the centre: click the side edge to turn.
      d.click = {edge_u, 0.5 * c.click_camera.height};
      d.actions = det(d.click);
    }
    // The expert sees the ground truth: a click whose forward step would
    // bump (a low table the depth window misses, a door jamb at the side)
    // becomes a side-edge click, first at mid height (turn, then forward if
    // that is free), else below 0.6 H (turn only).
    auto bumps = [&](const agents::DetActions& a) {
      sim::Pose p = d.pose;
      for (int i = 0; i < a.count; ++i) {
        if (a[i] == sim::Action::TurnLeft) p.yaw += sim.config().turn_deg * static_cast<float>(M_PI / 180.0);
        if (a[i] == sim::Action::TurnRight) p.yaw -= sim.config().turn_deg * static_cast<float>(M_PI / 180.0);
        if (a[i] == sim::Action::MoveForward &&
            sim.collision().move(p.position, p.forward() * sim.config().forward_step).collided)
          return true;
      }
      return false;
    };
    if (c.avoid_bumps && bumps(d.actions)) {
      d.click = {edge_u, 0.5 * c.click_camera.height};
      d.actions = det(d.click);
      if (bumps(d.actions)) {
        d.click = {edge_u, 0.7 * c.click_camera.height};
        d.actions = det(d.click);
      }
    }
    for (int i = 0; i < d.actions.count && run.actions < c.max_actions; ++i) {
      obs = &sim.step(d.actions[i]);
      ++run.actions;
      if (d.actions[i] == sim::Action::MoveForward) {
        ++run.forward;
        d.collided[static_cast<size_t>(i)] = obs->collided;
        run.collisions += obs->collided ? 1 : 0;
      }
      seen.observe(sim.pose(), obs->depth, sim.config().camera);
    }
    bool stepped = false;
    for (int i = 0; i < d.actions.count; ++i) stepped |= d.actions[i] == sim::Action::MoveForward;
    turns_in_place = stepped ? 0 : turns_in_place + 1;
    if (stepped) locked_side = 0;
    run.decisions.push_back(d);
  }
  run.coverage = seen.coverage();
  return run;
}

}  // namespace navbench::demos
