// Training code may read demonstrations and include its own agent.
#include "agents/learned/Policy.h"
#include "demos/Frames.h"
