// Uses of params.h: the defaults, the packed structs and the constants.
{
    PdfsimParams p = pdfsim_params_default();
    p.frame_index = T_U(14);
    PdfsimPackedReservoir pr;
    pr.data = pdfsim_uint4(p.heuristic, p.normalization, p.acceptance, p.hybrid_count);
    PdfsimPackedLobeState pl;
    pl.data = p.frame_index;
    PdfsimPackedLobeState8 pl8;
    pl8.data = pdfsim_uint2(p.frame_index, p.viewport_width);
    acc_u += pr.data.x + pr.data.w + pl.data + pl8.data.y + p.initial_candidates + p.spatial_samples + p.visibility_reuse;
    acc_u += p.estimator_sample + p.viewport_height + p.bias_correction + p.temporal_search_radius + p.large_sharpness_approx;
    acc_u += PDFSIM_HEURISTIC_NONE + PDFSIM_HEURISTIC_GEOMETRIC + PDFSIM_HEURISTIC_MATERIAL + PDFSIM_HEURISTIC_LIN;
    acc_u += PDFSIM_HEURISTIC_SIMILARITY + PDFSIM_HEURISTIC_HYBRID + PDFSIM_NORMALIZATION_INV_M;
    acc_u += PDFSIM_NORMALIZATION_PAIRWISE + PDFSIM_NORMALIZATION_PAIRWISE_SOFT + PDFSIM_ACCEPTANCE_SOFT;
    acc_u += PDFSIM_ACCEPTANCE_HARD + PDFSIM_HYBRID_COUNT_LOBE + PDFSIM_HYBRID_COUNT_RESERVOIR;
    acc_u += PDFSIM_ESTIMATOR_SAMPLE_SHARED + PDFSIM_ESTIMATOR_SAMPLE_INDEPENDENT;
    acc_u += PDFSIM_BIAS_CORRECTION_OFF + PDFSIM_BIAS_CORRECTION_RAY_TRACED + (pdfsim_bias_correction_active(p) ? 1u : 0u);
    acc_u += PDFSIM_MAX_INITIAL_CANDIDATES + PDFSIM_MAX_SPATIAL_SAMPLES + PDFSIM_MAX_TEMPORAL_SEARCH_RADIUS;
    acc_f += p.temporal_normal_threshold + p.temporal_depth_threshold + p.visibility_change_factor + p.history_rise_ratio;
    acc_f += p.normal_threshold + p.depth_threshold + p.roughness_threshold + p.albedo_threshold;
    acc_f += p.lin_min_roughness + p.lin_min_distance + p.vmf_alpha + p.vmf_beta + p.hard_threshold;
    acc_f += p.hybrid_count_scale + p.estimator_cap + p.moving_light_lambda + p.history_cap + p.spatial_radius;
}
