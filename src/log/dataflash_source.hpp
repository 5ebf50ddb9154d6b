#pragma once
// The ArduPilot DataFlash (.bin) log reader's entry point (docs/formats.md, "ArduPilot
// DataFlash"): GPS fixes, the autopilot's heading and the output channels' commands as rows of
// canonical columns, decoded from the file's own FMT messages (log/dataflash_decoder.hpp).
#include <memory>

#include "config/config.hpp"
#include "log/log_format.hpp"
#include "log/row_source.hpp"

namespace jaia_aie::log {

/// The rows of the DataFlash log `input` (a file, or standard input). Damaged stretches,
/// undeclared message types and a truncated end are skipped and counted (RowSource::skipped).
std::unique_ptr<RowSource> open_dataflash_source(LogInput& input, const Config& config);

}  // namespace jaia_aie::log
