// pdfsim/frame_context.hpp - the per-frame bookkeeping of a pdfsim integration, on the host.
//
// What every engine otherwise writes by hand (after RTXDI's rtxdi::ReSTIRDIContext): the frame
// index that seeds the random streams, the viewport, which buffer slot each pass reads and
// writes this frame, the parameter block of each pass, and the buffer sizes. The engine owns
// the GPU resources; this class only says which of them to bind. docs/integration.md walks
// through one frame with it.
//
// The frame has two compute passes (docs/integration.md), or three with a separate initial pass:
//   Pass::initial   (only with set_separate_initial_pass(true)) pdfsim_initial_sampling alone:
//                   reads the current G-buffer; writes the initial slot (a reservoir and the
//                   estimator sample per pixel) that the temporal pass reads at the same pixel.
//   Pass::temporal  pdfsim_initial_sampling (unless separate) + pdfsim_temporal_resampling: reads
//                   the current and the previous G-buffer, the history reservoirs and history
//                   lobe states; writes this frame's temporal reservoirs and lobe states.
//   Pass::spatial   pdfsim_spatial_resampling: reads the current G-buffer, the temporal
//                   reservoirs and a lobe-state slot (through pdfsim_bridge_load_reservoir /
//                   _load_lobe_state); writes the final reservoirs that shading reads and that
//                   the next frame's temporal pass reads as history.
//   Pass::shade     the engine's shading (no SDK stage): reads the final reservoirs and, for
//                   debug views, this frame's lobe states; writes no pdfsim slot. It has its own
//                   parameter block (frame_index for the engine's per-frame masks, vmf_alpha to
//                   unpack the lobe states), which validate() requires to agree with the others.
//
// Slots (two of each kind; the engine allocates reservoir_slot_bytes() and lobe_slot_bytes()
// per slot):
//   reservoirs  R[h] holds the history. The temporal pass reads R[h] and writes R[1 - h]; the
//               spatial pass reads R[1 - h] and writes R[h] again, so h stays. With the spatial
//               pass off, R[1 - h] is the final output and h flips at end_frame().
//   lobe states The temporal pass reads L[l] and writes L[1 - l]: another pixel's reprojection
//               may still read the old L value of this pixel, so the update cannot be in place.
//               The spatial pass reads L[1 - l] (this frame's lobes) or L[l] (the previous
//               frame's, SpatialLobes::previous_frame). l flips at end_frame().
//   G-buffers   G[g] is this frame's, G[1 - g] the previous frame's; g flips at end_frame().
//   initial     one slot (I[0]), written and read within the frame.
// No pass writes a slot it reads, and every slot a pass reads was written by an earlier pass (or
// an earlier frame); the barrier between two passes is a compute-to-compute
// shader-write -> shader-read barrier on the slots the earlier one wrote.
//
// Typical Vulkan frame loop:
//   pdfsim::FrameContext ctx(width, height);              // once, and again on resize
//   if (std::string e = ctx.validate(); !e.empty()) fail(e);
//   per frame:
//     const pdfsim::PassSlots t = ctx.slots(pdfsim::Pass::temporal);   // or pick one of
//     // ctx.binding_set_count pre-built descriptor sets: ctx.binding_set()
//     bind reservoirs[t.reservoir_read], reservoirs[t.reservoir_write], lobes[t.lobe_read],
//          lobes[t.lobe_write], gbuffer[t.gbuffer_current], gbuffer[t.gbuffer_previous];
//     push ctx.params(pdfsim::Pass::temporal) (128 bytes: pass t.history_valid in another buffer);
//     vkCmdDispatch(cmd, ctx.group_count_x(8), ctx.group_count_y(8), 1);
//     barrier; same for Pass::spatial; barrier; shade from reservoirs[ctx.final_reservoir_slot()];
//     ctx.end_frame();
#ifndef PDFSIM_FRAME_CONTEXT_HPP
#define PDFSIM_FRAME_CONTEXT_HPP

#include <pdfsim/host.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

