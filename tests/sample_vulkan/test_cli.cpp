// test_cli.cpp - bad input: every bad command line and scene file exits 2 with a message that
// names the option or the field (before any Vulkan work, so these run without a GPU).
#include "sample_vulkan_support.hpp"

#include <catch2/catch.hpp>

using namespace vgb_test;

TEST_CASE("sample_vulkan: bad command lines and scene files exit 2 naming the problem", "[sample_vulkan]") {
    const std::string out = fresh_dir("bad_input");
    struct Case {
        std::string args, needle;
    };
    const Case cases[] = {
        {"--bogus", "--bogus"},
        {"--method fastest", "--method"},
        {"--normalization none", "--normalization"},
        {"--width -5", "--width"},
        {"--height 0", "--height"},
        {"--rpp 7", "--rpp"},
        {"--rpp 1.3", "--rpp"},
        {"--frames 0", "--frames"},
        {"--seed x", "--seed"},
        {"--candidates 65", "--candidates"},
        {"--shader-lang metal", "--shader-lang"},
        {"--shadow-rays rtx", "--shadow-rays"},
        {"--spatial-lobes older", "--spatial-lobes"},
        {"--shadow-rays ray-query --shader-lang hlsl", "--shadow-rays"},  // glslang's HLSL has no RayQuery
        {"--width 64 --height", "--height"},
        {"--scene '" + test_scene("malformed") + "'", "not valid JSON"},
        {"--scene '" + test_scene("out_of_range") + "'", "objects[0].radius"},
        {"--scene no_such_scene", "no_such_scene"},
        // the variant knobs (issue 7): each bad value names its option
        {"--hybrid-count frames", "--hybrid-count"},
        {"--n0 0", "--n0"},
        {"--n0 -3", "--n0"},
        {"--n0 nan", "--n0"},
        {"--moving-light-lambda -1", "--moving-light-lambda"},
        {"--estimator-cap 0.5", "--estimator-cap"},
        {"--estimator-cap 31", "--estimator-cap"},
        {"--history-cap 0", "--history-cap"},
        {"--dark-history-test on", "--dark-history-test"},
        {"--dark-history-test 2", "--dark-history-test"},
        {"--history-rise-ratio 0.5", "--history-rise-ratio"},
        {"--history-rise-ratio -1", "--history-rise-ratio"},
        {"--history-rise-ratio nan", "--history-rise-ratio"},
        {"--history-rise-ratio 2e6", "--history-rise-ratio"},
        {"--alpha x", "--alpha"},
        {"--alpha -1", "--alpha"},
        {"--beta -0.5", "--beta"},
        {"--beta inf", "--beta"},
        {"--acceptance maybe", "--acceptance"},
        {"--estimator-sample both", "--estimator-sample"},
        // the error trace
        {"--trace-reference 0", "--trace-reference"},
        {"--trace-reference 12x", "--trace-reference"},
        {"--trace-reference", "--trace-reference"},
        {"--trace-reference 64 --reference", "--trace-reference"},
        {"--reference-cache /tmp", "--reference-cache"},
        {"--trace-reference 64 --reference-cache ''", "--reference-cache"},
        // presampled light tiles
        {"--light-tiles -1", "--light-tiles"},
        {"--light-tiles 4097", "--light-tiles"},
        {"--light-tile-size 4", "--light-tile-size"},
        {"--light-tile-size 65537", "--light-tile-size"},
        {"--light-tiles 4096 --light-tile-size 2048", "--light-tiles x --light-tile-size"},
        // the paired spatial-pass timing
        {"--paired-spatial-timing 0", "--paired-spatial-timing"},
        {"--paired-spatial-timing 1001", "--paired-spatial-timing"},
        {"--paired-spatial-timing x", "--paired-spatial-timing"},
        {"--paired-spatial-timing 4 --reference", "--paired-spatial-timing"},
        // the interleaved neighbour-scaling timing
        {"--neighbor-scaling-timing 0", "--neighbor-scaling-timing"},
        {"--neighbor-scaling-timing 1001", "--neighbor-scaling-timing"},
        {"--neighbor-scaling-timing -3", "--neighbor-scaling-timing"},
        {"--neighbor-scaling-timing 2 --reference", "--neighbor-scaling-timing"},
    };
    for (const Case& c : cases) {
        INFO("args: " << c.args);
        RunResult r = run_sample("--out '" + out + "' " + c.args);
        INFO("output: " << r.output);
        CHECK(r.status == 2);
        CHECK(r.output.find(c.needle) != std::string::npos);
    }
    RunResult help = run_sample("--help");
    CHECK(help.status == 0);
    CHECK(help.output.find("--rpp") != std::string::npos);
    for (const char* opt : {"--hybrid-count", "--n0", "--moving-light-lambda", "--estimator-cap", "--history-cap", "--history-rise-ratio", "--dark-history-test", "--alpha", "--beta",
                            "--acceptance", "--estimator-sample", "--trace-reference", "--reference-cache",
                            "--paired-spatial-timing", "--neighbor-scaling-timing"}) {
        INFO("--help lists " << opt);
        CHECK(help.output.find(opt) != std::string::npos);
    }
}
