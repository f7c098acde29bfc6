// tests/host/test_frame_context.cpp - pdfsim::FrameContext (include/pdfsim/frame_context.hpp).
//
// The slot bookkeeping is checked against a simulated GPU memory, not against the class's own
// formulas: every slot holds a tag saying which frame and pass wrote it, each pass "runs" by
// checking the tags of what it reads and writing its own tag, and the expected tags come from
// the data flow of docs/integration.md (history = last frame's final output, the spatial pass
// reads this frame's temporal output, ...). Sizes are checked against hand-computed byte counts.
#include <catch2/catch.hpp>

#include <pdfsim/frame_context.hpp>

#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>
#include <random>
#include <string>
#include <tuple>
#include <vector>

using namespace pdfsim;

namespace {

// Who wrote a slot: frame number (-1: never written) and pass.
struct Tag
{
    std::int64_t frame = -1;
    int pass = -1;  // 0 temporal, 1 spatial, 2 G-buffer fill, 3 initial
    bool operator==(const Tag& o) const { return frame == o.frame && pass == o.pass; }
};
constexpr int kTemporal = 0, kSpatial = 1, kGbuffer = 2, kInitial = 3;

struct Memory
{
    Tag reservoirs[FrameContext::reservoir_slot_count];
    Tag lobes[FrameContext::lobe_slot_count];
    Tag gbuffers[FrameContext::gbuffer_slot_count];
    Tag initial[FrameContext::initial_slot_count];
    // Bounds-checked access: an out-of-range slot counts as a failure and touches a scratch tag.
    int out_of_range = 0;
    Tag scratch;
    template <std::size_t N>
    Tag& at(Tag (&a)[N], std::uint32_t slot)
    {
        if (slot < N) return a[slot];
        ++out_of_range;
        scratch = Tag{-2, -2};
        return scratch;
    }
};

bool in_range(std::uint32_t slot, std::uint32_t count) { return slot < count; }

// Runs `frames` frames through ctx on simulated memory, with the spatial pass and the spatial
// lobe choice drawn per frame from `rng` (so toggles mid-sequence are covered), and checks every
// read against the data flow. Returns the number of failed checks (each also a Catch CHECK).
int run_frames(FrameContext& ctx, int frames, std::mt19937& rng, bool random_toggles)
{
    Memory mem;
    int failures = 0;
    auto expect = [&](bool ok, const char* what, std::int64_t f) {
        if (!ok)
        {
            ++failures;
            FAIL_CHECK(what << " (frame " << f << ")");
        }
    };
    Tag last_final;           // the final reservoir of the previous frame
    Tag last_temporal_lobes;  // the lobes the previous frame's temporal pass wrote
    Tag last_gbuffer;         // the previous frame's G-buffer
    bool had_frame = false;
    for (std::int64_t f = 0; f < frames; ++f)
    {
        if (random_toggles)
        {
            ctx.set_spatial_enabled(rng() % 3u != 0u);
            ctx.set_spatial_lobes(rng() % 2u ? SpatialLobes::previous_frame : SpatialLobes::current_frame);
            ctx.set_separate_initial_pass(rng() % 2u != 0u);
        }
        // The engine rasterizes this frame's G-buffer into the current slot.
        const PassSlots t = ctx.slots(Pass::temporal);
        const PassSlots s = ctx.slots(Pass::spatial);
        expect(in_range(t.gbuffer_current, FrameContext::gbuffer_slot_count), "G-buffer slot in range", f);
        mem.at(mem.gbuffers, t.gbuffer_current) = Tag{f, kGbuffer};

        // Initial pass (separate) or none.
        const PassSlots i = ctx.slots(Pass::initial);
        if (ctx.separate_initial_pass())
        {
            expect(i.initial_write == 0u && i.gbuffer_current == t.gbuffer_current, "initial pass slots", f);
            expect(i.reservoir_read == PassSlots::no_slot && i.reservoir_write == PassSlots::no_slot &&
                       i.lobe_read == PassSlots::no_slot && i.lobe_write == PassSlots::no_slot,
                   "initial pass touches reservoirs or lobes", f);
            mem.at(mem.initial, i.initial_write) = Tag{f, kInitial};
            expect(t.initial_read == 0u && mem.at(mem.initial, t.initial_read) == (Tag{f, kInitial}),
                   "temporal pass does not read this frame's initial output", f);
        }
        else
        {
            expect(i.initial_write == PassSlots::no_slot && i.gbuffer_current == PassSlots::no_slot,
                   "fused initial pass has slots", f);
            expect(t.initial_read == PassSlots::no_slot, "fused temporal pass reads an initial slot", f);
        }

        // Temporal pass.
        expect(in_range(t.reservoir_read, 2) && in_range(t.reservoir_write, 2) && in_range(t.lobe_read, 2) &&
                   in_range(t.lobe_write, 2) && in_range(t.gbuffer_previous, 2),
               "temporal slots in range", f);
        expect(t.reservoir_read != t.reservoir_write, "temporal pass reads the reservoir slot it writes", f);
        expect(t.lobe_read != t.lobe_write, "temporal pass reads the lobe slot it writes", f);
        expect(t.gbuffer_previous != t.gbuffer_current, "previous and current G-buffer are one slot", f);
        expect(t.history_valid == had_frame, "history_valid is false exactly on the first frame", f);
        if (had_frame)
        {
            expect(mem.at(mem.reservoirs, t.reservoir_read) == last_final, "temporal history is not last frame's final output", f);
            expect(mem.at(mem.lobes, t.lobe_read) == last_temporal_lobes, "temporal history lobes are not last frame's", f);
            expect(mem.at(mem.gbuffers, t.gbuffer_previous) == last_gbuffer, "previous G-buffer is not last frame's", f);
        }
        mem.at(mem.reservoirs, t.reservoir_write) = Tag{f, kTemporal};
        mem.at(mem.lobes, t.lobe_write) = Tag{f, kTemporal};
        Tag final_tag = Tag{f, kTemporal};

        // Spatial pass.
        if (ctx.spatial_enabled())
        {
            expect(in_range(s.reservoir_read, 2) && in_range(s.reservoir_write, 2) && in_range(s.lobe_read, 2),
                   "spatial slots in range", f);
            expect(s.lobe_write == PassSlots::no_slot && s.gbuffer_previous == PassSlots::no_slot,
                   "spatial pass writes no lobes and reads no previous G-buffer", f);
            expect(s.reservoir_read != s.reservoir_write, "spatial pass reads the reservoir slot it writes", f);
            expect(s.gbuffer_current == t.gbuffer_current, "spatial pass reads another G-buffer", f);
            expect(mem.at(mem.reservoirs, s.reservoir_read) == (Tag{f, kTemporal}), "spatial input is not this frame's temporal output",
                   f);
            if (ctx.spatial_lobes() == SpatialLobes::current_frame)
                expect(mem.at(mem.lobes, s.lobe_read) == (Tag{f, kTemporal}), "spatial lobes are not this frame's", f);
            else if (had_frame)
                expect(mem.at(mem.lobes, s.lobe_read) == last_temporal_lobes, "spatial lobes are not the previous frame's", f);
            mem.at(mem.reservoirs, s.reservoir_write) = Tag{f, kSpatial};
            final_tag = Tag{f, kSpatial};
        }
        // Shading reads the final output (and, for debug views, this frame's lobe states).
        expect(in_range(ctx.final_reservoir_slot(), 2), "final slot in range", f);
        expect(mem.at(mem.reservoirs, ctx.final_reservoir_slot()) == final_tag, "final slot is not this frame's last output", f);
        const PassSlots sh = ctx.slots(Pass::shade);
        expect(sh.reservoir_read == ctx.final_reservoir_slot(), "shade pass reads another slot than final_reservoir_slot()", f);
        expect(mem.at(mem.reservoirs, sh.reservoir_read) == final_tag, "shade pass does not read this frame's last output", f);
        expect(mem.at(mem.lobes, sh.lobe_read) == (Tag{f, kTemporal}), "shade pass lobes are not this frame's", f);
        expect(sh.gbuffer_current == t.gbuffer_current, "shade pass reads another G-buffer", f);
        expect(sh.reservoir_write == PassSlots::no_slot && sh.lobe_write == PassSlots::no_slot && sh.initial_write == PassSlots::no_slot &&
                   sh.gbuffer_previous == PassSlots::no_slot && sh.initial_read == PassSlots::no_slot,
               "shade pass writes a pdfsim slot or reads a history", f);

        last_final = final_tag;
        last_temporal_lobes = Tag{f, kTemporal};
        last_gbuffer = Tag{f, kGbuffer};
        had_frame = true;
        ctx.end_frame();
    }
    expect(mem.out_of_range == 0, "a slot index out of range", frames);
    return failures;
}

}  // namespace

