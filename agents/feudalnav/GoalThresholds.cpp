// Goal thresholds from calibration samples (GoalThresholds.h).
#include "agents/feudalnav/GoalThresholds.h"

#include "core/Error.h"

#include <fmt/format.h>

#include <algorithm>
#include <iterator>
#include <map>

namespace navbench::feudalnav {

GoalThresholds chooseGoalThresholds(const std::vector<GoalSample>& samples, const GoalConfig& matcher) {
  GoalConfig g = matcher;
  std::vector<GoalEvidence> near_stop, far_stop, unrelated;
  std::vector<double> near_latent;
  for (const GoalSample& s : samples) {
    (s.distance <= 1.0 ? near_stop : far_stop).push_back(s.own);
    if (s.distance > 3.0) unrelated.push_back(s.own);
    if (s.distance <= 2.0) near_latent.push_back(s.latent);
    if (!s.foreign) continue;
    unrelated.push_back(*s.foreign);
    far_stop.push_back(*s.foreign);
  }
  // How often the agent's own rules (GoalMatch.h) fire on `v` with `c`.
  using Rule = bool (*)(const GoalEvidence&, const GoalConfig&);
  auto rate = [](const std::vector<GoalEvidence>& v, const GoalConfig& c, Rule rule) {
    if (v.empty()) return 0.0;
    double n = 0.0;
    for (const GoalEvidence& e : v) n += rule(e, c) ? 1.0 : 0.0;
    return n / static_cast<double>(v.size());
  };
  // alpha_k: the lowest threshold (0.01 steps) with <= 2% unrelated overrides.
  g.alpha_k = 1.0;
  for (int a = 1; a <= 100; ++a) {
    GoalConfig c = g;
    c.alpha_k = a / 100.0;
    if (rate(unrelated, c, goalOverrides) <= 0.02) {
      g.alpha_k = c.alpha_k;
      break;
    }
  }
  // alpha_m, psi: the most stops within 1 m with <= 0.5% false stops.
  double best_recall = -1.0;
  for (int a = 1; a <= 100; ++a)
    for (int q = 2; q <= 19; ++q) {
      GoalConfig c = g;
      c.alpha_m = a / 100.0;
      c.psi = q / 20.0;
      if (rate(far_stop, c, goalStops) > 0.005) continue;
      const double recall = rate(near_stop, c, goalStops);
      if (recall > best_recall + 1e-12) {
        best_recall = recall;
        g.alpha_m = c.alpha_m;
        g.psi = c.psi;
      }
    }
  // The gate: 98% of frames within 2 m pass.
  if (!near_latent.empty()) {
    std::sort(near_latent.begin(), near_latent.end());
    g.gate = near_latent[std::min(near_latent.size() - 1, static_cast<size_t>(0.98 * near_latent.size()))];
  }
  GoalThresholds out;
  out.config = g;
  nlohmann::ordered_json& j = out.report;
  j["thresholds"] = goalConfigJson(g);
  j["frames"] = samples.size();
  j["frames_within_1m"] = near_stop.size();
  j["stop_recall_within_1m"] = best_recall;
  j["false_stop_rate_beyond_1m"] = rate(far_stop, g, goalStops);
  j["unrelated_override_rate"] = rate(unrelated, g, goalOverrides);
  double passing = 0.0;
  for (const GoalSample& s : samples) passing += s.latent <= g.gate ? 1.0 : 0.0;
  j["gate_pass_rate_all_frames"] = samples.empty() ? 0.0 : passing / static_cast<double>(samples.size());
  // Stops by distance band, for the record.
  const double edges[] = {0.0, 1.0, 1.5, 2.0, 3.0, 1e9};
  for (size_t k = 0; k + 1 < std::size(edges); ++k) {
    const double lo = edges[k], hi = edges[k + 1];
    std::vector<GoalEvidence> band;
    for (const GoalSample& s : samples)  // the first band holds distance 0
      if ((k == 0 || s.distance > lo) && s.distance <= hi) band.push_back(s.own);
    j["stop_rate_by_distance"][fmt::format("{}-{}m", lo, hi >= 1e9 ? std::string("inf") : fmt::format("{}", hi))] = {
        {"frames", band.size()}, {"stop_rate", rate(band, g, goalStops)}};
  }
  return out;
}

WalkOutcomes firstStops(const std::vector<GoalSample>& samples, const GoalConfig& g, bool pose_check) {
  std::map<size_t, int> first;  // walk -> 1 within 1 m, -1 beyond, 0 never
  for (const GoalSample& s : samples) {
    int& f = first[s.episode];
    if (f == 0 && s.latent <= g.gate && goalStops(s.own, g) && (!pose_check || s.pose_distance <= g.pose_stop_m))
      f = s.distance <= 1.0 ? 1 : -1;
  }
  WalkOutcomes out;
  out.walks = first.size();
  for (const auto& [walk, f] : first) {
    out.within += f > 0 ? 1 : 0;
    out.beyond += f < 0 ? 1 : 0;
  }
  return out;
}

namespace {
nlohmann::ordered_json outcomesJson(const WalkOutcomes& w) {
  return {{"walks", w.walks},
          {"first_stop_within_1m", w.withinRate()},
          {"first_stop_beyond_1m", w.beyondRate()},
          {"never_stops", w.walks ? 1.0 - w.withinRate() - w.beyondRate() : 0.0}};
}
void checkEpisodeInputs(const std::vector<GoalSample>& samples, double budget) {
  if (!(budget >= 0.0 && budget <= 1.0)) fail("goal calibration: a false-stop budget of {} (want 0..1 of the episodes)", budget);
  if (samples.empty()) fail("goal calibration: no rollout frames to choose the stop thresholds on");
}
}  // namespace

GoalThresholds choosePoseStop(const std::vector<GoalSample>& samples, const GoalConfig& current, double budget) {
  checkEpisodeInputs(samples, budget);
  GoalConfig best = current;
  WalkOutcomes best_w;
  bool found = false;
  nlohmann::ordered_json candidates = nlohmann::ordered_json::array();
  for (int d = 3; d <= 20; ++d) {
    GoalConfig c = current;
    c.pose_stop_m = d / 10.0;
    const WalkOutcomes w = firstStops(samples, c, true);
    nlohmann::ordered_json row = outcomesJson(w);
    row["pose_stop_m"] = c.pose_stop_m;
    candidates.push_back(row);
    if (w.beyondRate() > budget + 1e-12) continue;
    if (!found || w.within > best_w.within) {
      best = c;
      best_w = w;
      found = true;
    }
  }
  GoalThresholds out;
  out.config = best;
  nlohmann::ordered_json& j = out.report;
  j["rule"] = "per episode: the stop rule confirmed by the goal's estimated pose within pose_stop_m; the most first "
              "stops within 1 m with first stops beyond 1 m in at most the budget of the walks";
  j["budget"] = budget;
  j["frames"] = samples.size();
  j["found_within_budget"] = found;
  j["pose_stop_m"] = found ? nlohmann::ordered_json(best.pose_stop_m) : nlohmann::ordered_json(nullptr);
  j["without_pose_check"] = outcomesJson(firstStops(samples, current));
  j["chosen"] = found ? outcomesJson(best_w) : nlohmann::ordered_json(nullptr);
  j["candidates"] = candidates;
  return out;
}

GoalThresholds chooseEpisodeThresholds(const std::vector<GoalSample>& samples, const GoalConfig& current, double budget) {
  checkEpisodeInputs(samples, budget);
  GoalConfig best = current;
  WalkOutcomes best_w;
  bool found = false;
  std::map<size_t, std::pair<size_t, GoalConfig>> frontier;  // false stops -> the most successes, and by what
  for (int a = 100; a >= 1; --a)    // strict to loose: a tie keeps the stricter
    for (int q = 19; q >= 2; --q) {
      GoalConfig c = current;
      c.alpha_m = a / 100.0;
      c.psi = q / 20.0;
      const WalkOutcomes w = firstStops(samples, c);
      const auto f = frontier.find(w.beyond);
      if (f == frontier.end() || w.within > f->second.first) frontier[w.beyond] = {w.within, c};
      if (w.beyondRate() > budget + 1e-12) continue;
      if (!found || w.within > best_w.within || (w.within == best_w.within && w.beyond < best_w.beyond)) {
        best = c;
        best_w = w;
        found = true;
      }
    }
  if (!found) best_w = firstStops(samples, current);  // nothing within the budget: keep the thresholds
  GoalThresholds out;
  out.config = best;
  nlohmann::ordered_json& j = out.report;
  j["rule"] = "per episode: the most first stops within 1 m with first stops beyond 1 m in at most the budget of the walks";
  j["budget"] = budget;
  j["frames"] = samples.size();
  j["thresholds"] = goalConfigJson(best);
  j["found_within_budget"] = found;
  j["before"] = outcomesJson(firstStops(samples, current));
  j["before"]["alpha_m"] = current.alpha_m;
  j["before"]["psi"] = current.psi;
  j["chosen"] = outcomesJson(best_w);
  nlohmann::ordered_json points = nlohmann::ordered_json::array();
  size_t most = 0;
  for (const auto& [beyond, f] : frontier) {  // false stops ascending: keep each that adds successes
    if (!points.empty() && f.first <= most) continue;
    most = f.first;
    points.push_back({{"first_stops_beyond_1m", beyond}, {"first_stops_within_1m", f.first}, {"alpha_m", f.second.alpha_m},
                      {"psi", f.second.psi}});
  }
  j["frontier"] = points;
  return out;
}

}  // namespace navbench::feudalnav
