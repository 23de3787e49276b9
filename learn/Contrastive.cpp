#include "learn/Contrastive.h"

#include "core/Error.h"

namespace navbench::learn {

namespace F = torch::nn::functional;
namespace nn = torch::nn;

namespace {

torch::Tensor unit(const torch::Tensor& x) { return F::normalize(x, F::NormalizeFuncOptions().dim(1)); }

nn::Sequential projectorOf(int in, int hidden, int out) {
  return nn::Sequential(nn::Linear(in, hidden), nn::BatchNorm1d(hidden), nn::ReLU(), nn::Linear(hidden, out),
                        nn::BatchNorm1d(nn::BatchNorm1dOptions(out).affine(false)));
}

/// Writes the rows of `rows` (detached) into the ring buffer `ring` from
/// row `cursor` on, wrapping, and advances the cursor (an int64 scalar).
void writeRing(torch::Tensor& ring, torch::Tensor& cursor, const torch::Tensor& rows) {
  torch::NoGradGuard no_grad;
  const int64_t size = ring.size(0);
  int64_t at = cursor.item<int64_t>();
  for (int64_t i = 0; i < rows.size(0); ++i) {
    ring[at].copy_(rows[i].detach());
    at = (at + 1) % size;
  }
  cursor.fill_(at);
}

}  // namespace

torch::Tensor assignGroups(const torch::Tensor& z, const torch::Tensor& groups) {
  torch::NoGradGuard no_grad;
  return torch::mm(unit(z), unit(groups).t()).argmax(1);
}

torch::Tensor updatedGroups(const torch::Tensor& groups, const torch::Tensor& z, double beta) {
  torch::NoGradGuard no_grad;
  const torch::Tensor zn = unit(z.detach());
  const torch::Tensor a = assignGroups(zn, groups);
  const int64_t k = groups.size(0);
  // Per-group sums and counts by scatter (index_add), then the moving average.
  torch::Tensor sums = torch::zeros_like(groups).index_add_(0, a, zn);
  torch::Tensor counts = torch::zeros({k}, groups.options()).index_add_(0, a, torch::ones({zn.size(0)}, groups.options()));
  const torch::Tensor has = (counts > 0).unsqueeze(1);
  const torch::Tensor mean = sums / counts.clamp_min(1.0).unsqueeze(1);
  return torch::where(has, beta * groups + (1.0 - beta) * mean, groups);
}

torch::Tensor smogLoss(const torch::Tensor& p, const torch::Tensor& groups, const torch::Tensor& assignments,
                       double tau) {
  const torch::Tensor logits = torch::mm(unit(p), unit(groups.detach()).t()) / tau;
  return F::cross_entropy(logits, assignments);
}

torch::Tensor mocoLoss(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& queue, double tau) {
  const torch::Tensor qn = unit(q), kn = unit(k.detach());
  const torch::Tensor positive = (qn * kn).sum(1, true);
  const torch::Tensor negative = torch::mm(qn, queue.detach().t());
  const torch::Tensor logits = torch::cat({positive, negative}, 1) / tau;
  return F::cross_entropy(logits, torch::zeros({q.size(0)}, torch::kLong));
}

torch::Tensor batchInfoNce(const torch::Tensor& q, const torch::Tensor& k, double tau) {
  const torch::Tensor logits = torch::mm(unit(q), unit(k.detach()).t()) / tau;
  return F::cross_entropy(logits, torch::arange(q.size(0), torch::kLong));
}

torch::Tensor sphericalKMeans(const torch::Tensor& x, int k, int iterations) {
  torch::NoGradGuard no_grad;
  if (k < 1 || x.size(0) < k) fail("k-means: {} points cannot make {} clusters", x.size(0), k);
  const torch::Tensor xn = unit(x);
  torch::Tensor c = xn.index_select(0, torch::randperm(x.size(0), torch::kLong).slice(0, 0, k)).clone();
  for (int it = 0; it < iterations; ++it) {
    const torch::Tensor a = torch::mm(xn, c.t()).argmax(1);
    torch::Tensor sums = torch::zeros_like(c).index_add_(0, a, xn);
    const torch::Tensor counts = torch::zeros({k}, c.options()).index_add_(0, a, torch::ones({xn.size(0)}, c.options()));
    c = torch::where((counts > 0).unsqueeze(1), unit(sums), c);
  }
  return c;
}

ContrastiveNetImpl::ContrastiveNetImpl(const ContrastiveConfig& c) : config(c) {
  encoder = register_module("encoder", learn::ResNet18(c.encoder));
  momentum_encoder = register_module("momentum_encoder", learn::ResNet18(c.encoder));
  const int out = encoder->outputSize();
  projector = register_module("projector", projectorOf(out, c.hidden, c.dimension));
  momentum_projector = register_module("momentum_projector", projectorOf(out, c.hidden, c.dimension));
  if (c.predictor)
    predictor = register_module("predictor", nn::Sequential(nn::Linear(c.dimension, c.hidden), nn::BatchNorm1d(c.hidden),
                                                            nn::ReLU(), nn::Linear(c.hidden, c.dimension)));
  for (auto& p : momentum_encoder->parameters()) p.set_requires_grad(false);
  for (auto& p : momentum_projector->parameters()) p.set_requires_grad(false);
  copyToMomentum();
}

torch::Tensor ContrastiveNetImpl::project(const torch::Tensor& x) { return projector->forward(encoder->forward(x)); }

torch::Tensor ContrastiveNetImpl::momentumProject(const torch::Tensor& x) {
  torch::NoGradGuard no_grad;
  return momentum_projector->forward(momentum_encoder->forward(x));
}

void ContrastiveNetImpl::momentumUpdate(double m) {
  torch::NoGradGuard no_grad;
  auto blend = [m](const std::vector<torch::Tensor>& to, const std::vector<torch::Tensor>& from) {
    for (size_t i = 0; i < to.size(); ++i) {
      if (to[i].is_floating_point())
        to[i].mul_(m).add_(from[i], 1.0 - m);
      else
        to[i].copy_(from[i]);  // BN's batch counters
    }
  };
  blend(momentum_encoder->parameters(), encoder->parameters());
  blend(momentum_encoder->buffers(), encoder->buffers());
  blend(momentum_projector->parameters(), projector->parameters());
  blend(momentum_projector->buffers(), projector->buffers());
}

SmogStateImpl::SmogStateImpl(int k, int dimension, int bank_size) {
  if (k < 1 || dimension < 1 || bank_size < k)
    fail("SMoG: {} groups need a memory bank of at least as many features, got {}", k, bank_size);
  groups = register_buffer("groups", unit(torch::randn({k, dimension})));
  bank = register_buffer("bank", torch::zeros({bank_size, dimension}));
  filled = register_buffer("filled", torch::zeros({}, torch::kLong));
  cursor = register_buffer("cursor", torch::zeros({}, torch::kLong));
  iteration = register_buffer("iteration", torch::zeros({}, torch::kLong));
}

void SmogStateImpl::remember(const torch::Tensor& z) {
  writeRing(bank, cursor, z);
  filled.fill_(std::min<int64_t>(bank.size(0), filled.item<int64_t>() + z.size(0)));
}

torch::Tensor SmogStateImpl::bankRows() const { return bank.slice(0, 0, filled.item<int64_t>()); }

MocoQueueImpl::MocoQueueImpl(int size, int dimension) {
  if (size < 1) fail("MoCo: the queue needs at least one entry, got {}", size);
  queue = register_buffer("queue", unit(torch::randn({size, dimension})));
  cursor = register_buffer("cursor", torch::zeros({}, torch::kLong));
  iteration = register_buffer("iteration", torch::zeros({}, torch::kLong));
}

void MocoQueueImpl::push(const torch::Tensor& k) { writeRing(queue, cursor, k); }

}  // namespace navbench::learn
