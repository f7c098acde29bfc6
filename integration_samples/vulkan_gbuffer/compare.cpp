// compare.cpp - pdfsim_vgb_compare: error of rendered EXRs against a reference EXR and the
// demo's side-by-side PNG. Used by scripts/demo.sh and tests/sample_vulkan.
//
//   pdfsim_vgb_compare --reference REF.exr [--inset X Y W H] [--png OUT.png] A.exr [B.exr ...]
//
// Prints one line per image: SMAPE over all pixels, SMAPE inside the inset (the contact-shadow
// region), SMAPE over the shadow pixels (reference luminance below half the mean over lit
// pixels), and the mean signed luminance error there (negative: too dark).
// SMAPE = mean over pixels and RGB channels of |a - r| / ((|a| + |r|) / 2), a term counting 0
// where both are 0 (so it lies in [0, 2]).
// The PNG: row 1 the images and the reference, row 2 the inset of each enlarged, row 3 the
// absolute error |a - r| (luminance, x4, Reinhard) of each image.
#include "outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

using vgb::ImageRGBA;

namespace {

double lum(const float* p) { return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]; }  // Rec. 709, as pdfsim_luminance

struct Stats {
    double smape_all = 0, smape_inset = 0, smape_shadow = 0, bias_shadow = 0;
};

double smape_px(const float* a, const float* r) {
    double s = 0;
    for (int c = 0; c < 3; ++c) {
        double d = std::fabs(a[c]) + std::fabs(r[c]);
        s += d > 0 ? 2.0 * std::fabs(a[c] - r[c]) / d : 0.0;
    }
    return s / 3.0;
}

