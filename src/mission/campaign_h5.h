// campaign.h5 (layout in docs/montecarlo.md): the runs' table and their
// trajectories in one HDF5 file, when rvdsim is built with HDF5.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "mission/campaign_file.h"

namespace rvd {

// Writes output_dir/campaign.h5 from `runs` (campaign.json's "runs") and the
// runs' trajectory.csv files (temporary file, then rename); does nothing in
// a build without HDF5.
void write_campaign_h5(const Campaign& campaign, const std::filesystem::path& output_dir,
                       const nlohmann::ordered_json& runs);

}  // namespace rvd
