// pdfsim/stages.hpp - the resampling stages for C++ (CPU tests, reference renderers).
//
// The stages call the engine bridge (shaders_include/pdfsim/bridge.h). In C++ the bridge is
// usually defined inside a namespace of your own, and this header is included there too, so
// two programs' bridges never collide:
//
//   #include <pdfsim/pdfsim.hpp>
//   namespace my_scene {
//   using namespace pdfsim;
//   struct PdfsimBridgeSurface { glm::vec3 position, normal; /* ... */ };
//   #define PDFSIM_BRIDGE_SURFACE_DEFINED 1
//   #include <pdfsim/stages.hpp>
//   // define every pdfsim_bridge_* function here (see bridge.h for the contracts)
//   }
//
// One bridge per translation unit (the stage headers have include guards).
#include <pdfsim/pdfsim.hpp>
#include <pdfsim/stages.h>
