#pragma once
// The learning curve of a DD-PPO model directory (curve.csv) as a picture.
#include <opencv2/core.hpp>

#include <string>

namespace navbench::ddppo {

/// Validation success and SPL (and training success) against millions of
/// steps, read from MODEL_DIR/curve.csv; `caption` is printed under the plot
/// (what made it). Throws navbench::Error naming the file when it is
/// missing, malformed or has no rows.
cv::Mat drawCurve(const std::string& model_dir, const std::string& caption);

}  // namespace navbench::ddppo
