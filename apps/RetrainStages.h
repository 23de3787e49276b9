#pragma once
// `reproduce --retrain`'s stages: the whole paper from scratch. Train homes
// and every demonstration set, every learned agent trained on them, the test
// homes and episodes, then Table 1 (with NRNS under noise) and Table 2 on the
// models just trained, and the HTML report. Layout of DIR:
//   train/   homes, demonstrations, RL episodes, the HLM, Table 2's model,
//            NRNS's noise model (what the tables do not read by name)
//   models/  one directory per learned agent, named as models/ names them,
//            so `reproduce --models DIR/models` runs every row on them
//   data/    test homes and the preset's episodes (reproduce's --data)
//   table1/ table1-noise/ table2/ report/   the evaluations
#include "apps/StagePipeline.h"
#include "core/Protocol.h"

#include <string>
#include <vector>

namespace navbench::app {

struct RetrainOptions {
  std::string out;
  std::string preset = "quick";            ///< the test episodes' (quick, medium, paper)
  std::string train_preset;                ///< every trainer's; "" = quick for --preset quick, else cpu
  std::string table2_preset;               ///< Table 2's episodes; "" = medium for --preset paper, else --preset
  std::vector<std::string> table1_agents;  ///< Table 1's rows (configs/table1.yaml)
  int threads = 2;
  int batch = 4;
  int limit = 0;              ///< test episodes per split (0 = all)
  int max_steps = kMaxEpisodeSteps;  ///< actions before a test episode ends (fewer: a smoke test's knob)
  int train_homes = 0;        ///< 0 = the train preset's (quick 5, else 50)
  long long ddppo_steps = 0;  ///< 0 = the train preset's
  int train_epochs = 0;       ///< BC's and NRNS's epochs (0 = the train preset's): a smoke test's knob
};

/// The resolved train preset of `o`.
std::string retrainPreset(const RetrainOptions& o);

/// The resolved preset of Table 2's episodes.
std::string retrainTable2Preset(const RetrainOptions& o);

/// Every stage in order. Throws navbench::Error for an unknown preset.
std::vector<Stage> retrainStages(const RetrainOptions& o);

}  // namespace navbench::app