TEST_CASE("host.frame_context: no pass reads what it writes and every read sees the expected writer", "[host]")
{
    std::mt19937 rng(0x5eed);
    SECTION("spatial pass on, this frame's lobes (the default)")
    {
        FrameContext ctx(64, 32);
        CHECK(run_frames(ctx, 12, rng, false) == 0);
    }
    SECTION("spatial pass off: the temporal output is final and the history flips")
    {
        FrameContext ctx(64, 32);
        ctx.set_spatial_enabled(false);
        CHECK(run_frames(ctx, 12, rng, false) == 0);
    }
    SECTION("previous frame's lobes in the spatial pass")
    {
        FrameContext ctx(64, 32);
        ctx.set_spatial_lobes(SpatialLobes::previous_frame);
        CHECK(run_frames(ctx, 12, rng, false) == 0);
    }
    SECTION("separate initial pass")
    {
        FrameContext ctx(64, 32);
        ctx.set_separate_initial_pass(true);
        CHECK(run_frames(ctx, 12, rng, false) == 0);
    }
    SECTION("spatial pass, lobe choice and initial pass toggled at random between frames")
    {
        FrameContext ctx(64, 32);
        CHECK(run_frames(ctx, 500, rng, true) == 0);
    }
}

TEST_CASE("host.frame_context: the slots rotate (they are not all one fixed slot)", "[host]")
{
    // A context that always answered slot 0 for reads and 1 for writes would keep the reservoirs
    // right with the spatial pass on; the lobes and G-buffers must still alternate.
    FrameContext ctx(8, 8);
    const PassSlots a = ctx.slots(Pass::temporal);
    ctx.end_frame();
    const PassSlots b = ctx.slots(Pass::temporal);
    CHECK(a.lobe_read == b.lobe_write);
    CHECK(a.lobe_write == b.lobe_read);
    CHECK(a.gbuffer_current == b.gbuffer_previous);
    CHECK(a.reservoir_read == b.reservoir_read);  // spatial on: the final output lands in the history slot
    ctx.set_spatial_enabled(false);
    const std::uint32_t final_slot = ctx.final_reservoir_slot();
    CHECK(final_slot == ctx.slots(Pass::temporal).reservoir_write);
    ctx.end_frame();
    CHECK(ctx.slots(Pass::temporal).reservoir_read == final_slot);
}

