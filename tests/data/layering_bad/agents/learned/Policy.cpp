// A learned agent in agents/<name>/: may see learn, not eval.
#include "agents/Agent.h"
#include "learn/Model.h"
  #  include "eval/Evaluator.h"
