#include "agents/feudalnav/AreaResize.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace navbench::feudalnav {

namespace {

/// One source pixel's share of an output cell.
struct Tap {
  int source;
  float weight;
};
/// An output cell's taps, in source order, and the sources they span.
struct Cell {
  int first_tap, taps, first_source, last_source;
};

/// The cells of an axis of n source pixels shrunk to m: cell d covers
/// [d * n / m, (d + 1) * n / m), and a pixel's weight is the part of it
/// inside, over the cell's width. Slivers under 1e-3 pixel are left out.
void axisCells(int n, int m, std::vector<Cell>& cells, std::vector<Tap>& taps) {
  const double scale = static_cast<double>(n) / m;
  cells.clear();
  taps.clear();
  for (int d = 0; d < m; ++d) {
    const double lo = d * scale, hi = lo + scale, width = std::min(scale, n - lo);
    const int last = std::min(static_cast<int>(std::floor(hi)), n - 1);
    const int first = std::min(static_cast<int>(std::ceil(lo)), last);
    const int begin = static_cast<int>(taps.size());
    if (first - lo > 1e-3) taps.push_back({first - 1, static_cast<float>((first - lo) / width)});
    for (int s = first; s < last; ++s) taps.push_back({s, static_cast<float>(1.0 / width)});
    if (hi - last > 1e-3) taps.push_back({last, static_cast<float>(std::min(std::min(hi - last, 1.0), width) / width)});
    const int count = static_cast<int>(taps.size()) - begin;
    cells.push_back({begin, count, count > 0 ? taps[static_cast<size_t>(begin)].source : 0,
                     count > 0 ? taps.back().source : -1});
  }
}

/// The first and last pixel of a row with a non-zero byte; false when all are zero.
bool nonZeroSpan(const uint8_t* row, int pixels, int channels, int& first, int& last) {
  const size_t bytes = static_cast<size_t>(pixels) * static_cast<size_t>(channels);
  size_t lo = 0;
  uint64_t word = 0;
  while (lo + 8 <= bytes && (std::memcpy(&word, row + lo, 8), word == 0)) lo += 8;
  while (lo < bytes && row[lo] == 0) ++lo;
  if (lo == bytes) return false;
  size_t hi = bytes;
  while (hi >= lo + 8 && (std::memcpy(&word, row + hi - 8, 8), word == 0)) hi -= 8;
  while (row[hi - 1] == 0) --hi;
  first = static_cast<int>(lo) / channels;
  last = static_cast<int>(hi - 1) / channels;
  return true;
}

template <int CN>  // 1, 3 or 4
void shrink(const cv::Mat& src, cv::Mat& dst) {
  std::vector<Cell> cols, rows;
  std::vector<Tap> col_taps, row_taps;
  axisCells(src.cols, dst.cols, cols, col_taps);
  axisCells(src.rows, dst.rows, rows, row_taps);
  const int width = dst.cols;
  std::vector<float> sum(static_cast<size_t>(CN * width));
  for (int dy = 0; dy < dst.rows; ++dy) {
    // sum starts at 0: 0 + x is x, as a first row's beta * buf would be.
    std::fill(sum.begin(), sum.end(), 0.0f);
    const Cell& cell = rows[static_cast<size_t>(dy)];
    for (int k = 0; k < cell.taps; ++k) {
      const Tap& ry = row_taps[static_cast<size_t>(cell.first_tap + k)];
      const uint8_t* s = src.ptr<uint8_t>(ry.source);
      int first = 0, last = 0;
      if (!nonZeroSpan(s, src.cols, CN, first, last)) continue;  // adds zeros
      for (int dx = 0; dx < width; ++dx) {
        const Cell& cx = cols[static_cast<size_t>(dx)];
        if (cx.last_source < first || cx.first_source > last) continue;  // adds zeros
        // Channels as separate accumulators (kept in registers).
        float b0 = 0.0f, b1 = 0.0f, b2 = 0.0f, b3 = 0.0f;
        const Tap* t = col_taps.data() + cx.first_tap;
        for (int j = 0; j < cx.taps; ++j) {
          const uint8_t* p = s + CN * t[j].source;
          const float w = t[j].weight;
          b0 = b0 + static_cast<float>(p[0]) * w;
          if constexpr (CN > 1) {
            b1 = b1 + static_cast<float>(p[1]) * w;
            b2 = b2 + static_cast<float>(p[2]) * w;
          }
          if constexpr (CN > 3) b3 = b3 + static_cast<float>(p[3]) * w;
        }
        float* o = sum.data() + CN * dx;
        o[0] += ry.weight * b0;
        if constexpr (CN > 1) {
          o[1] += ry.weight * b1;
          o[2] += ry.weight * b2;
        }
        if constexpr (CN > 3) o[3] += ry.weight * b3;
      }
    }
    uint8_t* d = dst.ptr<uint8_t>(dy);
    for (size_t i = 0; i < sum.size(); ++i) d[i] = cv::saturate_cast<uint8_t>(sum[i]);
  }
}

}  // namespace

void areaResize(const cv::Mat& src, cv::Size size, cv::Mat& dst) {
  const int cn = src.channels();
  const bool shrinking = size.width >= 1 && size.height >= 1 && size.width <= src.cols && size.height <= src.rows;
  // OpenCV averages integral ratios another way (integer box sums).
  const bool integral = shrinking && src.cols % size.width == 0 && src.rows % size.height == 0;
  if (src.depth() != CV_8U || !(cn == 1 || cn == 3 || cn == 4) || !shrinking || integral) {  // empty: not shrinking
    cv::resize(src, dst, size, 0, 0, cv::INTER_AREA);
    return;
  }
  if (dst.data == src.data) dst.release();  // not in place
  dst.create(size, src.type());
  switch (cn) {
    case 1: shrink<1>(src, dst); break;
    case 3: shrink<3>(src, dst); break;
    default: shrink<4>(src, dst); break;
  }
}

}  // namespace navbench::feudalnav