TEST_CASE("host.frame_context: frame index, viewport and history validity", "[host]")
{
    PdfsimParams base = pdfsim_params_default();
    base.frame_index = 777u;  // overwritten by the context
    base.viewport_width = 5u;
    FrameContext ctx(1920, 1080, base, 41u);
    CHECK(ctx.frame_index() == 41u);
    CHECK_FALSE(ctx.history_valid());
    for (Pass pass : {Pass::temporal, Pass::spatial})
    {
        const PdfsimParams p = ctx.params(pass);
        CHECK(p.frame_index == 41u);
        CHECK(p.viewport_width == 1920u);
        CHECK(p.viewport_height == 1080u);
    }
    ctx.end_frame();
    ctx.end_frame();
    CHECK(ctx.frame_index() == 43u);
    CHECK(ctx.params(Pass::spatial).frame_index == 43u);
    CHECK(ctx.history_valid());
    CHECK(ctx.slots(Pass::temporal).history_valid);
    ctx.reset_history();
    CHECK_FALSE(ctx.slots(Pass::temporal).history_valid);
    CHECK(ctx.frame_index() == 43u);  // a camera cut does not repeat random numbers
    ctx.end_frame();
    CHECK(ctx.history_valid());
    ctx.set_viewport(1280, 720);
    CHECK_FALSE(ctx.history_valid());
    CHECK(ctx.params(Pass::temporal).viewport_width == 1280u);
    CHECK(ctx.params(Pass::temporal).viewport_height == 720u);

    SECTION("the frame index wraps at 2^32 without a gap")
    {
        FrameContext w(4, 4, pdfsim_params_default(), 0xffffffffu);
        w.end_frame();
        CHECK(w.frame_index() == 0u);
        CHECK(w.params(Pass::temporal).frame_index == 0u);
    }
}

