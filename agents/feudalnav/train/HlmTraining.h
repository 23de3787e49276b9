#pragma once
// `navbench train hlm`'s stages after the keypoint clusters (the model
// directory's layout is in HlmModel.h; its loaders are learn/LatentEncoder.h's
// and HlmModel.h's):
//  1. SMoG on pairs of frames of one cluster (Contrastive.h), a checkpoint
//     per epoch (learn/Trainer.h); with request.baselines, MoCo the same way;
//  2. the SMoG feature of every decision (features.f32);
//  3. landmark Isomap of the training homes' features (isomap.f32);
//  4. the imitator MLP, features -> isomap coordinates, every tenth training
//     trajectory held out for R^2; a checkpoint per epoch.
// A stage whose output exists is not redone with resume. Torch-free header;
// the definitions are in the plugin.
#include "agents/feudalnav/HlmModel.h"
#include "demos/FrameLoader.h"

#include <cstddef>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace navbench::feudalnav {

/// Trains the HLM on `data` (request.cluster_of per decision) into request.out.
/// Throws navbench::Error for a bad request, a directory holding another run
/// (without resume) or a non-finite loss.
HlmTrainResult trainHlm(const demos::DemoFrames& data, const HlmTrainRequest& request);

/// The SMoG feature of every decision of `data` (N x 128, set order): read
/// from HLM_DIR/features.f32 when it holds one per decision, else encoded
/// with HLM_DIR's encoder and written there (a shipped HLM carries no
/// features: they belong to a demonstration set).
std::vector<float> hlmFeatures(const demos::DemoFrames& data, const std::string& hlm_dir, int threads, int workers);

/// HlmPreset::temporal_window's positives: per decision its trajectory
/// (consecutive decisions of a trajectory share it), cut into windows of
/// `window` consecutive decisions (a trajectory's last may be shorter), each
/// window's training decisions (`train`) one positive group; groups of fewer
/// than two are dropped. Throws navbench::Error for window < 2.
std::vector<std::vector<size_t>> temporalRuns(const std::vector<size_t>& trajectory_of, const std::vector<char>& train,
                                              int window);

/// One epoch of positive-pair batches: every member of every cluster (each
/// with >= 2 members) is an anchor once, in shuffled order, beside a random
/// other member of its cluster; a batch holds `pairs` pairs of distinct
/// clusters where the clusters left allow it: anchors first, then their
/// partners (2 x pairs decision ids). A last batch of fewer than 2 pairs is dropped.
std::vector<std::vector<size_t>> planPairBatches(const std::vector<std::vector<size_t>>& clusters, size_t pairs,
                                                 std::mt19937_64& rng);

}  // namespace navbench::feudalnav
