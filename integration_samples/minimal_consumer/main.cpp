// Minimal consumer of the installed pdfsim package.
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
    return ok ? 0 : 1;
}
