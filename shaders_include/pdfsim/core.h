// pdfsim/core.h - every portable pdfsim file that does not need the engine bridge, in
// dependency order (a reader follows a pixel's data downwards: stage -> heuristics -> vmf ->
// math, never back up). Included by the three entry points.
#ifndef PDFSIM_CORE_H
#define PDFSIM_CORE_H
#include "platform.h"
#include "math.h"
#include "packing.h"
#include "rng.h"
#include "params.h"
#include "reservoir.h"
#include "vmf.h"
#include "direction_estimator.h"
#include "heuristics.h"
#endif  // PDFSIM_CORE_H
