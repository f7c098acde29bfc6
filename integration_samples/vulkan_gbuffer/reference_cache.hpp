// reference_cache.hpp - the error trace's reference images on disk (--reference-cache DIR), so a
// sweep renders each reference once. One EXR per key (what reference.exr holds: rgb mean, a the
// standard error of the luminance), named vgb_trace_ref_<16 hex digits>.exr after a 64-bit
// FNV-1a hash of the key. The key is everything the trace's reference depends on: the scene file's
// content, the VPL count, width, height, the scene's state at the frame (camera, triangles and
// lights: a static scene's frames share one reference, since the trace's reference stream is the
// same every frame) and the sample count, plus kReferenceCacheVersion.
// Writes go to a temporary file in DIR renamed over the final name (atomic on POSIX), so parallel
// processes sharing DIR never read half a file; two writers of one key write the same image.
#pragma once

#include "outputs.hpp"
#include "scene.hpp"

#include <cstdint>
#include <string>

namespace vgb {

// Bump when the reference pass, the scene builder or the G-buffer change what a key renders, so
// old cache files are not read.
constexpr uint32_t kReferenceCacheVersion = 2;

struct ReferenceKey {
    std::string scene_content;  // the scene file's bytes
    uint32_t vpls = 0, width = 0, height = 0, samples = 0;
    uint64_t scene_state = 0;   // reference_scene_state(frame data) of the frame
};

// 64-bit hash of what the reference pass sees of a frame: the camera, the vertex buffer and the
// lights (their previous poses included: that only costs hits in the first moving frames).
uint64_t reference_scene_state(const SceneFrameData& frame);

// The cache file's name (no folder) for a key.
std::string reference_cache_name(const ReferenceKey& key);

class ReferenceCache {
public:
    // dir empty: no cache (every lookup misses, nothing is written). Creates dir; throws
    // std::runtime_error naming it when that fails.
    explicit ReferenceCache(const std::string& dir);
    bool enabled() const { return !dir_.empty(); }
    // True and the image when dir has a readable file of the key of the right size with finite
    // values; false otherwise (a damaged file is a miss and is overwritten by store()).
    bool load(const ReferenceKey& key, ImageRGBA& image) const;
    // Writes atomically (temporary file + rename). Throws std::runtime_error naming the file.
    void store(const ReferenceKey& key, const ImageRGBA& image) const;

private:
    std::string dir_;
};

}  // namespace vgb
