// run.hpp - one run of the sample: load the scene, render the frames (or the reference), write
// the images and the JSON record. Returns the exit status; throws UsageError for a bad scene
// file (exit 2) and std::exception for runtime failures (exit 1).
#pragma once

#include "cli.hpp"

namespace vgb {
int run(const Options& options);
}