namespace pdfsim {

// Typed spellings of params.h's PDFSIM_* constants (the values are those constants, so they
// cannot drift); write them into a PdfsimParams with to_param().
enum class Heuristic : pdfsim_uint
{
    none = PDFSIM_HEURISTIC_NONE,
    geometric = PDFSIM_HEURISTIC_GEOMETRIC,
    material = PDFSIM_HEURISTIC_MATERIAL,
    lin = PDFSIM_HEURISTIC_LIN,
    similarity = PDFSIM_HEURISTIC_SIMILARITY,
    hybrid = PDFSIM_HEURISTIC_HYBRID,
};
enum class Normalization : pdfsim_uint
{
    inv_m = PDFSIM_NORMALIZATION_INV_M,
    pairwise = PDFSIM_NORMALIZATION_PAIRWISE,
    pairwise_soft = PDFSIM_NORMALIZATION_PAIRWISE_SOFT,
};
enum class Acceptance : pdfsim_uint
{
    soft = PDFSIM_ACCEPTANCE_SOFT,
    hard = PDFSIM_ACCEPTANCE_HARD,
};
enum class HybridCount : pdfsim_uint
{
    lobe = PDFSIM_HYBRID_COUNT_LOBE,
    reservoir = PDFSIM_HYBRID_COUNT_RESERVOIR,
};
enum class EstimatorSample : pdfsim_uint
{
    shared = PDFSIM_ESTIMATOR_SAMPLE_SHARED,
    independent = PDFSIM_ESTIMATOR_SAMPLE_INDEPENDENT,
};
enum class BiasCorrection : pdfsim_uint
{
    off = PDFSIM_BIAS_CORRECTION_OFF,
    ray_traced = PDFSIM_BIAS_CORRECTION_RAY_TRACED,
};
template <class E>
constexpr pdfsim_uint to_param(E e)
{
    return static_cast<pdfsim_uint>(e);
}

// The passes of one frame, in the order they run.
enum class Pass : std::uint32_t
{
    temporal = 0,  // pdfsim_initial_sampling (unless separate) + pdfsim_temporal_resampling
    spatial = 1,   // pdfsim_spatial_resampling
    initial = 2,   // pdfsim_initial_sampling alone, before the temporal pass (set_separate_initial_pass)
    shade = 3,     // the engine's shading of the final reservoirs (reads only)
};

// Which lobe-state slot the spatial pass compares (docs/api.md, "One frame"): this frame's (the
// estimator sample of this frame included; the default) or the previous frame's (decorrelated
// from this frame's candidates, measured less biased with pairwise_soft in cpu_frame).
enum class SpatialLobes : std::uint32_t
{
    current_frame = 0,
    previous_frame = 1,
};

// The slot indices one pass binds this frame; no_slot where the pass does not use that kind.
struct PassSlots
{
    static constexpr std::uint32_t no_slot = 0xffffffffu;
    std::uint32_t reservoir_read = no_slot;   // temporal: history; spatial: temporal output
    std::uint32_t reservoir_write = no_slot;  // temporal: temporal output; spatial: final output
    std::uint32_t lobe_read = no_slot;        // temporal: history lobes; spatial: the lobes it compares
    std::uint32_t lobe_write = no_slot;       // temporal only
    std::uint32_t gbuffer_current = no_slot;  // this frame's G-buffer
    std::uint32_t gbuffer_previous = no_slot; // last frame's G-buffer (temporal only)
    std::uint32_t initial_read = no_slot;     // temporal, with a separate initial pass: the initial slot
    std::uint32_t initial_write = no_slot;    // initial pass: the initial slot
    bool history_valid = false;               // temporal: false on the first frame and after reset_history()
};

class FrameContext
{
public:
    static constexpr std::uint32_t reservoir_slot_count = 2;
    static constexpr std::uint32_t lobe_slot_count = 2;
    static constexpr std::uint32_t gbuffer_slot_count = 2;
    static constexpr std::uint32_t initial_slot_count = 1;  // used only with a separate initial pass
    // The estimator sample as a separate initial pass hands it on: PdfsimInitialResult's
    // estimator_dir (3 floats) and estimator_weight (1 float), e.g. one float4 per pixel.
    static constexpr std::size_t estimator_sample_bytes = 4u * sizeof(float);
    // Every frame's slots are those of one of 4 patterns (history reservoir slot x lobe/G-buffer
    // parity): an engine may build 4 descriptor sets once and bind binding_set() each frame.
    static constexpr std::uint32_t binding_set_count = 4;

    // A context for a width x height viewport whose passes start from `params` (the viewport and
    // frame index fields are overwritten by the context). first_frame_index seeds the first
    // frame's random streams (PdfsimParams.frame_index); it increments by 1 per end_frame().
    explicit FrameContext(std::uint32_t width, std::uint32_t height, const PdfsimParams& params = pdfsim_params_default(),
                          std::uint32_t first_frame_index = 0u)
        : m_width(width), m_height(height), m_frame_index(first_frame_index)
    {
        set_params(params);
    }

    // A new viewport size: the engine reallocates every slot (the sizes change) and the next
    // frame has no history.
    void set_viewport(std::uint32_t width, std::uint32_t height)
    {
        m_width = width;
        m_height = height;
        reset_history();
    }
    std::uint32_t width() const { return m_width; }
    std::uint32_t height() const { return m_height; }

    // The same block for every pass, or one pass's own block (e.g. other thresholds for the
    // temporal pass's disocclusion test than for the spatial neighbours).
    void set_params(const PdfsimParams& params)
    {
        for (PdfsimParams& p : m_params) p = params;
    }
    void set_params(Pass pass, const PdfsimParams& params) { m_params[index(pass)] = params; }

