// tests/gpu_parity/parity_mirror.hpp - the host side of the parity test: the shared input table,
// the analytic scene, the C++ evaluation of parity_body.h (pdfsim:: with GLM) and the comparison
// rules. Used by the GPU parity test and by the CPU-only mirror test.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace parity {

// How an output word is compared (recorded by the C++ mirror for every word it writes).
enum Kind : uint8_t {
    kNone = 0,   // not written: must keep kSentinel
    kUint = 1,   // integer, bool or packed bits: bit-exact
    kExact = 2,  // float that is exact by construction: bit-exact
    kFloat = 3,  // float: tolerance (see FunctionInfo)
};

constexpr uint32_t kSentinel = 0xDEADBEEFu;

// A known answer: the output word `word` of function `function` at table row `row` must equal a
// value computed independently of the SDK's code (a closed form or an IEEE bit pattern, evaluated
// in double precision on the host): bit for bit when `bits`, else within
// max(rel |value|, abs), or, for S^beta results (beta > 0), in log space (see compare()).
struct KnownAnswer {
    uint32_t row = 0;
    uint32_t function = 0;
    uint32_t word = 0;
    double value = 0.0;
    double rel = 0.0;
    double abs = 0.0;
    bool bits = false;
    uint32_t expected_bits = 0;
    float beta = 0.0f;
    std::string what;
};

// The table: rows * PARITY_ROW_WORDS words, rows a multiple of PARITY_GROUP_SIZE.
struct Table {
    uint32_t rows = 0;
    std::vector<uint32_t> words;
    std::vector<std::string> labels;  // what each row is (for failure messages)
    std::vector<KnownAnswer> known;   // the known-answer rows' expectations
};

Table make_table();
// The analytic scene's buffer: PARITY_GB_SIZE^2 pixels, PARITY_SCENE_WORDS words each.
std::vector<uint32_t> make_scene();

uint32_t function_count();  // PARITY_FUNCTION_COUNT
uint32_t out_words();       // PARITY_OUT_WORDS
uint32_t row_words();       // PARITY_ROW_WORDS
uint32_t group_size();      // PARITY_GROUP_SIZE

struct Evaluation {
    std::vector<uint32_t> out;  // function_count() * rows * out_words()
    std::vector<uint8_t> kind;  // same size, Kind per word
};
// Runs parity_body.h in C++ over every (function, row). Throws std::out_of_range when the body
// reads or writes outside the buffers.
Evaluation evaluate_cpu(const Table& table, const std::vector<uint32_t>& scene);

struct FunctionInfo {
    uint32_t id;
    const char* name;   // the pdfsim function(s) it evaluates
    const char* group;  // for the report
    // Float outputs match when |gpu - cpu| <= max(rel_tol * |cpu|, abs_floor).
    float rel_tol;
    float abs_floor;
    // Rows whose inputs lie outside what the GPU languages define for this function are not
    // compared. Only the raw platform intrinsics (GLSL/HLSL leave NaN, Inf and some domains
    // undefined) and the internal helper pdfsim_prescale (finite vectors only) have such rows;
    // every other pdfsim function is compared on every row, NaN and Inf included.
    bool (*defined)(const uint32_t* row);
    // Optional: float words also match within this many ulps (0: no ulp rule). Used where the
    // Vulkan precision rules allow more than 1e-5 (atan: 4096 ulp).
    uint32_t max_ulp = 0;
    // Optional: a condition number >= 1 of the function at this row, which multiplies rel_tol.
    // nullptr: 1.
    float (*condition)(const uint32_t* row) = nullptr;
    // Optional, for results of the form S^beta (and blends of one with 0/1 weights): the beta of
    // this row. Such words are compared in log space (power_bound() in parity_mirror.cpp) instead
    // of with rel_tol: a relative bound scaled by beta would pass anything, 0 included, once
    // beta rel_tol reaches 1.
    float (*power_beta)(const uint32_t* row) = nullptr;
};
const std::vector<FunctionInfo>& functions();

struct Stats {
    size_t compared = 0;       // words compared
    size_t exact = 0;          // of which bit-identical
    size_t skipped_rows = 0;   // (function, row) pairs not compared (undefined inputs)
    double max_rel = 0.0;        // largest |gpu - cpu| / |cpu| where the relative bound applies
                                 // (rel_tol |cpu| >= abs_floor)
    double max_abs_small = 0.0;  // largest |gpu - cpu| where the absolute floor applies
    uint64_t max_ulp = 0;      // largest ulp distance over float words (both finite)
    size_t mismatches = 0;
};

struct Comparison {
    std::vector<Stats> per_function;  // by id
    size_t mismatches = 0;
    std::string first_mismatches;     // human-readable, at most `max_report` entries
};
// Compares `gpu` (output buffer of one language) with the C++ evaluation.
Comparison compare(const Table& table, const Evaluation& cpu, const std::vector<uint32_t>& gpu, size_t max_report = 40);

// The known answers of the table against an output buffer (the GPU's, or the C++ mirror's):
// how many were checked, how many failed, and the failures as text.
struct KnownCheck {
    size_t checked = 0;
    size_t failures = 0;
    std::string text;
};
KnownCheck check_known_answers(const Table& table, const std::vector<uint32_t>& out);

// The per-group and per-function statistics as markdown, under the heading `title`.
std::string report(const char* title, const Comparison& c);

}  // namespace parity
