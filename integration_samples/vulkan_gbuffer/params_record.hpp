// params_record.hpp - every PdfsimParams field by name, for the run record's "params" (so a
// sweep can see which values a run used, the variant knobs included).
#pragma once

#include <pdfsim/pdfsim.hpp>

#include <nlohmann/json.hpp>

namespace vgb {
// Field names as in pdfsim/params.h, values as stored (enums as their numbers).
nlohmann::json params_json(const pdfsim::PdfsimParams& p);
}