TEST_CASE("host.frame_context: one parameter block per pass", "[host]")
{
    PdfsimParams temporal = pdfsim_params_default();
    temporal.normal_threshold = 0.9f;
    PdfsimParams spatial = pdfsim_params_default();
    spatial.heuristic = to_param(Heuristic::similarity);
    spatial.normalization = to_param(Normalization::pairwise_soft);
    spatial.bias_correction = to_param(BiasCorrection::ray_traced);
    FrameContext ctx(16, 16);
    ctx.set_params(Pass::temporal, temporal);
    ctx.set_params(Pass::spatial, spatial);
    CHECK(ctx.params(Pass::temporal).normal_threshold == 0.9f);
    CHECK(ctx.params(Pass::temporal).heuristic == PDFSIM_HEURISTIC_HYBRID);
    CHECK(ctx.params(Pass::spatial).normal_threshold == 0.5f);
    CHECK(ctx.params(Pass::spatial).heuristic == PDFSIM_HEURISTIC_SIMILARITY);
    CHECK(ctx.params(Pass::spatial).normalization == PDFSIM_NORMALIZATION_PAIRWISE_SOFT);
    CHECK(ctx.params(Pass::spatial).bias_correction == PDFSIM_BIAS_CORRECTION_RAY_TRACED);
    CHECK(ctx.params(Pass::temporal).bias_correction == PDFSIM_BIAS_CORRECTION_OFF);
    ctx.set_params(temporal);
    CHECK(ctx.params(Pass::spatial).normal_threshold == 0.9f);
}

TEST_CASE("host.frame_context: validate names the pass and catches a zero viewport", "[host]")
{
    CHECK(FrameContext(1920, 1080).validate().empty());
    const std::string zero = FrameContext(0, 1080).validate();
    CHECK(zero.find("viewport") != std::string::npos);
    CHECK(FrameContext(1920, 0).validate().find("viewport") != std::string::npos);
    FrameContext ctx(32, 32);
    PdfsimParams bad = pdfsim_params_default();
    bad.spatial_samples = 99u;
    ctx.set_params(Pass::spatial, bad);
    const std::string e = ctx.validate();
    CHECK(e.rfind("spatial pass: ", 0) == 0);
    CHECK(e.find("spatial_samples") != std::string::npos);
}

TEST_CASE("host.frame_context: validate requires one vmf_alpha for the lobe states' writer and readers", "[host]")
{
    // The temporal pass packs the lobe states with its vmf_alpha; the spatial pass and shading
    // unpack them with theirs. Each block is valid alone; together they are not.
    PdfsimParams other = pdfsim_params_default();
    other.vmf_alpha = 25.0f;
    {
        PdfsimParams sized = other;  // validate_params also wants the viewport params() fills in
        sized.viewport_width = sized.viewport_height = 32u;
        REQUIRE(validate_params(sized).empty());
    }
    REQUIRE(other.vmf_alpha != pdfsim_params_default().vmf_alpha);
    for (Pass reader : {Pass::spatial, Pass::shade})
    {
        FrameContext ctx(32, 32);
        ctx.set_params(reader, other);
        const std::string e = ctx.validate();
        INFO(e);
        CHECK(e.rfind(reader == Pass::spatial ? "spatial pass: " : "shade pass: ", 0) == 0);
        CHECK(e.find("vmf_alpha") != std::string::npos);
        ctx.set_params(Pass::temporal, other);  // the writer agrees now
        CHECK((reader == Pass::spatial ? ctx.validate().find("shade pass") : ctx.validate().find("spatial pass")) != std::string::npos);
        ctx.set_params(other);                  // every pass
        CHECK(ctx.validate().empty());
    }
    // No spatial dispatch: its block reads nothing, so only shading must agree.
    FrameContext off(32, 32);
    off.set_spatial_enabled(false);
    off.set_params(Pass::spatial, other);
    CHECK(off.validate().empty());
    // The initial pass reads no lobe state: its alpha is free.
    FrameContext initial(32, 32);
    initial.set_separate_initial_pass(true);
    initial.set_params(Pass::initial, other);
    CHECK(initial.validate().empty());
    // The shade block is its own: set_params(Pass::shade, ...) leaves the others.
    FrameContext shade(32, 32);
    PdfsimParams k = pdfsim_params_default();
    k.spatial_samples = 99u;  // invalid: validate must see the shade block too
    shade.set_params(Pass::shade, k);
    CHECK(shade.params(Pass::spatial).spatial_samples == pdfsim_params_default().spatial_samples);
    CHECK(shade.validate().rfind("shade pass: ", 0) == 0);
}

