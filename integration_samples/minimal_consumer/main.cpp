// Minimal consumer of the installed pdfsim package.
#include <pdfsim/frame_context.hpp>
#include <pdfsim/pdfsim.hpp>

#include <cstdio>

int main() {
    const pdfsim::PdfsimVmf a = pdfsim::pdfsim_vmf_make(glm::vec3(0, 0, 1), 10.0f);
    const pdfsim::PdfsimVmf b = pdfsim::pdfsim_vmf_make(glm::vec3(0, 0, 1), 10.0f);
    const double s = static_cast<double>(pdfsim::pdfsim_vmf_similarity(a, b));
    std::printf("pdfsim_vmf_similarity = %.9g\n", s);
    // Identical lobes: the value may round to just above 1.
    const bool ok = s >= 0.0 && s <= 1.0 + 1e-5;
    if (!ok) {
        std::printf("error: similarity outside [0, 1]\n");
    }
    // The host helpers are installed too: a 1080p frame context with the default parameters.
    const pdfsim::FrameContext ctx(1920, 1080);
    const std::string invalid = ctx.validate();
    std::printf("pdfsim::FrameContext at 1920x1080: %zu bytes of GPU state\n", ctx.total_bytes());
    if (!invalid.empty()) {
        std::printf("error: %s\n", invalid.c_str());
    }
    return ok && invalid.empty() ? 0 : 1;
}
