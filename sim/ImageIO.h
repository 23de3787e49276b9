#pragma once
// PNG output for people (RGB frames, colour-mapped depth) and .npy output
// for programs (exact values).
#include <opencv2/core.hpp>

#include <string>

namespace navbench::sim {

/// Writes an RGB (CV_8UC3, RGB order) or grey image as PNG. Throws
/// navbench::Error naming the path when it cannot be written.
void writePng(const std::string& path, const cv::Mat& rgb);
/// Colour-maps depth in meters (0 = none, drawn black) to a TURBO PNG a person
/// can read; max_depth <= 0 picks the frame's 99th percentile.
cv::Mat colorizeDepth(const cv::Mat& depth, float max_depth = 0.0f);
/// Reads a PNG/JPEG as RGB; throws navbench::Error when missing or corrupt.
cv::Mat readRgb(const std::string& path);
/// Writes a continuous CV_8U or CV_32F image (1 or 3 channels) as a NumPy
/// .npy file (H x W or H x W x C, little-endian), bit for bit. Throws
/// navbench::Error naming the path when it cannot be written.
void writeNpy(const std::string& path, const cv::Mat& image);

}  // namespace navbench::sim
