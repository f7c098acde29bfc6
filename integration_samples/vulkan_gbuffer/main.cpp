// main.cpp - pdfsim_vulkan_gbuffer: a complete ReSTIR DI frame on the pdfsim stages, headless.
// Reads top to bottom: command line (cli.cpp), then run() (run.cpp: scene, Vulkan, frame loop,
// outputs). Exit status: 0 success, 2 bad command line or scene file, 1 runtime failure.
#include "cli.hpp"
#include "run.hpp"

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
    vgb::Options options;
    try {
        options = vgb::parse_command_line(argc, argv);
    } catch (const vgb::UsageError& e) {
        std::fprintf(stderr, "pdfsim_vulkan_gbuffer: %s\n", e.what());
        return 2;
    }
    if (options.help) {
        std::fputs(vgb::usage_text(), stdout);
        return 0;
    }
    try {
        return vgb::run(options);
    } catch (const vgb::UsageError& e) {
        std::fprintf(stderr, "pdfsim_vulkan_gbuffer: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pdfsim_vulkan_gbuffer: error: %s\n", e.what());
        return 1;
    }
}
