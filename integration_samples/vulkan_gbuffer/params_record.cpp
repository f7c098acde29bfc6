// params_record.cpp - see params_record.hpp. One line per field of pdfsim/params.h, in its order.
// The static_assert catches a size change; PdfsimParams has no reserved slot left (the last one
// became history_rise_ratio), so a new field changes the size and fails it.
#include "params_record.hpp"

namespace vgb {

nlohmann::json params_json(const pdfsim::PdfsimParams& p) {
    static_assert(sizeof(pdfsim::PdfsimParams) == 32 * 4, "PdfsimParams changed: list its new fields here");
    nlohmann::json j;
    j["heuristic"] = p.heuristic;
    j["normalization"] = p.normalization;
    j["acceptance"] = p.acceptance;
    j["hybrid_count"] = p.hybrid_count;
    j["normal_threshold"] = p.normal_threshold;
    j["depth_threshold"] = p.depth_threshold;
    j["roughness_threshold"] = p.roughness_threshold;
    j["albedo_threshold"] = p.albedo_threshold;
    j["lin_min_roughness"] = p.lin_min_roughness;
    j["lin_min_distance"] = p.lin_min_distance;
    j["vmf_alpha"] = p.vmf_alpha;
    j["vmf_beta"] = p.vmf_beta;
    j["hard_threshold"] = p.hard_threshold;
    j["large_sharpness_approx"] = p.large_sharpness_approx;
    j["hybrid_count_scale"] = p.hybrid_count_scale;
    j["estimator_cap"] = p.estimator_cap;
    j["moving_light_lambda"] = p.moving_light_lambda;
    j["history_cap"] = p.history_cap;
    j["initial_candidates"] = p.initial_candidates;
    j["spatial_samples"] = p.spatial_samples;
    j["spatial_radius"] = p.spatial_radius;
    j["visibility_reuse"] = p.visibility_reuse;
    j["estimator_sample"] = p.estimator_sample;
    j["frame_index"] = p.frame_index;
    j["viewport_width"] = p.viewport_width;
    j["viewport_height"] = p.viewport_height;
    j["bias_correction"] = p.bias_correction;
    j["temporal_search_radius"] = p.temporal_search_radius;
    j["temporal_normal_threshold"] = p.temporal_normal_threshold;
    j["temporal_depth_threshold"] = p.temporal_depth_threshold;
    j["visibility_change_factor"] = p.visibility_change_factor;
    j["history_rise_ratio"] = p.history_rise_ratio;
    return j;
}

}  // namespace vgb
