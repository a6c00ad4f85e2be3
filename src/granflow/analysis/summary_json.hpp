#pragma once
// The analysis results as JSON objects for <result_dir>/summary.json (docs/analysis.md
// lists the keys). A quantity with an uncertainty is {"value": x, "err": e}; NaN (a
// quantity that could not be determined) is written as null.
#include <nlohmann/json.hpp>

#include "granflow/analysis/chute_zones.hpp"
#include "granflow/analysis/psi_rise.hpp"
#include "granflow/analysis/shear_cell_zones.hpp"
#include "granflow/analysis/wall_friction.hpp"
#include "granflow/analysis/zone_kappa.hpp"

namespace granflow {

nlohmann::json to_json(const ZoneLimit& l);
nlohmann::json to_json(const ExponentialFit& f);
nlohmann::json to_json(const ZoneKappa& k);
nlohmann::json to_json(const MuDagger& m, const MuDaggerRule& rule);
nlohmann::json to_json(const PsiRise& r, const PsiRiseRule& rule);
nlohmann::json to_json(const ChuteZones& z, const ChuteZoneRules& rules);
nlohmann::json to_json(const ShearCellZones& z, const ShearCellRules& rules);

}  // namespace granflow
