#pragma once
// Row labels of agents gathered from several run directories: an agent that
// two rows share, and that `same(i, k)` cannot tell apart otherwise, is
// labelled with its run directory's name ("feudalnav (run_b)").
#include "core/PortablePath.h"

#include <cstddef>
#include <string>
#include <vector>

namespace navbench::app {

template <class Same>
std::vector<std::string> runLabels(const std::vector<std::string>& agents, const std::vector<std::string>& dirs,
                                   Same same) {
  std::vector<std::string> labels(agents.size());
  for (std::size_t i = 0; i < agents.size(); ++i) {
    labels[i] = agents[i];
    for (std::size_t k = 0; k < agents.size(); ++k) {
      if (k != i && agents[k] == agents[i] && same(i, k)) {
        labels[i] += " (" + pathName(dirs[i]) + ")";
        break;
      }
    }
  }
  return labels;
}

}  // namespace navbench::app