TEST_CASE("host.frame_context: buffer sizes", "[host]")
{
    // Hand counts: a packed reservoir is 4 x 32-bit words (reservoir.h); two reservoir slots and two
    // lobe slots per pixel.
    const std::size_t lobe = sizeof(PdfsimPackedLobeState);
    CHECK(sizeof(PdfsimPackedReservoir) == 16u);
    FrameContext ctx(1920, 1080);
    CHECK(ctx.bytes_per_pixel() == 2u * 16u + 2u * lobe);
    CHECK(ctx.pixel_count() == 2073600u);
    CHECK(ctx.reservoir_slot_bytes() == 33177600u);  // 1920 * 1080 * 16
    CHECK(ctx.lobe_slot_bytes() == 2073600u * lobe);
    CHECK(ctx.total_bytes() == 66355200u + 2u * 2073600u * lobe);
    CHECK(ctx.total_bytes() == ctx.pixel_count() * ctx.bytes_per_pixel());
    CHECK(ctx.initial_slot_bytes() == 0u);
    std::printf("[host] pdfsim GPU state at 1920x1080: %zu bytes (%.1f MiB), %zu bytes per pixel\n", ctx.total_bytes(),
                double(ctx.total_bytes()) / 1048576.0, ctx.bytes_per_pixel());
    // A separate initial pass adds one reservoir (16) and one float4 estimator sample (16).
    ctx.set_separate_initial_pass(true);
    CHECK(ctx.initial_slot_bytes() == 2073600u * 32u);
    CHECK(ctx.bytes_per_pixel() == 2u * 16u + 2u * lobe + 32u);
    CHECK(ctx.total_bytes() == 66355200u + 2u * 2073600u * lobe + 66355200u);
    std::printf("[host] with a separate initial pass: %zu bytes (%.1f MiB), %zu bytes per pixel\n", ctx.total_bytes(),
                double(ctx.total_bytes()) / 1048576.0, ctx.bytes_per_pixel());
    SECTION("no 32-bit overflow: 65536 x 65536 (past any Vulkan maxImageDimension2D) has 2^32 pixels")
    {
        FrameContext big(65536u, 65536u);
        CHECK(big.pixel_count() == (std::size_t(1) << 32));
        CHECK(big.reservoir_slot_bytes() == (std::size_t(1) << 36));
        CHECK(big.total_bytes() == (std::size_t(1) << 32) * big.bytes_per_pixel());
    }
}

TEST_CASE("host.frame_context: dispatch group counts round up", "[host]")
{
    FrameContext ctx(1920, 1080);
    CHECK(ctx.group_count_x(8) == 240u);
    CHECK(ctx.group_count_y(8) == 135u);
    CHECK(ctx.group_count_y(16) == 68u);  // 1080 / 16 = 67.5
    CHECK(ctx.group_count_x(0) == 1920u);
    FrameContext odd(1921, 1);
    CHECK(odd.group_count_x(8) == 241u);
    CHECK(odd.group_count_y(8) == 1u);
    FrameContext huge(0xffffffffu, 0u);
    CHECK(huge.group_count_x(2) == 0x80000000u);
    CHECK(huge.group_count_y(8) == 0u);
}

TEST_CASE("host.frame_context: binding_set() and the pass choices determine every slot", "[host]")
{
    // Pre-built descriptor sets are correct only if two frames with the same binding_set() and
    // the same choices bind the same slots; and the 4 sets must all be reachable.
    using Key = std::tuple<std::uint32_t, bool, bool, bool>;
    auto all = [](const FrameContext& c) {
        std::vector<std::uint32_t> v;
        for (Pass pass : {Pass::initial, Pass::temporal, Pass::spatial})
        {
            const PassSlots s = c.slots(pass);
            v.insert(v.end(), {s.reservoir_read, s.reservoir_write, s.lobe_read, s.lobe_write, s.gbuffer_current,
                               s.gbuffer_previous, s.initial_read, s.initial_write});
        }
        v.push_back(c.final_reservoir_slot());
        return v;
    };
    std::map<Key, std::vector<std::uint32_t>> seen;
    bool sets_seen[FrameContext::binding_set_count] = {};
    std::mt19937 rng(0xb1d);
    FrameContext ctx(16, 16);
    int mismatches = 0;
    for (int f = 0; f < 400; ++f)
    {
        ctx.set_spatial_enabled(rng() % 3u != 0u);
        ctx.set_spatial_lobes(rng() % 2u ? SpatialLobes::previous_frame : SpatialLobes::current_frame);
        ctx.set_separate_initial_pass(rng() % 2u != 0u);
        REQUIRE(ctx.binding_set() < FrameContext::binding_set_count);
        sets_seen[ctx.binding_set()] = true;
        const Key k{ctx.binding_set(), ctx.spatial_enabled(), ctx.spatial_lobes() == SpatialLobes::previous_frame,
                    ctx.separate_initial_pass()};
        auto it = seen.find(k);
        if (it == seen.end())
            seen.emplace(k, all(ctx));
        else
            mismatches += it->second != all(ctx);
        ctx.end_frame();
    }
    CHECK(mismatches == 0);
    for (bool b : sets_seen) CHECK(b);
}

