#include "agents/feudalnav/train/ClickScores.h"

#include "core/Protocol.h"

#include <cmath>

namespace navbench::feudalnav {

namespace {

agents::Click scaled(const agents::Click& c, const cv::Mat& depth) {
  return {c.u * depth.cols / kProtocol.width, c.v * depth.rows / kProtocol.height};
}

bool sameActions(const agents::DetActions& a, const agents::DetActions& b) {
  if (a.count != b.count) return false;
  for (int i = 0; i < a.count; ++i)
    if (a[i] != b[i]) return false;
  return true;
}

double ratio(double x, size_t n) { return n > 0 ? x / static_cast<double>(n) : std::nan(""); }

}  // namespace

void ClickTally::add(const agents::Click& predicted, const agents::Click& expert, const cv::Mat& depth) {
  const double e = std::hypot(predicted.u - expert.u, predicted.v - expert.v);
  ++n_;
  error_sum_ += e;
  within_ += e <= kWithinPixels ? 1.0 : 0.0;
  agree_ += sameActions(agents::detWorkerActions(scaled(predicted, depth), depth),
                        agents::detWorkerActions(scaled(expert, depth), depth))
                ? 1.0
                : 0.0;
}

double ClickTally::meanPixelError() const { return ratio(error_sum_, n_); }
double ClickTally::withinFraction() const { return ratio(within_, n_); }
double ClickTally::actionAgreement() const { return ratio(agree_, n_); }

}  // namespace navbench::feudalnav
