#pragma once
// A DD-PPO model's learning curve, MODEL_DIR/curve.csv: one row per
// validation run (steps, wall hours, validation success and SPL, episodes,
// the training window's success and return), appended as training goes.
#include <filesystem>
#include <vector>

namespace navbench::ddppo {

struct CurveRow {
  long long steps = 0;
  double hours = 0.0;  ///< training wall time so far
  double success = 0.0, spl = 0.0;  ///< on the validation episodes (fractions)
  size_t episodes = 0;              ///< validation episodes run
  double train_success = 0.0, train_return = 0.0;  ///< the last 100 training episodes
};

/// The rows of `path`; none when the file does not exist. navbench::Error
/// naming the file for another header or a malformed row.
std::vector<CurveRow> readCurve(const std::filesystem::path& path);
/// Writes `rows` (header first) atomically.
void writeCurve(const std::filesystem::path& path, const std::vector<CurveRow>& rows);

}  // namespace navbench::ddppo
