#include "core/ImageBatch.h"

#include "core/Error.h"
#include "core/SeededRng.h"

#include <algorithm>

namespace navbench {

std::vector<size_t> sampleOrder(size_t n, std::mt19937_64* rng) {
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  if (rng)
    for (size_t i = n; i > 1; --i) std::swap(order[i - 1], order[uniformIndex(*rng, i)]);
  return order;
}

std::vector<std::vector<size_t>> splitBatches(const std::vector<size_t>& order, size_t batch) {
  if (batch == 0) fail("frame batches: batch size must be at least 1");
  std::vector<std::vector<size_t>> out;
  for (size_t i = 0; i < order.size(); i += batch)
    out.emplace_back(order.begin() + static_cast<long>(i),
                     order.begin() + static_cast<long>(std::min(order.size(), i + batch)));
  return out;
}

}  // namespace navbench
