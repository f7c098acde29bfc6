// outputs.hpp - images and the run record: OpenEXR (linear float RGBA), PNG through libpng
// (tone-mapped, sRGB), and image statistics used by the record and the tests.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vgb {

// Linear RGBA, row-major, top row first, 4 floats per pixel.
struct ImageRGBA {
    uint32_t width = 0, height = 0;
    std::vector<float> rgba;
};

// 32-bit float RGBA EXR (OpenEXR, ZIP compression). Throws std::runtime_error naming the file.
void write_exr(const std::string& path, const ImageRGBA& image);
// Reads back what write_exr writes (R, G, B, A as float). Throws std::runtime_error.
ImageRGBA read_exr(const std::string& path);

// 8-bit sRGB PNG of exposure * rgb through the Reinhard curve x / (1 + x), so a debug view with
// values above 1 keeps its shape; NaN and Inf are written as magenta (they should never occur).
// Throws std::runtime_error naming the file.
void write_png(const std::string& path, const ImageRGBA& image, float exposure = 1.0f);

// 8-bit PNG of rgb taken as display values in [0, 1] (clamped; no tone curve, no sRGB encoding):
// for colour maps such as signed_error.png. NaN and Inf are magenta.
void write_png_display(const std::string& path, const ImageRGBA& image);

// The same floats as write_exr, raw: little-endian float32 RGBA, rows top first, no header (the
// size is in record.json). For scripts that need linear values and have no EXR library
// (scripts/sweep_charts.py reads it with numpy.fromfile). Throws std::runtime_error naming the file.
void write_raw_f32(const std::string& path, const ImageRGBA& image);

// Count of NaN or Inf floats in the image (every channel).
size_t count_non_finite(const ImageRGBA& image);

}  // namespace vgb
