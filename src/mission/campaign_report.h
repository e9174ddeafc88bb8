// The aggregate of a campaign folder: campaign.json, report.md and, when
// rvdsim is built with HDF5, campaign.h5 (mission/campaign_h5.h).
#pragma once

#include <string>

#include "mission/campaign_file.h"

namespace rvd {

// Reads every finished run of the campaign folder and writes campaign.json
// and report.md (temporary file, then rename). Deterministic: depends on the
// finished runs' files only. Returns campaign.json's text.
std::string write_campaign_aggregate(const Campaign& campaign, const std::string& output_dir);

}  // namespace rvd