[[noreturn]] void usage(const char* why) {
    std::fprintf(stderr, "pdfsim_vgb_compare: %s\nusage: pdfsim_vgb_compare --reference REF.exr [--inset X Y W H] [--png OUT.png] A.exr [B.exr ...]\n", why);
    std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
    std::string ref_path, png;
    int ix = -1, iy = -1, iw = 0, ih = 0;
    std::vector<std::string> inputs;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "--reference" && i + 1 < argc) ref_path = argv[++i];
        else if (a == "--png" && i + 1 < argc) png = argv[++i];
        else if (a == "--inset" && i + 4 < argc) {
            ix = std::atoi(argv[++i]);
            iy = std::atoi(argv[++i]);
            iw = std::atoi(argv[++i]);
            ih = std::atoi(argv[++i]);
        } else if (!a.empty() && a[0] == '-') usage(("unknown option " + a).c_str());
        else inputs.push_back(a);
    }
    if (ref_path.empty() || inputs.empty()) usage("need --reference and at least one image");
    try {
        ImageRGBA ref = vgb::read_exr(ref_path);
        const uint32_t w = ref.width, h = ref.height;
        const size_t n = size_t(w) * h;
        if (ix < 0) ix = 0, iy = 0, iw = int(w), ih = int(h);
        ix = std::clamp(ix, 0, int(w) - 1);
        iy = std::clamp(iy, 0, int(h) - 1);
        iw = std::clamp(iw, 1, int(w) - ix);
        ih = std::clamp(ih, 1, int(h) - iy);
        double lit_mean = 0;
        size_t lit = 0;
        for (size_t i = 0; i < n; ++i)
            if (lum(&ref.rgba[i * 4]) > 0) lit_mean += lum(&ref.rgba[i * 4]), ++lit;
        lit_mean = lit ? lit_mean / double(lit) : 0.0;
        std::vector<ImageRGBA> images;
        std::printf("%-40s %10s %10s %10s %12s\n", "image", "SMAPE", "inset", "shadow", "shadow bias");
        for (const std::string& path : inputs) {
            ImageRGBA im = vgb::read_exr(path);
            if (im.width != w || im.height != h) throw std::runtime_error(path + ": size differs from the reference");
            Stats s;
            size_t n_in = 0, n_sh = 0;
            double sh_ref = 0;
            for (uint32_t y = 0; y < h; ++y)
                for (uint32_t x = 0; x < w; ++x) {
                    size_t i = size_t(y) * w + x;
                    double e = smape_px(&im.rgba[i * 4], &ref.rgba[i * 4]);
                    s.smape_all += e;
                    if (int(x) >= ix && int(x) < ix + iw && int(y) >= iy && int(y) < iy + ih) s.smape_inset += e, ++n_in;
                    double lr = lum(&ref.rgba[i * 4]);
                    if (lr > 0 && lr < 0.5 * lit_mean) {
                        s.smape_shadow += e;
                        s.bias_shadow += lum(&im.rgba[i * 4]) - lr;
                        sh_ref += lr;
                        ++n_sh;
                    }
                }
            s.smape_all /= double(n);
            s.smape_inset /= double(std::max<size_t>(n_in, 1));
            s.smape_shadow /= double(std::max<size_t>(n_sh, 1));
            s.bias_shadow = sh_ref > 0 ? s.bias_shadow / sh_ref : 0.0;  // relative to the reference there
            std::printf("%-40s %10.4f %10.4f %10.4f %+11.1f%%\n", path.c_str(), s.smape_all, s.smape_inset, s.smape_shadow,
                        100.0 * s.bias_shadow);
            images.push_back(std::move(im));
        }
        if (!png.empty()) {
            images.push_back(ref);
            const uint32_t cols = uint32_t(images.size());
            const uint32_t zoom = std::max(1u, std::min(w / uint32_t(iw), h / uint32_t(ih)));
            const uint32_t zw = uint32_t(iw) * zoom, zh = uint32_t(ih) * zoom;
            ImageRGBA out;
            out.width = cols * w;
            out.height = h + zh + h;
            out.rgba.assign(size_t(out.width) * out.height * 4, 0.0f);
            auto put = [&](uint32_t x, uint32_t y, const float* p, float scale) {
                float* d = &out.rgba[(size_t(y) * out.width + x) * 4];
                for (int c = 0; c < 3; ++c) d[c] = p[c] * scale;
                d[3] = 1.0f;
            };
            for (uint32_t k = 0; k < cols; ++k) {
                const ImageRGBA& im = images[k];
                for (uint32_t y = 0; y < h; ++y)
                    for (uint32_t x = 0; x < w; ++x) {
                        const float* p = &im.rgba[(size_t(y) * w + x) * 4];
                        bool frame = (int(x) == ix || int(x) == ix + iw - 1) && int(y) >= iy && int(y) < iy + ih;
                        frame = frame || ((int(y) == iy || int(y) == iy + ih - 1) && int(x) >= ix && int(x) < ix + iw);
                        const float yellow[3] = {1.0f, 1.0f, 0.0f};
                        put(k * w + x, y, frame ? yellow : p, 1.0f);
                    }
                for (uint32_t y = 0; y < zh && y < h; ++y)
                    for (uint32_t x = 0; x < zw && x < w; ++x)
                        put(k * w + x, h + y, &im.rgba[(size_t(iy + int(y / zoom)) * w + size_t(ix) + x / zoom) * 4], 1.0f);
                if (k + 1 < cols)
                    for (uint32_t y = 0; y < h; ++y)
                        for (uint32_t x = 0; x < w; ++x) {
                            size_t i = size_t(y) * w + x;
                            float e = float(std::fabs(lum(&im.rgba[i * 4]) - lum(&ref.rgba[i * 4])));
                            const float g[3] = {e, e * 0.4f, 0.0f};
                            put(k * w + x, h + zh + y, g, 4.0f);
                        }
            }
            vgb::write_png(png, out, 1.0f);
            std::printf("side-by-side: %s (columns: the images in order, then the reference; rows: image, inset x%u, |error| x4)\n",
                        png.c_str(), zoom);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pdfsim_vgb_compare: %s\n", e.what());
        return 1;
    }
    return 0;
}
