#include "agents/feudalnav/train/RecognitionBench.h"

#include "agents/feudalnav/FeudalNavManifest.h"
#include "agents/feudalnav/GoalMatch.h"
#include "agents/feudalnav/train/GoalCalibration.h"
#include "core/AtomicFile.h"
#include "core/Error.h"
#include "core/Protocol.h"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>

namespace navbench::feudalnav {

namespace {

namespace fs = std::filesystem;

/// Stops under `g`: the stop rule, behind the latent gate for own frames.
bool stops(const GoalEvidence& e, double latent, const GoalConfig& g) { return latent <= g.gate && goalStops(e, g); }

struct Counts {
  int tp = 0, fn = 0, fp_own = 0, fp_foreign = 0, positives = 0, negatives_own = 0, negatives_foreign = 0;
  double precision() const {
    const int stops = tp + fp_own + fp_foreign;
    return stops == 0 ? std::numeric_limits<double>::quiet_NaN() : static_cast<double>(tp) / stops;
  }
  double recall() const { return positives == 0 ? std::numeric_limits<double>::quiet_NaN() : static_cast<double>(tp) / positives; }
};

Counts count(const std::vector<GoalSample>& samples, const GoalConfig& g, double radius) {
  Counts c;
  for (const GoalSample& s : samples) {
    const bool stop = stops(s.own, s.latent, g);
    if (s.distance <= radius) {
      ++c.positives;
      c.tp += stop ? 1 : 0;
      c.fn += stop ? 0 : 1;
    } else {
      ++c.negatives_own;
      c.fp_own += stop ? 1 : 0;
    }
    if (s.foreign) {
      ++c.negatives_foreign;
      c.fp_foreign += goalStops(*s.foreign, g) ? 1 : 0;
    }
  }
  return c;
}

nlohmann::ordered_json number(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

/// p50, p90, p99 and max of `v` (nearest rank); nulls when empty.
nlohmann::ordered_json quantiles(std::vector<int> v) {
  nlohmann::ordered_json j;
  j["frames"] = v.size();
  std::sort(v.begin(), v.end());
  for (const auto& [name, q] : {std::pair{"p50", 0.5}, {"p90", 0.9}, {"p99", 0.99}, {"max", 1.0}}) {
    if (v.empty()) {
      j[name] = nullptr;
      continue;
    }
    const size_t k = std::min(v.size(), static_cast<size_t>(std::ceil(q * static_cast<double>(v.size())))) - 1;
    j[name] = v[k];
  }
  return j;
}

}  // namespace

nlohmann::ordered_json recognitionFigures(const std::vector<GoalSample>& samples, const GoalConfig& g) {
  constexpr double kRadius = kProtocol.success_radius_m;
  const Counts c = count(samples, g, kRadius);
  nlohmann::ordered_json j;
  j["stop_rule"] = {{"alpha_m", g.alpha_m}, {"psi", g.psi}, {"stop_depth_m", g.stop_depth_m}, {"gate", g.gate}};
  j["frames"] = samples.size();
  j["positives"] = c.positives;
  j["negatives_own"] = c.negatives_own;
  j["negatives_foreign"] = c.negatives_foreign;
  j["true_stops"] = c.tp;
  j["false_stops_own"] = c.fp_own;
  j["false_stops_foreign"] = c.fp_foreign;
  j["precision"] = number(c.precision());
  j["recall"] = number(c.recall());
  // Stop rate by distance band (own frames), and on foreign goals.
  // Bands: [0, 0.5), [0.5, 1] (inside the inclusive radius), (1, 2], (2, 3], beyond.
  const char* kBands[] = {"0-0.5 m", "0.5-1 m", "1-2 m", "2-3 m", "3+ m"};
  const auto bandOf = [](double d) { return d < 0.5 ? 0 : d <= 1.0 ? 1 : d <= 2.0 ? 2 : d <= 3.0 ? 3 : 4; };
  std::array<int, 5> in_band{}, stop_band{};
  for (const GoalSample& s : samples) {
    ++in_band[static_cast<size_t>(bandOf(s.distance))];
    stop_band[static_cast<size_t>(bandOf(s.distance))] += stops(s.own, s.latent, g) ? 1 : 0;
  }
  nlohmann::ordered_json bands = nlohmann::ordered_json::array();
  for (size_t b = 0; b < in_band.size(); ++b)
    bands.push_back({{"band", kBands[b]},
                     {"frames", in_band[b]},
                     {"stop_rate", in_band[b] ? number(static_cast<double>(stop_band[b]) / in_band[b]) : nullptr}});
  bands.push_back({{"band", "foreign goal"}, {"frames", c.negatives_foreign},
                   {"stop_rate", c.negatives_foreign ? number(static_cast<double>(c.fp_foreign) / c.negatives_foreign) : nullptr}});
  j["by_distance"] = bands;
  // Recall by heading band, within the radius.
  nlohmann::ordered_json heading = nlohmann::ordered_json::array();
  const double hedges[] = {0.0, 45.0, 90.0, 180.0 + 1e-9};
  for (size_t b = 0; b + 1 < std::size(hedges); ++b) {
    int n = 0, stop = 0;
    for (const GoalSample& s : samples)
      if (s.distance <= kRadius && s.heading_deg >= hedges[b] && s.heading_deg < hedges[b + 1]) {
        ++n;
        stop += stops(s.own, s.latent, g) ? 1 : 0;
      }
    heading.push_back({{"band", fmt::format("{:.0f}-{:.0f} deg", hedges[b], std::floor(hedges[b + 1]))},
                       {"frames", n},
                       {"recall", n ? number(static_cast<double>(stop) / n) : nullptr}});
  }
  j["by_heading_within_radius"] = heading;
  // Why frames within the radius did not stop: the first clause of the rule
  // each fails (the latent gate, no match, confidence below alpha_m, then
  // both geometric tests: median depth beyond stop_depth_m and hull ratio below psi).
  int gate = 0, no_match = 0, confidence = 0, geometry = 0;
  for (const GoalSample& s : samples) {
    if (s.distance > kRadius || stops(s.own, s.latent, g)) continue;
    if (!(s.latent <= g.gate)) ++gate;
    else if (s.own.inliers <= 0) ++no_match;
    else if (!(s.own.confidence >= g.alpha_m)) ++confidence;
    else ++geometry;
  }
  j["misses_within_radius"] = {{"latent_gate", gate}, {"no_match", no_match}, {"below_alpha_m", confidence},
                               {"depth_and_area_tests", geometry}};
  // Perceptual aliasing: inliers of views of the same place (own frames near
  // their goal) against views of different places (foreign goals).
  std::vector<int> near05, near1, near2, same_home, other_home;
  for (const GoalSample& s : samples) {
    if (s.distance < 0.5) near05.push_back(s.own.inliers);
    else if (s.distance <= 1.0) near1.push_back(s.own.inliers);
    else if (s.distance <= 2.0) near2.push_back(s.own.inliers);
    if (s.foreign) (s.foreign_same_home ? same_home : other_home).push_back(s.foreign->inliers);
    if (s.other_home) other_home.push_back(s.other_home->inliers);
  }
  j["aliasing_inliers"] = {{"same_place_0-0.5m", quantiles(near05)},
                           {"same_place_0.5-1m", quantiles(near1)},
                           {"same_place_1-2m", quantiles(near2)},
                           {"other_place_same_home", quantiles(same_home)},
                           {"other_home", quantiles(other_home)}};
  // The curve: alpha_m swept, the rest of the rule as it is.
  nlohmann::ordered_json curve = nlohmann::ordered_json::array();
  for (int k = 0; k <= 50; ++k) {
    GoalConfig swept = g;
    swept.alpha_m = k / 50.0;
    const Counts s = count(samples, swept, kRadius);
    curve.push_back({swept.alpha_m, number(s.precision()), number(s.recall())});
  }
  j["pr_curve"] = curve;
  // Walks: whether the rule's first stop of each walk (every frame checked)
  // falls within the radius, beyond it, or never comes.
  const WalkOutcomes w = firstStops(samples, g);
  j["walks"] = {{"walks", w.walks},
                {"first_stop_within_radius", w.walks ? number(w.withinRate()) : nullptr},
                {"first_stop_beyond_radius", w.walks ? number(w.beyondRate()) : nullptr},
                {"never_stops", w.walks ? number(1.0 - w.withinRate() - w.beyondRate()) : nullptr}};
  return j;
}

void drawPrecisionRecall(const nlohmann::ordered_json& f, const std::string& png) {
  constexpr int kSize = 400, kMargin = 50;
  cv::Mat img(kSize + 2 * kMargin, kSize + 2 * kMargin, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto at = [&](double recall, double precision) {
    return cv::Point(kMargin + static_cast<int>(std::lround(recall * kSize)),
                     kMargin + kSize - static_cast<int>(std::lround(precision * kSize)));
  };
  cv::rectangle(img, at(0, 0), at(1, 1), cv::Scalar(0, 0, 0), 1);
  for (int t = 0; t <= 10; t += 2) {
    cv::putText(img, fmt::format("{:.1f}", t / 10.0), at(t / 10.0, 0) + cv::Point(-10, 18), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0));
    cv::putText(img, fmt::format("{:.1f}", t / 10.0), at(0, t / 10.0) + cv::Point(-32, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0));
  }
  cv::putText(img, "recall (stop | within 1 m)", at(0.25, 0) + cv::Point(0, 38), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0));
  cv::putText(img, "precision", cv::Point(4, kMargin - 12), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  std::vector<cv::Point> line;
  for (const auto& p : f.at("pr_curve"))
    if (!p[1].is_null() && !p[2].is_null()) line.push_back(at(p[2].get<double>(), p[1].get<double>()));
  if (line.size() > 1) cv::polylines(img, line, false, cv::Scalar(180, 119, 31), 2, cv::LINE_AA);
  if (!f.at("precision").is_null() && !f.at("recall").is_null())
    cv::circle(img, at(f["recall"].get<double>(), f["precision"].get<double>()), 6, cv::Scalar(40, 39, 214), -1,
               cv::LINE_AA);
  cv::putText(img, fmt::format("alpha_m swept 0..1; dot: alpha_m {:.2f}", f["stop_rule"]["alpha_m"].get<double>()),
              cv::Point(kMargin, 20), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  cv::putText(img,
              fmt::format("navbench bench recognition: {} train-home frames of {} episodes, {}", f.at("frames").get<size_t>(),
                          f.value("episodes", 0), f.value("frames_from", std::string())),
              cv::Point(8, kSize + 2 * kMargin - 6), cv::FONT_HERSHEY_SIMPLEX, 0.38, cv::Scalar(90, 90, 90));
  if (!cv::imwrite(png, img)) fail("cannot write '{}'", png);
}

namespace {

/// The model's goal config with the options' matcher.
GoalConfig benchMatcher(const GoalConfig& model, const RecognitionBenchOptions& o) {
  GoalConfig g = model;
  if (!o.detector.empty()) g.detector = o.detector;
  if (!o.filter.empty()) g.filter = o.filter;
  if (o.max_features > 0) g.max_features = o.max_features;
  if (o.inlier_saturation > 0) g.inlier_saturation = o.inlier_saturation;
  checkGoalConfig(g);
  return g;
}

/// Writes `m` with feudalnav+posecheck's pose_stop_m chosen per episode to
/// o.write_model (the stop rule's own thresholds unchanged), noting the
/// previous value and how it was chosen.
void writeRecalibratedModel(const RecognitionBenchOptions& o, FeudalNavManifest m, const GoalThresholds& chosen) {
  const fs::path dir = fs::path(o.write_model).parent_path();
  for (const std::string& part : {m.hlm, m.worker})
    if (!fs::exists(dir / part))
      fail("bench recognition: --write-model '{}' has no '{}' beside it (copy the model directory first)", o.write_model, part);
  if (!chosen.report.at("found_within_budget").get<bool>())
    fail("bench recognition: no pose_stop_m keeps first stops beyond 1 m within the budget {}; '{}' not written",
         o.episode_budget, o.write_model);
  nlohmann::ordered_json note;
  note["why"] = "feudalnav+posecheck's pose_stop_m chosen per episode on the agent's own rollouts in train homes "
                "(feudalnav+nostop), with at most the budget of the episodes stopping first beyond 1 m";
  note["previous"] = {{"pose_stop_m", m.goal.pose_stop_m}};
  note["budget"] = o.episode_budget;
  note["rollouts_without_pose_check"] = chosen.report.at("without_pose_check");
  note["rollouts_chosen"] = chosen.report.at("chosen");
  note["git_revision"] = o.provenance.value("git_revision", std::string("unknown"));
  note["command"] = o.provenance.value("command_line", nlohmann::json()).dump();
  note["date_utc"] = o.provenance.value("started_utc", std::string());
  m.goal = chosen.config;
  m.extras["goal_pose_stop"] = note;
  writeFeudalNavManifest(o.write_model, m);
}

}  // namespace

void benchRecognition(const RecognitionBenchOptions& o) {
  if (o.episode_budget >= 0.0 && o.trajectories.empty())
    fail("bench recognition: --episode-budget needs --trajectories (the rollouts of feudalnav+nostop)");
  if (!o.write_model.empty() && o.episode_budget < 0.0)
    fail("bench recognition: --write-model '{}' needs --episode-budget", o.write_model);
  if (!o.write_model.empty() &&
      (o.recalibrate || !o.detector.empty() || !o.filter.empty() || o.max_features > 0 || o.inlier_saturation > 0))
    fail("bench recognition: --write-model '{}' writes the model's own matcher and thresholds: drop --recalibrate, "
         "--detector, --filter, --features and --saturation", o.write_model);
  const FeudalNavManifest m = readFeudalNavManifest(o.model);
  GoalSampleRequest q;
  q.scenes = o.scenes;
  q.hlm_dir = (fs::path(o.model).parent_path() / m.hlm).string();
  q.episodes = o.episodes;
  q.homes = o.homes;
  q.threads = o.threads;
  q.match = benchMatcher(m.goal, o);
  nlohmann::ordered_json calibration;
  if (o.recalibrate) {
    q.who = "bench recognition (calibration)";
    q.generator_seed = o.calibration_seed;
    const GoalThresholds chosen = chooseGoalThresholds(collectGoalSamples(q).samples, q.match);
    q.match = chosen.config;
    calibration = chosen.report;
    calibration["seed"] = o.calibration_seed;
  }
  q.generator_seed = o.seed;
  q.who = "bench recognition";
  q.other_home_negatives = true;
  q.trajectories = o.trajectories;
  q.every = o.every;
  q.goal_pose = o.episode_budget >= 0.0;
  const GoalSampleSet set = collectGoalSamples(q);
  nlohmann::ordered_json j = recognitionFigures(set.samples, q.match);
  j["matcher"] = {{"detector", q.match.detector}, {"filter", q.match.filter}, {"max_features", q.match.max_features},
                  {"inlier_saturation", q.match.inlier_saturation}};
  j["thresholds"] = o.recalibrate ? "recalibrated" : "the model's";
  j["frames_from"] = o.trajectories.empty() ? fmt::format("shortest-path walks, seed {}", o.seed)
                                            : fmt::format("recorded trajectories, every {} steps", o.every);
  if (o.recalibrate) j["calibration"] = calibration;
  if (o.episode_budget >= 0.0) {
    j["episode_calibration"] = chooseEpisodeThresholds(set.samples, q.match, o.episode_budget).report;
    const GoalThresholds pose = choosePoseStop(set.samples, q.match, o.episode_budget);
    j["pose_calibration"] = pose.report;
    if (!o.write_model.empty()) writeRecalibratedModel(o, m, pose);
  }
  j["check_ms"] = set.check_ms;
  j["episodes"] = set.episodes;
  j["homes"] = set.homes;
  j["seed"] = o.seed;
  fs::create_directories(o.out);
  writeFileAtomic(fs::path(o.out) / "recognition.json", j.dump(2) + "\n");
  drawPrecisionRecall(j, (fs::path(o.out) / "recognition_pr.png").string());
  if (o.json) {
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("bench recognition: %s/%s, %d keypoints, saturation %d, %s thresholds (alpha_m %.2f, psi %.2f)\n",
              q.match.detector.c_str(), q.match.filter.c_str(), q.match.max_features, q.match.inlier_saturation,
              o.recalibrate ? "recalibrated" : "the model's", q.match.alpha_m, q.match.psi);
  std::printf("bench recognition: %zu frames of %zu episodes in %zu train homes; precision %.3f, recall %.3f "
              "(%d true stops, %d false on own frames beyond 1 m, %d on foreign goals); %.1f ms a check\n",
              set.samples.size(), set.episodes, set.homes, j["precision"].is_null() ? NAN : j["precision"].get<double>(),
              j["recall"].is_null() ? NAN : j["recall"].get<double>(), j["true_stops"].get<int>(),
              j["false_stops_own"].get<int>(), j["false_stops_foreign"].get<int>(), set.check_ms);
  for (const auto& b : j["by_distance"])
    std::printf("  %-14s %6d frames  stop rate %s\n", b["band"].get<std::string>().c_str(), b["frames"].get<int>(),
                b["stop_rate"].is_null() ? "-" : fmt::format("{:.3f}", b["stop_rate"].get<double>()).c_str());
  const auto& w = j["walks"];
  std::printf("  walks: first stop within 1 m %.3f, beyond %.3f, never %.3f\n",
              w["first_stop_within_radius"].get<double>(), w["first_stop_beyond_radius"].get<double>(),
              w["never_stops"].get<double>());
  if (j.contains("episode_calibration")) {
    const auto& c = j["episode_calibration"];
    std::printf("  per episode (budget %.3f): alpha_m %.2f, psi %.2f: first stop within 1 m %.3f, beyond %.3f "
                "(the model's alpha_m %.2f, psi %.2f: %.3f, %.3f)%s\n",
                o.episode_budget, c["thresholds"]["alpha_m"].get<double>(), c["thresholds"]["psi"].get<double>(),
                c["chosen"]["first_stop_within_1m"].get<double>(), c["chosen"]["first_stop_beyond_1m"].get<double>(),
                q.match.alpha_m, q.match.psi, c["before"]["first_stop_within_1m"].get<double>(),
                c["before"]["first_stop_beyond_1m"].get<double>(),
                c["found_within_budget"].get<bool>() ? "" : "; nothing within the budget: thresholds kept");
    const auto& p = j["pose_calibration"];
    if (p["found_within_budget"].get<bool>())
      std::printf("  posecheck (budget %.3f): pose_stop_m %.1f: first stop within 1 m %.3f, beyond %.3f\n",
                  o.episode_budget, p["pose_stop_m"].get<double>(), p["chosen"]["first_stop_within_1m"].get<double>(),
                  p["chosen"]["first_stop_beyond_1m"].get<double>());
    else
      std::printf("  posecheck (budget %.3f): no pose_stop_m within the budget\n", o.episode_budget);
    if (!o.write_model.empty()) std::printf("wrote %s\n", o.write_model.c_str());
  }
  std::printf("wrote %s and recognition_pr.png\n", (fs::path(o.out) / "recognition.json").string().c_str());
}

}  // namespace navbench::feudalnav
