#pragma once
// Distance matrices between two images' keypoint descriptors: the cost of
// one keypoint match, so the matcher's hot spot. Two kernels each:
//  - squared L2 of 8-bit (SIFT) descriptors: AVX2+FMA where the CPU has it,
//    else Eigen's matrix product (the build's baseline is SSE2);
//  - Hamming of bit strings (ORB): AVX-512's vector popcount for 32 bytes,
//    else POPCNT, where the CPU has them; else OpenCV.
// Every partial sum is an integer below 2^24, exact in float, so both kernels
// give the same matrix bit for bit.
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace navbench::perception {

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

/// Each row's and each column's two nearest in an na x nb distance matrix:
/// the least value, the second least (a tie counts twice) and the first index
/// holding the least (-1 and the type's maximum when there is none).
template <typename T>
struct NearestTwo {
  std::vector<T> row_best, row_second, col_best, col_second;
  std::vector<int> row_arg, col_arg;
};

/// NearestTwo of `dist` (na x nb, row-major); Best reads Hamming matrices
/// eight columns at a time with AVX2 where the CPU has it, with the same
/// answer as the scalar pass. `out`'s capacity is reused.
void nearestTwo(const int32_t* dist, size_t na, size_t nb, NearestTwo<int32_t>& out,
                DistanceKernel kernel = DistanceKernel::Best);
void nearestTwo(const float* dist, size_t na, size_t nb, NearestTwo<float>& out);

}  // namespace navbench::perception
