#include "agents/ddppo/train/Ppo.h"

namespace navbench::ddppo {

torch::Tensor generalizedAdvantages(const torch::Tensor& rewards, const torch::Tensor& values,
                                    const torch::Tensor& not_done, double gamma, double lambda) {
  const int64_t t_len = rewards.size(0);
  torch::Tensor adv = torch::zeros_like(rewards);
  torch::Tensor next = torch::zeros_like(rewards[0]);
  for (int64_t t = t_len - 1; t >= 0; --t) {
    const torch::Tensor delta = rewards[t] + gamma * values[t + 1] * not_done[t] - values[t];
    next = delta + gamma * lambda * not_done[t] * next;
    adv[t] = next;
  }
  return adv;
}

PpoTerms ppoLoss(const torch::Tensor& logits, const torch::Tensor& actions, const torch::Tensor& old_log_probs,
                 const torch::Tensor& values, const torch::Tensor& old_values, const torch::Tensor& advantages,
                 const torch::Tensor& returns, const PpoCoefficients& c) {
  const torch::Tensor log_p = torch::log_softmax(logits, -1);
  const torch::Tensor taken = log_p.gather(-1, actions.unsqueeze(-1)).squeeze(-1);
  const torch::Tensor ratio = torch::exp(taken - old_log_probs);
  const torch::Tensor surrogate = torch::min(ratio * advantages, torch::clamp(ratio, 1.0 - c.clip, 1.0 + c.clip) * advantages);
  PpoTerms t;
  t.policy = -surrogate.mean();
  const torch::Tensor clipped = old_values + torch::clamp(values - old_values, -c.clip, c.clip);
  t.value = 0.5 * torch::max((values - returns).pow(2), (clipped - returns).pow(2)).mean();
  t.entropy = -(log_p.exp() * log_p).sum(-1).mean();
  t.total = t.policy + c.value_coef * t.value - c.entropy_coef * t.entropy;
  {
    torch::NoGradGuard no_grad;
    t.clip_fraction = ((ratio - 1.0).abs() > c.clip).to(torch::kFloat64).mean().item<double>();
    t.approx_kl = (old_log_probs - taken).mean().item<double>();
  }
  return t;
}

}  // namespace navbench::ddppo