    // The block to upload for `pass` this frame: the stored block with frame_index and the
    // viewport of this context.
    PdfsimParams params(Pass pass) const
    {
        PdfsimParams p = m_params[index(pass)];
        p.frame_index = m_frame_index;
        p.viewport_width = m_width;
        p.viewport_height = m_height;
        return p;
    }

    // Empty when every pass's block (as params() returns it) passes validate_params and the
    // blocks agree where one pass reads what another wrote, else the first message, prefixed with
    // the pass. Agreement: vmf_alpha, with which the temporal pass packs the lobe states and the
    // spatial pass and shading unpack them (pdfsim_lobe_state_pack / _unpack; a different alpha
    // reads other lobes from the same bits, silently).
    std::string validate() const
    {
        static const char* const names[] = {"temporal pass: ", "spatial pass: ", "initial pass: ", "shade pass: "};
        for (Pass pass : {Pass::initial, Pass::temporal, Pass::spatial, Pass::shade})
        {
            if (pass == Pass::initial && !m_separate_initial) continue;
            std::string e = validate_params(params(pass));
            if (!e.empty()) return names[index(pass)] + e;
        }
        const float alpha = m_params[index(Pass::temporal)].vmf_alpha;
        for (Pass pass : {Pass::spatial, Pass::shade})
        {
            if (pass == Pass::spatial && !m_spatial_enabled) continue;
            // Bitwise: both sides unpack with the value they were given, so any difference counts.
            const float a = m_params[index(pass)].vmf_alpha;
            if (!(a == alpha))
                return std::string(names[index(pass)]) + "vmf_alpha " + std::to_string(a) +
                       " differs from the temporal pass's " + std::to_string(alpha) +
                       " (the lobe states are packed with the temporal pass's alpha and unpacked with this one)";
        }
        return std::string();
    }

    // Off: the temporal output is the final output (no spatial dispatch this frame).
    void set_spatial_enabled(bool enabled) { m_spatial_enabled = enabled; }
    bool spatial_enabled() const { return m_spatial_enabled; }
    void set_spatial_lobes(SpatialLobes which) { m_spatial_lobes = which; }
    SpatialLobes spatial_lobes() const { return m_spatial_lobes; }
    // On: initial sampling runs as its own pass (Pass::initial) and hands its result to the
    // temporal pass through the initial slot (initial_slot_bytes() more memory). Off (default):
    // the temporal pass calls pdfsim_initial_sampling itself. Set these before a frame's first pass.
    void set_separate_initial_pass(bool separate) { m_separate_initial = separate; }
    bool separate_initial_pass() const { return m_separate_initial; }

    std::uint32_t frame_index() const { return m_frame_index; }
    // True when the previous frame's reservoirs, lobes and G-buffer exist (not on the first frame,
    // not after reset_history()); the temporal pass passes it as PdfsimTemporalInput.history_valid.
    bool history_valid() const { return m_history_valid; }

    // Camera cut, teleport or resize: the next frame's temporal pass ignores the history.
    void reset_history() { m_history_valid = false; }

    // The slots `pass` binds this frame. The spatial pass's slots are those of an enabled
    // spatial pass even when set_spatial_enabled(false) (the engine then skips its dispatch); the
    // initial pass's are all no_slot unless set_separate_initial_pass(true).
    PassSlots slots(Pass pass) const
    {
        PassSlots s = slots_of(pass, m_history_reservoir, m_history_lobe);
        if (pass == Pass::temporal) s.history_valid = m_history_valid;
        return s;
    }
    // The slots `pass` binds in every frame whose binding_set() is `set` (< binding_set_count),
    // with this context's pass choices: what an engine writes into its pre-built descriptor set
    // number `set` before the first frame (slots(pass) only describes the current frame).
    // history_valid is this frame's, as in slots(pass).
    PassSlots slots(Pass pass, std::uint32_t set) const
    {
        PassSlots s = slots_of(pass, (set / 2u) & 1u, set & 1u);
        if (pass == Pass::temporal) s.history_valid = m_history_valid;
        return s;
    }

    // The reservoir slot that shading reads this frame (and the next frame's history).
    std::uint32_t final_reservoir_slot() const
    {
        return m_spatial_enabled ? m_history_reservoir : 1u - m_history_reservoir;
    }
    // The same for the frames whose binding_set() is `set` (as slots(pass, set)).
    std::uint32_t final_reservoir_slot(std::uint32_t set) const
    {
        const std::uint32_t h = (set / 2u) & 1u;
        return m_spatial_enabled ? h : 1u - h;
    }

