#pragma once
// The training loop every learned navbench model uses: seeded shuffling of a
// dataset (a BatchSource, core/ImageBatch.h: e.g. a demonstration set's
// frames, rendered ahead by its prefetcher), a
// checkpoint after every epoch (model, optimizer, RNG states, epoch, loss
// history) and --resume from the newest one, and a progress line (epoch,
// iteration/total, loss, it/s, ETA).
//
// Layout of a model directory while it trains:
//   checkpoints/epoch_NNNN/{checkpoint.pt, state.json}   the newest two kept;
//                                                     written under .tmp, renamed
// A run killed at any point resumes from the last complete checkpoint; the
// epoch it was in is redone, and the result is the same as an uninterrupted
// run (shuffles and torch's RNG come from the checkpointed state). Callers
// seed torch (torch::manual_seed) before they build the model.
#include "core/ImageBatch.h"

#include <nlohmann/json.hpp>
#include <torch/nn/module.h>
#include <torch/optim/optimizer.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace navbench::learn {

struct TrainerConfig {
  std::string out;             ///< model directory (created)
  int epochs = 1;              ///< total epochs of the run, including resumed ones
  int batch_size = 32;
  int width = 128, height = 96;  ///< frame size rendered for the model
  int render_workers = 1;      ///< threads the source makes batches on
  /// false: no frames are rendered; each step gets a batch holding only its
  /// sample indices (models that learn from precomputed features).
  bool render = true;
  uint64_t seed = 0;           ///< seeds the shuffles
  bool resume = false;         ///< continue from the newest checkpoint
  std::string label = "train"; ///< prefixes progress lines
  /// What must match on resume (the model's settings); a differing key is
  /// an error naming it.
  nlohmann::json settings = nlohmann::json::object();
  /// One epoch's batches (decision indices), drawn from the trainer's
  /// shuffle generator; empty: every decision once, shuffled, cut into
  /// batch_size. Pair-based losses (SMoG, MoCo) plan their own batches.
  std::function<std::vector<std::vector<size_t>>(std::mt19937_64&)> plan;
};

struct EpochRecord {
  int epoch = 0;          ///< 1-based
  double loss = 0.0;      ///< mean batch loss
  double seconds = 0.0;
  double val_loss = std::numeric_limits<double>::quiet_NaN();  ///< held-out loss; NaN without validation
};

class Trainer {
 public:
  /// One optimisation step on a batch: forward, loss, backward, optimizer
  /// step; returns the batch loss.
  using Step = std::function<double(const ImageBatch&)>;

  Trainer(TrainerConfig config, torch::nn::Module& model, torch::optim::Optimizer& optimizer);

  /// Epochs already done: 0 for a fresh run; with resume, the newest
  /// checkpoint's (model, optimizer and RNG restored). Throws navbench::Error
  /// when the directory holds a run but resume is off, when the checkpoint
  /// is unreadable, or when its settings differ from config.settings.
  int restore();

  /// Held-out loss after an epoch (no gradient, must not draw from torch's RNG).
  using Validate = std::function<double()>;

  /// Trains the epochs left after restore(); `validate`, when given, runs
  /// after each epoch; after_epoch(record) runs once a checkpoint is written
  /// (tests interrupt there).
  const std::vector<EpochRecord>& fit(const BatchSource& data, const Step& step,
                                      const Validate& validate = {},
                                      const std::function<void(const EpochRecord&)>& after_epoch = {});

  const std::vector<EpochRecord>& history() const { return history_; }
  /// The epoch restore() resumed after (0: a fresh run), for manifests.
  int resumedFromEpoch() const { return resumed_from_; }
  /// Seconds of training over every session of the run (resumed ones included).
  double wallSeconds() const { return wall_seconds_; }

 private:
  void checkpoint(int epoch);
  std::vector<std::vector<size_t>> epochBatches(size_t samples);

  TrainerConfig config_;
  torch::nn::Module& model_;
  torch::optim::Optimizer& optimizer_;
  std::mt19937_64 shuffle_;
  std::vector<EpochRecord> history_;
  double wall_seconds_ = 0.0;
  bool restored_ = false;
  int resumed_from_ = 0;
};

/// The newest complete checkpoint directory of a model directory ("" if none).
std::string latestCheckpoint(const std::string& model_dir);

/// A TrainerConfig::plan: every one of `units` (sample indices) once an
/// epoch, shuffled, cut into batches of `batch`.
std::function<std::vector<std::vector<size_t>>(std::mt19937_64&)> shuffledPlan(std::vector<size_t> units,
                                                                                 size_t batch);

}  // namespace navbench::learn
