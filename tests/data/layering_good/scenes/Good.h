#pragma once
#include "sim/Scene.h"