    // Which of the binding_set_count slot patterns this frame uses: frames with the same value
    // (and the same set_spatial_enabled / set_spatial_lobes / set_separate_initial_pass choices)
    // have the same slots in every pass.
    std::uint32_t binding_set() const { return 2u * m_history_reservoir + m_history_lobe; }

    // Ends the frame: the frame index advances, the lobe and G-buffer slots flip, the reservoir
    // history slot flips when the spatial pass was off, and the history becomes valid.
    void end_frame()
    {
        m_history_reservoir = final_reservoir_slot();
        m_history_lobe = 1u - m_history_lobe;
        m_history_valid = true;
        ++m_frame_index;  // wraps at 2^32: the random streams only need it to change
    }

    // Workgroups to dispatch for a local size of (local_x, local_y) threads (0 counts as 1).
    std::uint32_t group_count_x(std::uint32_t local_x) const { return groups(m_width, local_x); }
    std::uint32_t group_count_y(std::uint32_t local_y) const { return groups(m_height, local_y); }

    // Sizes. The engine's G-buffers are not counted (their layout is the engine's).
    std::size_t pixel_count() const { return std::size_t(m_width) * m_height; }
    std::size_t reservoir_slot_bytes() const { return reservoir_buffer_bytes(m_width, m_height); }
    std::size_t lobe_slot_bytes() const { return lobe_buffer_bytes(m_width, m_height); }
    // The initial slot: one reservoir and one estimator sample per pixel (0 unless separate).
    std::size_t initial_slot_bytes() const
    {
        return m_separate_initial ? pixel_count() * (sizeof(PdfsimPackedReservoir) + estimator_sample_bytes) : 0u;
    }
    std::size_t bytes_per_pixel() const
    {
        return reservoir_slot_count * sizeof(PdfsimPackedReservoir) + lobe_slot_count * sizeof(PdfsimPackedLobeState) +
               (m_separate_initial ? sizeof(PdfsimPackedReservoir) + estimator_sample_bytes : 0u);
    }
    // Everything pdfsim keeps on the GPU for this viewport: both reservoir and both lobe slots,
    // and the initial slot when initial sampling is a separate pass.
    std::size_t total_bytes() const
    {
        return reservoir_slot_count * reservoir_slot_bytes() + lobe_slot_count * lobe_slot_bytes() + initial_slot_bytes();
    }

private:
    // The slots of `pass` for history reservoir slot h and history lobe slot lh. The G-buffer
    // slot is the lobe slot's parity: both start at 0 and flip at every end_frame().
    PassSlots slots_of(Pass pass, std::uint32_t h, std::uint32_t lh) const
    {
        PassSlots s;
        const std::uint32_t t = 1u - h, lc = 1u - lh, g = lh;
        if (pass == Pass::initial)
        {
            if (m_separate_initial)
            {
                s.gbuffer_current = g;
                s.initial_write = 0u;
            }
            return s;
        }
        s.gbuffer_current = g;
        if (pass == Pass::shade)
        {
            s.reservoir_read = m_spatial_enabled ? h : t;  // final_reservoir_slot()
            s.lobe_read = lc;                              // this frame's lobe states
            return s;
        }
        if (pass == Pass::temporal)
        {
            if (m_separate_initial) s.initial_read = 0u;
            s.reservoir_read = h;
            s.reservoir_write = t;
            s.lobe_read = lh;
            s.lobe_write = lc;
            s.gbuffer_previous = 1u - g;
        }
        else
        {
            s.reservoir_read = t;
            s.reservoir_write = h;
            s.lobe_read = m_spatial_lobes == SpatialLobes::previous_frame ? lh : lc;
        }
        return s;
    }
    static std::size_t index(Pass pass)
    {
        return pass == Pass::spatial ? 1u : pass == Pass::initial ? 2u : pass == Pass::shade ? 3u : 0u;
    }
    static std::uint32_t groups(std::uint32_t n, std::uint32_t local)
    {
        const std::uint64_t l = local ? local : 1u;
        return std::uint32_t((std::uint64_t(n) + l - 1u) / l);
    }

    std::uint32_t m_width = 0;
    std::uint32_t m_height = 0;
    std::uint32_t m_frame_index = 0;
    PdfsimParams m_params[4] = {pdfsim_params_default(), pdfsim_params_default(), pdfsim_params_default(),
                                pdfsim_params_default()};  // [temporal, spatial, initial, shade]
    bool m_spatial_enabled = true;
    bool m_separate_initial = false;
    SpatialLobes m_spatial_lobes = SpatialLobes::current_frame;
    bool m_history_valid = false;
    std::uint32_t m_history_reservoir = 0;  // h: the reservoir slot that holds the history
    std::uint32_t m_history_lobe = 0;       // l: the lobe slot that holds the history; also g, this frame's G-buffer slot
};

}  // namespace pdfsim

#endif  // PDFSIM_FRAME_CONTEXT_HPP
