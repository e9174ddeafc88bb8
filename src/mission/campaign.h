// Monte Carlo campaigns (docs/montecarlo.md): a campaign file names a
// scenario and, per scenario key, a distribution; run i of a campaign with
// seed s draws its dispersions and its sim.seed from streams derived from
// (s, i) alone, so any run can be re-run by itself, in any order, on any
// number of threads or machines.
//
// A drawn value is applied as a scenario override (the --set mechanism,
// validated by the config layer). Dispersions act on the truth: the flight
// software keeps the as-designed values of the scenario file (its vehicle,
// sensor and plan knowledge), except for dispersions of gnc.* keys, which
// are flight-software parameters and change the flight software.
//
// The files by job: campaign_file.h (reading the campaign file, drawing the
// dispersions of a run), campaign_runner.h (flying the runs: threads, MPI,
// resume), campaign_stats.h (statistics of a metric), campaign_report.h
// (campaign.json and report.md), campaign_h5.h (campaign.h5).
#pragma once

#include "mission/campaign_file.h"
#include "mission/campaign_report.h"
#include "mission/campaign_runner.h"
#include "mission/campaign_stats.h"
