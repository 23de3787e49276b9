#include "agents/nrns/TopoGraph.h"

#include "core/Error.h"

#include <cmath>
#include <deque>
#include <limits>

namespace navbench::nrns {

namespace {

float floorDistance(const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return std::hypot(a.x() - b.x(), a.z() - b.z()); }

float headingGap(float a, float b) { return std::abs(sim::wrapAngle(a - b)); }

}  // namespace

TopoGraph::TopoGraph(TopoGraphConfig config) : config_(config) {}

void TopoGraph::reset() {
  explored_.clear();
  ghosts_.clear();
}

size_t TopoGraph::addExplored(const sim::Pose& pose, std::vector<float> feature) {
  pose.requireFinite("NRNS graph node");
  const size_t id = explored_.size();
  ExploredNode node;
  node.pose = pose;
  node.feature = std::move(feature);
  explored_.push_back(std::move(node));
  const auto link = [&](size_t other) {
    for (size_t l : explored_[id].links)
      if (l == other) return;
    explored_[id].links.push_back(other);
    explored_[other].links.push_back(id);
  };
  if (id > 0) link(id - 1);
  const float linkRad = sim::degToRad(config_.link_deg);
  for (size_t i = 0; i + 1 < id; ++i)
    if (floorDistance(explored_[i].pose.position, pose.position) <= config_.link_m &&
        headingGap(explored_[i].pose.yaw, pose.yaw) <= linkRad)
      link(i);
  const float absorbRad = sim::degToRad(config_.absorb_deg);
  for (GhostNode& g : ghosts_)
    if (g.alive && floorDistance(g.position, pose.position) <= config_.absorb_m && headingGap(g.heading, pose.yaw) <= absorbRad)
      g.alive = false;
  return id;
}

Eigen::Vector3f pointAt(const sim::Pose& pose, float angle, float distance) {
  sim::Pose dir;
  dir.yaw = sim::wrapAngle(pose.yaw + angle);
  return pose.position + dir.forward() * distance;
}

size_t TopoGraph::addGhost(size_t parent, float angle, float distance) {
  if (parent >= explored_.size()) fail("NRNS graph: ghost of node {} of {}", parent, explored_.size());
  const sim::Pose& p = explored_[parent].pose;
  GhostNode g;
  g.heading = sim::wrapAngle(p.yaw + angle);
  g.position = pointAt(p, angle, distance);
  g.parent = parent;
  ghosts_.push_back(g);
  return ghosts_.size() - 1;
}

std::vector<size_t> TopoGraph::path(size_t from, size_t to) const {
  if (from >= explored_.size() || to >= explored_.size()) return {};
  std::vector<size_t> previous(explored_.size(), std::numeric_limits<size_t>::max());
  std::deque<size_t> open{from};
  previous[from] = from;
  while (!open.empty() && previous[to] == std::numeric_limits<size_t>::max()) {
    const size_t n = open.front();
    open.pop_front();
    for (size_t l : explored_[n].links)
      if (previous[l] == std::numeric_limits<size_t>::max()) {
        previous[l] = n;
        open.push_back(l);
      }
  }
  if (previous[to] == std::numeric_limits<size_t>::max()) return {};
  std::vector<size_t> out{to};
  while (out.back() != from) out.push_back(previous[out.back()]);
  return {out.rbegin(), out.rend()};
}

float TopoGraph::cost(size_t current, size_t g, float score) const {
  const GhostNode& ghost = ghosts_.at(g);
  const std::vector<size_t> route = path(current, ghost.parent);
  if (route.empty()) return std::numeric_limits<float>::infinity();
  // Heading change at the parent: from the heading the agent arrives with
  // (its own, when it is already there) to the ghost's direction.
  const float arrive = route.size() == 1 ? explored_[current].pose.yaw : explored_[ghost.parent].pose.yaw;
  const float turn = sim::radToDeg(headingGap(ghost.heading, arrive));
  return config_.score_weight * (1.0f - score) + config_.hop_weight * static_cast<float>(route.size() - 1) +
         config_.turn_weight * turn / config_.turn_unit_deg;
}

size_t TopoGraph::best(size_t current, const std::vector<float>& scores) const {
  if (scores.size() != ghosts_.size()) fail("NRNS graph: {} scores for {} ghosts", scores.size(), ghosts_.size());
  size_t pick = ghosts_.size();
  float least = std::numeric_limits<float>::infinity();
  for (size_t g = 0; g < ghosts_.size(); ++g) {
    if (!ghosts_[g].alive) continue;
    const float c = cost(current, g, scores[g]);
    if (c < least) {
      least = c;
      pick = g;
    }
  }
  return pick;
}

}  // namespace navbench::nrns
