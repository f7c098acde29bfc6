// outputs.cpp - see outputs.hpp.
#include "outputs.hpp"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>

namespace vgb {

void write_raw_f32(const std::string& path, const ImageRGBA& im) {
    static_assert(sizeof(float) == 4, "float32");
    const uint16_t probe = 1;
    if (*reinterpret_cast<const uint8_t*>(&probe) != 1) throw std::runtime_error(path + ": raw float32 output assumes a little-endian host");
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(im.rgba.data()), std::streamsize(im.rgba.size() * sizeof(float)));
    if (!f) throw std::runtime_error("cannot write " + path);
}

void write_exr(const std::string& path, const ImageRGBA& im) {
    try {
        Imf::Header header(static_cast<int>(im.width), static_cast<int>(im.height));
        header.compression() = Imf::ZIP_COMPRESSION;
        const char* names[4] = {"R", "G", "B", "A"};
        Imf::FrameBuffer fb;
        for (int c = 0; c < 4; ++c) {
            header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
            fb.insert(names[c], Imf::Slice(Imf::FLOAT, (char*)(im.rgba.data() + c), sizeof(float) * 4, sizeof(float) * 4 * im.width));
        }
        Imf::OutputFile file(path.c_str(), header);
        file.setFrameBuffer(fb);
        file.writePixels(static_cast<int>(im.height));
    } catch (const std::exception& e) {
        throw std::runtime_error("cannot write " + path + ": " + e.what());
    }
}

ImageRGBA read_exr(const std::string& path) {
    try {
        Imf::InputFile file(path.c_str());
        Imath::Box2i dw = file.header().dataWindow();
        ImageRGBA im;
        im.width = static_cast<uint32_t>(dw.max.x - dw.min.x + 1);
        im.height = static_cast<uint32_t>(dw.max.y - dw.min.y + 1);
        im.rgba.assign(size_t(im.width) * im.height * 4, 0.0f);
        const char* names[4] = {"R", "G", "B", "A"};
        Imf::FrameBuffer fb;
        char* base = (char*)(im.rgba.data()) - (size_t(dw.min.x) + size_t(dw.min.y) * im.width) * sizeof(float) * 4;
        for (int c = 0; c < 4; ++c)
            fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), sizeof(float) * 4, sizeof(float) * 4 * im.width));
        file.setFrameBuffer(fb);
        file.readPixels(dw.min.y, dw.max.y);
        return im;
    } catch (const std::exception& e) {
        throw std::runtime_error("cannot read " + path + ": " + e.what());
    }
}

namespace {

// 8-bit RGB rows (width x height x 3) into a PNG file.
void write_png_rows(const std::string& path, const ImageRGBA& im, const std::vector<uint8_t>& rows) {
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) throw std::runtime_error("cannot write " + path);
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        std::fclose(f);
        throw std::runtime_error("libpng failed writing " + path);
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, im.width, im.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (uint32_t y = 0; y < im.height; ++y) png_write_row(png, &rows[size_t(y) * im.width * 3]);
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + path);
}

}  // namespace

void write_png(const std::string& path, const ImageRGBA& im, float exposure) {
    std::vector<uint8_t> rows(size_t(im.width) * im.height * 3);
    auto srgb = [](float x) {
        x = std::clamp(x, 0.0f, 1.0f);
        float s = x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;  // IEC 61966-2-1
        return static_cast<uint8_t>(std::lround(s * 255.0f));
    };
    for (size_t i = 0; i < size_t(im.width) * im.height; ++i) {
        const float* p = &im.rgba[i * 4];
        bool bad = !std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]);
        for (int c = 0; c < 3; ++c) {
            float v = std::max(0.0f, p[c] * exposure);
            rows[i * 3 + c] = bad ? (c == 1 ? 0 : 255) : srgb(v / (1.0f + v));
        }
    }
    write_png_rows(path, im, rows);
}

void write_png_display(const std::string& path, const ImageRGBA& im) {
    std::vector<uint8_t> rows(size_t(im.width) * im.height * 3);
    for (size_t i = 0; i < size_t(im.width) * im.height; ++i) {
        const float* p = &im.rgba[i * 4];
        bool bad = !std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]);
        for (int c = 0; c < 3; ++c)
            rows[i * 3 + c] = bad ? (c == 1 ? 0 : 255) : static_cast<uint8_t>(std::lround(std::clamp(p[c], 0.0f, 1.0f) * 255.0f));
    }
    write_png_rows(path, im, rows);
}

size_t count_non_finite(const ImageRGBA& im) {
    return static_cast<size_t>(std::count_if(im.rgba.begin(), im.rgba.end(), [](float v) { return !std::isfinite(v); }));
}

}  // namespace vgb
