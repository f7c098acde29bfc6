// The one Catch2 main() shared by the pdfsim test executables (pdfsim_catch_main).
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
