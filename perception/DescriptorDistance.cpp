#include "perception/DescriptorDistance.h"

#include "core/Error.h"

#include <Eigen/Core>

#include <algorithm>
#include <cstring>
#include <limits>

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define NAVBENCH_X86_KERNELS 1
#endif

namespace navbench::perception {

namespace {

using RowMajorF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Per-thread staging buffers (reused: a match then allocates nothing).
struct Staging {
  std::vector<float> a, b, norm_a, norm_b;
};
thread_local Staging staging;

void checkPair(const cv::Mat& a, const cv::Mat& b, const char* what) {
  if (a.type() != CV_8U || b.type() != CV_8U || a.cols != b.cols)
    fail("{}: descriptors must be 8-bit with equal lengths (got types {} and {}, {} and {} bytes)", what, a.type(),
         b.type(), a.cols, b.cols);
}

/// Squared norm of each row, as exact integers.
void rowNorms(const cv::Mat& m, std::vector<float>& out, size_t padded) {
  out.assign(padded, 0.0f);
  for (int i = 0; i < m.rows; ++i) {
    const uint8_t* p = m.ptr<uint8_t>(i);
    int64_t s = 0;
    for (int k = 0; k < m.cols; ++k) s += static_cast<int>(p[k]) * p[k];
    out[static_cast<size_t>(i)] = static_cast<float>(s);
  }
}

void squaredL2Eigen(const cv::Mat& a, const cv::Mat& b, std::vector<float>& out) {
  // OpenCV's conversion is vectorised; Eigen's cast from bytes is not (~20x slower).
  staging.a.resize(a.total());
  staging.b.resize(b.total());
  a.convertTo(cv::Mat(a.rows, a.cols, CV_32F, staging.a.data()), CV_32F);
  b.convertTo(cv::Mat(b.rows, b.cols, CV_32F, staging.b.data()), CV_32F);
  const Eigen::Map<const RowMajorF> fa(staging.a.data(), a.rows, a.cols), fb(staging.b.data(), b.rows, b.cols);
  Eigen::Map<RowMajorF> dist(out.data(), a.rows, b.rows);
  dist.noalias() = -2.0f * fa * fb.transpose();
  // Norms first: a broadcast expression would be re-evaluated per column.
  rowNorms(a, staging.norm_a, static_cast<size_t>(a.rows));
  rowNorms(b, staging.norm_b, static_cast<size_t>(b.rows));
  dist.colwise() += Eigen::Map<const Eigen::VectorXf>(staging.norm_a.data(), a.rows);
  dist.rowwise() += Eigen::Map<const Eigen::RowVectorXf>(staging.norm_b.data(), b.rows);
}

/// One value offered to a (best, second, arg) triple: a smaller one moves
/// the best to second; ties keep the first index.
template <typename T>
inline void offer(T v, int index, T& best, T& second, int& arg) {
  if (v < best) {
    second = best;
    best = v;
    arg = index;
  } else if (v < second) {
    second = v;
  }
}

template <typename T>
void nearestTwoScalar(const T* dist, size_t na, size_t nb, NearestTwo<T>& o) {
  const T kNone = std::numeric_limits<T>::max();
  o.row_best.assign(na, kNone), o.row_second.assign(na, kNone), o.row_arg.assign(na, -1);
  o.col_best.assign(nb, kNone), o.col_second.assign(nb, kNone), o.col_arg.assign(nb, -1);
  for (size_t i = 0; i < na; ++i) {
    const T* d = dist + i * nb;
    T best = kNone, second = kNone;
    int arg = -1;
    for (size_t j = 0; j < nb; ++j) {
      offer(d[j], static_cast<int>(j), best, second, arg);
      offer(d[j], static_cast<int>(i), o.col_best[j], o.col_second[j], o.col_arg[j]);
    }
    o.row_best[i] = best;
    o.row_second[i] = second;
    o.row_arg[i] = arg;
  }
}

#ifdef NAVBENCH_X86_KERNELS

/// nearestTwoScalar eight columns at a time, branch-free: a value below the
/// best moves the best to second (min(max(v, best), second) is that second
/// in both cases). A row keeps eight lanes (columns j = lane mod 8), merged
/// at the end: the least best, the lowest index among equal bests.
__attribute__((target("avx2"))) void nearestTwoAvx2(const int32_t* dist, size_t na, size_t nb, NearestTwo<int32_t>& o) {
  constexpr int32_t kNone = std::numeric_limits<int32_t>::max();
  o.row_best.assign(na, kNone), o.row_second.assign(na, kNone), o.row_arg.assign(na, -1);
  o.col_best.assign(nb, kNone), o.col_second.assign(nb, kNone), o.col_arg.assign(nb, -1);
  const size_t nb8 = nb / 8 * 8;
  int32_t* cb = o.col_best.data();
  int32_t* cs = o.col_second.data();
  int* ca = o.col_arg.data();
  for (size_t i = 0; i < na; ++i) {
    const int32_t* d = dist + i * nb;
    __m256i rb = _mm256_set1_epi32(kNone), rs = rb, ra = _mm256_set1_epi32(-1);
    __m256i idx = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const __m256i vi = _mm256_set1_epi32(static_cast<int>(i)), eight = _mm256_set1_epi32(8);
    for (size_t j = 0; j < nb8; j += 8, idx = _mm256_add_epi32(idx, eight)) {
      const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(d + j));
      const __m256i lt = _mm256_cmpgt_epi32(rb, v);
      rs = _mm256_min_epi32(_mm256_max_epi32(v, rb), rs);
      rb = _mm256_min_epi32(rb, v);
      ra = _mm256_blendv_epi8(ra, idx, lt);
      auto* pb = reinterpret_cast<__m256i*>(cb + j);
      auto* ps = reinterpret_cast<__m256i*>(cs + j);
      auto* pa = reinterpret_cast<__m256i*>(ca + j);
      const __m256i b = _mm256_loadu_si256(pb);
      const __m256i clt = _mm256_cmpgt_epi32(b, v);
      _mm256_storeu_si256(ps, _mm256_min_epi32(_mm256_max_epi32(v, b), _mm256_loadu_si256(ps)));
      _mm256_storeu_si256(pb, _mm256_min_epi32(b, v));
      _mm256_storeu_si256(pa, _mm256_blendv_epi8(_mm256_loadu_si256(pa), vi, clt));
    }
    alignas(32) int32_t lb[8], ls[8], la[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(lb), rb);
    _mm256_store_si256(reinterpret_cast<__m256i*>(ls), rs);
    _mm256_store_si256(reinterpret_cast<__m256i*>(la), ra);
    int32_t best = kNone, second = kNone;
    int arg = -1;
    for (int l = 0; l < 8; ++l) {
      if (la[l] < 0) continue;
      second = std::min(std::max(best, lb[l]), std::min(second, ls[l]));
      if (lb[l] < best || (lb[l] == best && la[l] < arg)) arg = la[l];
      best = std::min(best, lb[l]);
    }
    for (size_t j = nb8; j < nb; ++j) {  // the tail, scalar, as nearestTwoScalar
      offer(d[j], static_cast<int>(j), best, second, arg);
      offer(d[j], static_cast<int>(i), cb[j], cs[j], ca[j]);
    }
    o.row_best[i] = best;
    o.row_second[i] = second;
    o.row_arg[i] = arg;
  }
}

/// Register-blocked product: 4 rows of a against 16 columns of b^T per
/// block, 8 accumulators, then |x|^2 + |y|^2 - 2 x.y on the way out. `at` is
/// a (rows padded to 4, zeros), `bt` is b transposed (d x nbp, columns
/// padded to 16, zeros), norm_b padded to nbp.
__attribute__((target("avx2,fma"))) void squaredL2Avx2Kernel(const float* at, const float* bt, const float* norm_a,
                                                              const float* norm_b, int na, int nb, int nbp, int d,
                                                              float* out) {
  const __m256 minus_two = _mm256_set1_ps(-2.0f);
  for (int i0 = 0; i0 < na; i0 += 4) {
    const float* a0 = at + static_cast<size_t>(i0) * d;
    const float* a1 = a0 + d;
    const float* a2 = a1 + d;
    const float* a3 = a2 + d;
    for (int j0 = 0; j0 < nbp; j0 += 16) {
      __m256 c00 = _mm256_setzero_ps(), c01 = _mm256_setzero_ps(), c10 = _mm256_setzero_ps(),
             c11 = _mm256_setzero_ps(), c20 = _mm256_setzero_ps(), c21 = _mm256_setzero_ps(),
             c30 = _mm256_setzero_ps(), c31 = _mm256_setzero_ps();
      const float* col = bt + j0;
      for (int k = 0; k < d; ++k, col += nbp) {
        const __m256 b0 = _mm256_loadu_ps(col), b1 = _mm256_loadu_ps(col + 8);
        __m256 x = _mm256_broadcast_ss(a0 + k);
        c00 = _mm256_fmadd_ps(x, b0, c00);
        c01 = _mm256_fmadd_ps(x, b1, c01);
        x = _mm256_broadcast_ss(a1 + k);
        c10 = _mm256_fmadd_ps(x, b0, c10);
        c11 = _mm256_fmadd_ps(x, b1, c11);
        x = _mm256_broadcast_ss(a2 + k);
        c20 = _mm256_fmadd_ps(x, b0, c20);
        c21 = _mm256_fmadd_ps(x, b1, c21);
        x = _mm256_broadcast_ss(a3 + k);
        c30 = _mm256_fmadd_ps(x, b0, c30);
        c31 = _mm256_fmadd_ps(x, b1, c31);
      }
      const __m256 nb0 = _mm256_loadu_ps(norm_b + j0), nb1 = _mm256_loadu_ps(norm_b + j0 + 8);
      const __m256 acc[4][2] = {{c00, c01}, {c10, c11}, {c20, c21}, {c30, c31}};
      const int cols = std::min(16, nb - j0);
      for (int r = 0; r < 4 && i0 + r < na; ++r) {
        const __m256 n = _mm256_set1_ps(norm_a[i0 + r]);
        const __m256 d0 = _mm256_fmadd_ps(minus_two, acc[r][0], _mm256_add_ps(n, nb0));
        const __m256 d1 = _mm256_fmadd_ps(minus_two, acc[r][1], _mm256_add_ps(n, nb1));
        float* dst = out + static_cast<size_t>(i0 + r) * nb + j0;
        if (cols == 16) {
          _mm256_storeu_ps(dst, d0);
          _mm256_storeu_ps(dst + 8, d1);
        } else {
          alignas(32) float tmp[16];
          _mm256_store_ps(tmp, d0);
          _mm256_store_ps(tmp + 8, d1);
          std::memcpy(dst, tmp, sizeof(float) * static_cast<size_t>(cols));
        }
      }
    }
  }
}

void squaredL2Avx2(const cv::Mat& a, const cv::Mat& b, std::vector<float>& out) {
  const int d = a.cols, na = a.rows, nb = b.rows;
  const int nap = (na + 3) / 4 * 4, nbp = (nb + 15) / 16 * 16;
  staging.a.assign(static_cast<size_t>(nap) * d, 0.0f);
  a.convertTo(cv::Mat(na, d, CV_32F, staging.a.data()), CV_32F);
  cv::Mat bt8;
  cv::transpose(b, bt8);  // d x nb
  staging.b.assign(static_cast<size_t>(d) * nbp, 0.0f);
  bt8.convertTo(cv::Mat(d, nb, CV_32F, staging.b.data(), static_cast<size_t>(nbp) * sizeof(float)), CV_32F);
  rowNorms(a, staging.norm_a, static_cast<size_t>(na));
  rowNorms(b, staging.norm_b, static_cast<size_t>(nbp));
  squaredL2Avx2Kernel(staging.a.data(), staging.b.data(), staging.norm_a.data(), staging.norm_b.data(), na, nb, nbp, d,
                      out.data());
}

/// Hamming with the POPCNT instruction (the baseline x86-64 lacks it, and
/// __builtin_popcountll would call a bit-twiddling helper).
__attribute__((target("popcnt"))) void hammingPopcnt(const cv::Mat& a, const cv::Mat& b, int32_t* dist) {
  const int words = a.cols / 8;
  for (int i = 0; i < a.rows; ++i) {
    const uint64_t* x = a.ptr<uint64_t>(i);
    if (words == 4) {  // ORB's 32 bytes, unrolled
      const uint64_t x0 = x[0], x1 = x[1], x2 = x[2], x3 = x[3];
      for (int j = 0; j < b.rows; ++j) {
        const uint64_t* y = b.ptr<uint64_t>(j);
        *dist++ = static_cast<int32_t>(__builtin_popcountll(x0 ^ y[0]) + __builtin_popcountll(x1 ^ y[1]) +
                                       __builtin_popcountll(x2 ^ y[2]) + __builtin_popcountll(x3 ^ y[3]));
      }
      continue;
    }
    for (int j = 0; j < b.rows; ++j) {
      const uint64_t* y = b.ptr<uint64_t>(j);
      int s = 0;
      for (int w = 0; w < words; ++w) s += __builtin_popcountll(x[w] ^ y[w]);
      *dist++ = s;
    }
  }
}

/// ORB's 32-byte descriptors, eight of b at a time with AVX-512's vector
/// popcount: b is laid out word-major first (word w of every row together),
/// so one load holds word w of eight rows and the four words' counts add
/// lane by lane into those rows' distances.
__attribute__((target("avx512f,avx512vpopcntdq,popcnt"))) void hamming32Avx512(const cv::Mat& a, const cv::Mat& b,
                                                                             int32_t* dist) {
  const auto load = [](const cv::Mat& m, int r, uint64_t (&w)[4]) { std::memcpy(w, m.ptr(r), 32); };  // any alignment
  const size_t nb = static_cast<size_t>(b.rows), nb8 = nb / 8 * 8;
  thread_local std::vector<uint64_t> words;  // 4 x nb8, reused
  words.resize(4 * nb8);
  uint64_t x[4], y[4];
  for (size_t j = 0; j < nb8; ++j) {
    load(b, static_cast<int>(j), y);
    for (size_t w = 0; w < 4; ++w) words[w * nb8 + j] = y[w];
  }
  for (int i = 0; i < a.rows; ++i) {
    load(a, i, x);
    const __m512i x0 = _mm512_set1_epi64(static_cast<long long>(x[0])), x1 = _mm512_set1_epi64(static_cast<long long>(x[1])),
                  x2 = _mm512_set1_epi64(static_cast<long long>(x[2])), x3 = _mm512_set1_epi64(static_cast<long long>(x[3]));
    int32_t* row = dist + static_cast<size_t>(i) * nb;
    for (size_t j = 0; j < nb8; j += 8) {
      const __m512i c0 = _mm512_popcnt_epi64(_mm512_xor_si512(x0, _mm512_loadu_si512(words.data() + j)));
      const __m512i c1 = _mm512_popcnt_epi64(_mm512_xor_si512(x1, _mm512_loadu_si512(words.data() + nb8 + j)));
      const __m512i c2 = _mm512_popcnt_epi64(_mm512_xor_si512(x2, _mm512_loadu_si512(words.data() + 2 * nb8 + j)));
      const __m512i c3 = _mm512_popcnt_epi64(_mm512_xor_si512(x3, _mm512_loadu_si512(words.data() + 3 * nb8 + j)));
      const __m512i sum = _mm512_add_epi64(_mm512_add_epi64(c0, c1), _mm512_add_epi64(c2, c3));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(row + j), _mm512_cvtepi64_epi32(sum));
    }
    for (size_t j = nb8; j < nb; ++j) {  // the tail, one row at a time
      load(b, static_cast<int>(j), y);
      row[j] = static_cast<int32_t>(__builtin_popcountll(x[0] ^ y[0]) + __builtin_popcountll(x[1] ^ y[1]) +
                                    __builtin_popcountll(x[2] ^ y[2]) + __builtin_popcountll(x[3] ^ y[3]));
    }
  }
}

