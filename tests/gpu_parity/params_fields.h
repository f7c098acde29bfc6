// tests/gpu_parity/params_fields.h - writes every PdfsimParams field of `P` by name into
// consecutive output words starting at O (floats as their bits), in declaration order. Used by
// the params layout shaders (GLSL and HLSL) for the push-constant copy and the storage-buffer
// copy. PARAMS_STORE(i, u) and PARAMS_BITS(f) are defined by the includer.
#define PARAMS_WRITE_FIELDS(P, O) \
    PARAMS_STORE((O) + 0u, (P).heuristic); \
    PARAMS_STORE((O) + 1u, (P).normalization); \
    PARAMS_STORE((O) + 2u, (P).acceptance); \
    PARAMS_STORE((O) + 3u, (P).hybrid_count); \
    PARAMS_STORE((O) + 4u, PARAMS_BITS((P).normal_threshold)); \
    PARAMS_STORE((O) + 5u, PARAMS_BITS((P).depth_threshold)); \
    PARAMS_STORE((O) + 6u, PARAMS_BITS((P).roughness_threshold)); \
    PARAMS_STORE((O) + 7u, PARAMS_BITS((P).albedo_threshold)); \
    PARAMS_STORE((O) + 8u, PARAMS_BITS((P).lin_min_roughness)); \
    PARAMS_STORE((O) + 9u, PARAMS_BITS((P).lin_min_distance)); \
    PARAMS_STORE((O) + 10u, PARAMS_BITS((P).vmf_alpha)); \
    PARAMS_STORE((O) + 11u, PARAMS_BITS((P).vmf_beta)); \
    PARAMS_STORE((O) + 12u, PARAMS_BITS((P).hard_threshold)); \
    PARAMS_STORE((O) + 13u, (P).large_sharpness_approx); \
    PARAMS_STORE((O) + 14u, PARAMS_BITS((P).hybrid_count_scale)); \
    PARAMS_STORE((O) + 15u, PARAMS_BITS((P).estimator_cap)); \
    PARAMS_STORE((O) + 16u, PARAMS_BITS((P).moving_light_lambda)); \
    PARAMS_STORE((O) + 17u, PARAMS_BITS((P).history_cap)); \
    PARAMS_STORE((O) + 18u, (P).initial_candidates); \
    PARAMS_STORE((O) + 19u, (P).spatial_samples); \
    PARAMS_STORE((O) + 20u, PARAMS_BITS((P).spatial_radius)); \
    PARAMS_STORE((O) + 21u, (P).visibility_reuse); \
    PARAMS_STORE((O) + 22u, (P).estimator_sample); \
    PARAMS_STORE((O) + 23u, (P).frame_index); \
    PARAMS_STORE((O) + 24u, (P).viewport_width); \
    PARAMS_STORE((O) + 25u, (P).viewport_height); \
    PARAMS_STORE((O) + 26u, (P).bias_correction); \
    PARAMS_STORE((O) + 27u, (P).temporal_search_radius); \
    PARAMS_STORE((O) + 28u, PARAMS_BITS((P).temporal_normal_threshold)); \
    PARAMS_STORE((O) + 29u, PARAMS_BITS((P).temporal_depth_threshold)); \
    PARAMS_STORE((O) + 30u, PARAMS_BITS((P).visibility_change_factor)); \
    PARAMS_STORE((O) + 31u, PARAMS_BITS((P).history_rise_ratio))