TEST_CASE("host.frame_context: slots(pass, set) are the slots of every frame with that binding_set()", "[host]")
{
    // An engine writes its binding_set_count descriptor sets once, from slots(pass, set), before
    // any frame has that set: they must be what slots(pass) says in each such frame, under every
    // pass choice (the Vulkan sample binds nothing else).
    std::mt19937 rng(0x5e7);
    FrameContext ctx(16, 16);
    int frames_checked = 0, mismatches = 0;
    auto same = [](const PassSlots& a, const PassSlots& b) {
        return a.reservoir_read == b.reservoir_read && a.reservoir_write == b.reservoir_write &&
               a.lobe_read == b.lobe_read && a.lobe_write == b.lobe_write && a.gbuffer_current == b.gbuffer_current &&
               a.gbuffer_previous == b.gbuffer_previous && a.initial_read == b.initial_read &&
               a.initial_write == b.initial_write && a.history_valid == b.history_valid;
    };
    for (int f = 0; f < 400; ++f)
    {
        ctx.set_spatial_enabled(rng() % 3u != 0u);
        ctx.set_spatial_lobes(rng() % 2u ? SpatialLobes::previous_frame : SpatialLobes::current_frame);
        ctx.set_separate_initial_pass(rng() % 2u != 0u);
        if (rng() % 17u == 0u) ctx.reset_history();
        const std::uint32_t set = ctx.binding_set();
        for (Pass pass : {Pass::initial, Pass::temporal, Pass::spatial}) mismatches += !same(ctx.slots(pass, set), ctx.slots(pass));
        mismatches += ctx.final_reservoir_slot(set) != ctx.final_reservoir_slot();
        // Another set binds other slots in at least one pass (else the sets would be pointless).
        const std::uint32_t other = (set + 1u + rng() % (FrameContext::binding_set_count - 1u)) % FrameContext::binding_set_count;
        bool differs = ctx.final_reservoir_slot(other) != ctx.final_reservoir_slot();
        for (Pass pass : {Pass::temporal, Pass::spatial}) differs = differs || !same(ctx.slots(pass, other), ctx.slots(pass));
        mismatches += !differs;
        ++frames_checked;
        ctx.end_frame();
    }
    CHECK(frames_checked == 400);
    CHECK(mismatches == 0);
}

#ifdef PDFSIM_INTEGRATION_DOC
namespace {
std::string with_commas(std::size_t v)
{
    std::string d = std::to_string(v), out;
    for (std::size_t i = 0; i < d.size(); ++i)
    {
        if (i && (d.size() - i) % 3 == 0) out += ',';
        out += d[i];
    }
    return out;
}
}  // namespace

TEST_CASE("host.frame_context: docs/integration.md states the memory the code allocates at 1920x1080", "[host]")
{
    std::ifstream in(PDFSIM_INTEGRATION_DOC);
    REQUIRE(in.good());
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string doc = ss.str();
    FrameContext ctx(1920, 1080);
    for (bool separate : {false, true})
    {
        ctx.set_separate_initial_pass(separate);
        const std::string bytes = with_commas(ctx.total_bytes()) + " bytes";
        const std::string per_pixel = std::to_string(ctx.bytes_per_pixel()) + " bytes per pixel";
        INFO("docs/integration.md should say \"" << per_pixel << "\" and \"" << bytes << "\"");
        CHECK(doc.find(bytes) != std::string::npos);
        CHECK(doc.find(per_pixel) != std::string::npos);
    }
}
#endif
