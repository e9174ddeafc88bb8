// CsvWriter lives in common (common/csv_writer.h): the flight software's log
// (gnc/host/gnc_log.h) writes with it too.
#pragma once

#include "common/csv_writer.h"
