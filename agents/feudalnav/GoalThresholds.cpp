// Goal thresholds from calibration samples (GoalThresholds.h).
#include "agents/feudalnav/GoalThresholds.h"

#include <fmt/format.h>

#include <algorithm>
#include <iterator>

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

}  // namespace navbench::feudalnav
