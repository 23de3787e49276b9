#include "metrics/Failures.h"

#include "core/Error.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace navbench::metrics {

namespace {

constexpr std::string_view kNames[] = {"success",         "stopped_away",     "recognition_miss",
                                       "near_not_facing", "exploration_miss", "error"};

size_t splitIndex(PathType p, Difficulty d) { return static_cast<size_t>(p) * 3 + static_cast<size_t>(d); }

std::string splitName(size_t s) {
  return fmt::format("{}/{}", pathTypeName(kPathTypes[s / 3]), difficultyName(kDifficulties[s % 3]));
}

}  // namespace

std::string_view failureClassName(FailureClass c) { return kNames[static_cast<size_t>(c)]; }

FailureClass classifyEpisode(const EpisodeResult& r) {
  if (r.termination == Termination::AgentError || r.termination == Termination::InvalidEpisode)
    return FailureClass::Error;
  if (r.success) return FailureClass::Success;
  if (std::isnan(r.min_distance_to_goal))
    fail("episode {} ({}/{}) of agent '{}' has no min_distance_to_goal: its record predates failure accounting; "
         "rerun it",
         r.episode_id, pathTypeName(r.path_type), difficultyName(r.difficulty), r.agent);
  if (r.first_step_within_success >= 0)
    return r.goal_in_view_within_success ? FailureClass::RecognitionMiss : FailureClass::NearNotFacing;
  return r.stop_called ? FailureClass::StoppedAway : FailureClass::ExplorationMiss;
}

void FailureCounts::add(FailureClass c) {
  ++count[static_cast<size_t>(c)];
  ++total;
}

double FailureCounts::fraction(FailureClass c) const {
  return total == 0 ? 0.0 : static_cast<double>(count[static_cast<size_t>(c)]) / total;
}

double FailureBreakdown::meanFraction(FailureClass c, PathType path, bool all) const {
  double sum = 0.0;
  int n = 0;
  for (size_t s = 0; s < splits.size(); ++s) {
    if ((!all && kPathTypes[s / 3] != path) || splits[s].total == 0) continue;
    sum += splits[s].fraction(c);
    ++n;
  }
  return n == 0 ? 0.0 : sum / n;
}

std::vector<FailureBreakdown> failureBreakdowns(const std::vector<EpisodeResult>& records) {
  std::vector<FailureBreakdown> out;
  for (const EpisodeResult& r : records) {
    auto it = std::find_if(out.begin(), out.end(), [&](const FailureBreakdown& b) { return b.agent == r.agent; });
    if (it == out.end()) {
      out.push_back({r.agent, {}});
      it = out.end() - 1;
    }
    it->splits[splitIndex(r.path_type, r.difficulty)].add(classifyEpisode(r));
  }
  return out;
}

std::string failureTableText(const std::vector<FailureBreakdown>& breakdowns) {
  std::string out;
  const auto row = [&](const std::string& label, const std::string& n, const auto& fraction) {
    out += fmt::format("  {:<16}{:>6}", label, n);
    for (FailureClass c : kFailureClasses) out += fmt::format("{:>{}.1f}", 100.0 * fraction(c), kNames[static_cast<size_t>(c)].size() + 2);
    out += "\n";
  };
  for (const FailureBreakdown& b : breakdowns) {
    out += fmt::format("{} (% of episodes)\n  {:<16}{:>6}", b.agent, "split", "n");
    for (std::string_view name : kNames) out += fmt::format("  {}", name);
    out += "\n";
    for (size_t s = 0; s < b.splits.size(); ++s) {
      if (b.splits[s].total == 0) continue;
      row(splitName(s), std::to_string(b.splits[s].total), [&](FailureClass c) { return b.splits[s].fraction(c); });
    }
    for (PathType p : kPathTypes)
      row(std::string(pathTypeName(p)) + " mean", "", [&](FailureClass c) { return b.meanFraction(c, p); });
    row("mean", "", [&](FailureClass c) { return b.meanFraction(c, PathType::Straight, true); });
  }
  return out;
}

std::string failureTableJson(const std::vector<FailureBreakdown>& breakdowns) {
  nlohmann::ordered_json agents = nlohmann::ordered_json::array();
  const auto classes = [](const auto& fraction) {
    nlohmann::ordered_json j;
    for (FailureClass c : kFailureClasses) j[std::string(failureClassName(c))] = fraction(c);
    return j;
  };
  for (const FailureBreakdown& b : breakdowns) {
    nlohmann::ordered_json a;
    a["agent"] = b.agent;
    for (size_t s = 0; s < b.splits.size(); ++s) {
      if (b.splits[s].total == 0) continue;
      nlohmann::ordered_json j;
      j["episodes"] = b.splits[s].total;
      j.update(classes([&](FailureClass c) { return b.splits[s].fraction(c); }));
      a["splits"][splitName(s)] = j;
    }
    for (PathType p : kPathTypes)
      a[std::string(pathTypeName(p))] = classes([&](FailureClass c) { return b.meanFraction(c, p); });
    a["average"] = classes([&](FailureClass c) { return b.meanFraction(c, PathType::Straight, true); });
    agents.push_back(a);
  }
  return nlohmann::ordered_json{{"agents", agents}}.dump(2) + "\n";
}

}  // namespace navbench::metrics
