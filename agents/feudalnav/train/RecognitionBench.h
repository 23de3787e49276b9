#pragma once
// `navbench bench recognition`: FeudalNav's goal recogniser measured as a
// classifier of "stop here" against "within the success radius", on frames
// of shortest-path walks of validation episodes made in train homes (never
// test homes; another seed than the calibration's), each matched against its
// goal and, as negatives, against another episode's goal (GoalThresholds.h's
// rule) and a goal of another home (aliasing across homes). It reports precision and recall, the stop rate by distance band and
// recall by heading band, the cost of a check, the matcher's inliers between
// views of different places (the homes' perceptual aliasing) against views
// of the same place, and a precision-recall curve over alpha_m, drawn.
#include "agents/feudalnav/GoalThresholds.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace navbench::feudalnav {

/// The figures of `samples` for the stop rule of `goal` (its alpha_m, psi,
/// stop depth and latent gate). Foreign goals' frames count as negatives
/// with the gate passed (their latent distance is not measured): at worst
/// they overcount false stops. Keys: frames, positives, negatives_own,
/// negatives_foreign, true_stops, false_stops_own, false_stops_foreign,
/// precision, recall, by_distance, by_heading_within_radius,
/// misses_within_radius (which clause of the rule each miss failed first),
/// aliasing_inliers, pr_curve ([alpha_m, precision, recall]).
nlohmann::ordered_json recognitionFigures(const std::vector<GoalSample>& samples, const GoalConfig& goal);

/// Draws `figures`' precision-recall curve and its operating point as a PNG.
void drawPrecisionRecall(const nlohmann::ordered_json& figures, const std::string& png);

struct RecognitionBenchOptions {
  std::string scenes;  ///< train homes
  std::string model;   ///< a FeudalNav model.json: its goal thresholds and its HLM
  std::string out;     ///< recognition.json and recognition_pr.png
  int episodes = 60;
  int homes = 10;
  uint64_t seed = 7;   ///< the validation episodes' generator seed (calibration's is 101)
  int threads = 0;
  bool json = false;
  /// The matcher, when not the model's (empty or 0: the model's): a lever
  /// measured with the model's thresholds, or with --recalibrate its own.
  std::string detector, filter;
  int max_features = 0, inlier_saturation = 0;
  /// Thresholds chosen for the matcher as `train feudalnav` chooses them
  /// (GoalThresholds.h), on frames of other episodes of the same homes
  /// (generator seed `calibration_seed`), before the bench's frames are read.
  bool recalibrate = false;
  uint64_t calibration_seed = 101;
  /// Not empty: the frames are the poses of an agent's own trajectories
  /// (`eval --trajectories` on train-home episodes, every `every`-th step)
  /// rather than shortest-path walks.
  std::string trajectories;
  int every = 2;
  /// >= 0 (with --trajectories of feudalnav+nostop, every pose): the stop
  /// rule replayed per episode on the rollouts: alpha_m and psi chosen with
  /// first stops beyond 1 m in at most this fraction of the walks
  /// (chooseEpisodeThresholds, reported), and feudalnav+posecheck's
  /// pose_stop_m (choosePoseStop).
  double episode_budget = -1.0;
  /// Not empty (with episode_budget): writes --model's manifest there with
  /// that pose_stop_m and a note of how it was chosen (a model.json in a
  /// directory holding the same parts: the model's own, or a copy).
  std::string write_model;
  nlohmann::json provenance;  ///< this process's (git revision, command line, time): for that note
};

/// Runs the bench and prints its figures. Throws navbench::Error for missing
/// or test homes and a malformed model.
void benchRecognition(const RecognitionBenchOptions& options);

}  // namespace navbench::feudalnav