const bool kHaveAvx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
const bool kHavePopcnt = __builtin_cpu_supports("popcnt");
const bool kHaveAvx512Popcnt = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vpopcntdq");

#endif  // NAVBENCH_X86_KERNELS

}  // namespace

void squaredL2Matrix(const cv::Mat& a, const cv::Mat& b, std::vector<float>& out, DistanceKernel kernel) {
  checkPair(a, b, "squaredL2Matrix");
  out.resize(static_cast<size_t>(a.rows) * static_cast<size_t>(b.rows));
  if (a.empty() || b.empty()) return;
#ifdef NAVBENCH_X86_KERNELS
  if (kernel == DistanceKernel::Best && kHaveAvx2) return squaredL2Avx2(a, b, out);
#endif
  squaredL2Eigen(a, b, out);
}

void nearestTwo(const int32_t* dist, size_t na, size_t nb, NearestTwo<int32_t>& out, DistanceKernel kernel) {
#ifdef NAVBENCH_X86_KERNELS
  if (kernel == DistanceKernel::Best && kHaveAvx2) return nearestTwoAvx2(dist, na, nb, out);
#endif
  nearestTwoScalar(dist, na, nb, out);
}

void nearestTwo(const float* dist, size_t na, size_t nb, NearestTwo<float>& out) { nearestTwoScalar(dist, na, nb, out); }

void hammingMatrix(const cv::Mat& a, const cv::Mat& b, std::vector<int32_t>& out, DistanceKernel kernel) {
  checkPair(a, b, "hammingMatrix");
  out.resize(static_cast<size_t>(a.rows) * static_cast<size_t>(b.rows));
  if (a.empty() || b.empty()) return;
#ifdef NAVBENCH_X86_KERNELS
  // Row starts must be 8-byte words: any continuous matrix of whole words.
  if (kernel == DistanceKernel::Best && a.cols == 32 && kHaveAvx512Popcnt) return hamming32Avx512(a, b, out.data());
  if (kernel == DistanceKernel::Best && kHavePopcnt && a.cols % 8 == 0 && a.isContinuous() && b.isContinuous())
    return hammingPopcnt(a, b, out.data());
#endif
  cv::Mat dist(a.rows, b.rows, CV_32S, out.data());
  cv::batchDistance(a, b, dist, CV_32S, cv::noArray(), cv::NORM_HAMMING);
  NAVBENCH_ASSERT(dist.data == reinterpret_cast<uchar*>(out.data()));
}

}  // namespace navbench::perception
