// An agent's runtime may not include its own training code.
#include "agents/learned/Policy.h"
#include "agents/learned/train/Stages.h"
