#pragma once
// PPO's arithmetic (Schulman et al. 2017; Habitat's PPO): generalised
// advantage estimation and the clipped surrogate, value and entropy terms.
// Pure functions of tensors, so tests can check them by hand.
#include <torch/torch.h>

namespace navbench::ddppo {

/// GAE(gamma, lambda) over a rollout of T steps of N envs: rewards and
/// not_done (1 - the episode ended at that step) are T x N, values T+1 x N
/// (the last row bootstraps). delta_t = r_t + gamma v_{t+1} nd_t - v_t,
/// A_t = delta_t + gamma lambda nd_t A_{t+1}. Returns the advantages, T x N.
torch::Tensor generalizedAdvantages(const torch::Tensor& rewards, const torch::Tensor& values,
                                    const torch::Tensor& not_done, double gamma, double lambda);

struct PpoTerms {
  torch::Tensor total;    ///< policy + value_coef * value - entropy_coef * entropy
  torch::Tensor policy;   ///< -mean(min(ratio A, clip(ratio) A))
  torch::Tensor value;    ///< 0.5 mean(max((v - R)^2, (v_clipped - R)^2))
  torch::Tensor entropy;  ///< mean entropy of the action distribution
  double clip_fraction = 0.0;  ///< share of samples whose ratio was clipped
  double approx_kl = 0.0;      ///< mean(old_logp - logp)
};

struct PpoCoefficients {
  double clip = 0.2, value_coef = 0.5, entropy_coef = 0.01;
};

/// The loss of one minibatch (all tensors of one shape but logits', which
/// add an action dimension): logits of the current policy, the actions taken
/// (int64), their log-probabilities and values when collected, the
/// advantages and returns. The value is clipped around the old value by
/// `clip`, as Habitat's use_clipped_value_loss.
PpoTerms ppoLoss(const torch::Tensor& logits, const torch::Tensor& actions, const torch::Tensor& old_log_probs,
                 const torch::Tensor& values, const torch::Tensor& old_values, const torch::Tensor& advantages,
                 const torch::Tensor& returns, const PpoCoefficients& c);

}  // namespace navbench::ddppo
