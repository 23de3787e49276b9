// Another learned agent: it may not include agents/learned/'s headers
// (what two agents share lives in perception/, learn/ or the agents/ API),
// but it may include its own and perception's.
#include "agents/other/Own.h"
#include "perception/Match.h"
#include "agents/learned/Policy.h"
