#pragma once
// Distance matrices between two images' keypoint descriptors: the cost of
// one keypoint match, so the matcher's hot spot. Two kernels each:
//  - squared L2 of 8-bit (SIFT) descriptors: AVX2+FMA where the CPU has it,
//    else Eigen's matrix product (the build's baseline is SSE2);
//  - Hamming of bit strings (ORB): POPCNT where the CPU has it, else OpenCV.
// Every partial sum is an integer below 2^24, exact in float, so both kernels
// give the same matrix bit for bit.
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace navbench::feudalnav {

enum class DistanceKernel {
  Best,      ///< the fastest the CPU runs
  Portable,  ///< no instruction beyond the build's baseline
};

/// Squared L2 distances of every row of a to every row of b (CV_8U, same
/// number of columns) into `out`, a.rows x b.rows, row-major (resized; its
/// capacity is reused).
void squaredL2Matrix(const cv::Mat& a, const cv::Mat& b, std::vector<float>& out,
                     DistanceKernel kernel = DistanceKernel::Best);

/// Hamming distances (bits) of every row of a to every row of b (CV_8U,
/// same number of columns) into `out`, a.rows x b.rows, row-major.
void hammingMatrix(const cv::Mat& a, const cv::Mat& b, std::vector<int32_t>& out,
                   DistanceKernel kernel = DistanceKernel::Best);

}  // namespace navbench::feudalnav
