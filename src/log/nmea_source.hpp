#pragma once
// The NMEA 0183 log reader's entry point: sentences grouped into epochs by their UTC time, each
// epoch one row of canonical columns (docs/formats.md, "NMEA 0183").
#include <memory>

#include "config/config.hpp"
#include "log/log_format.hpp"
#include "log/row_source.hpp"

namespace jaia_aie::log {

/// The epochs of the NMEA log `input` (a file or standard input, read as a stream). The source
/// reads `input` as long as it lives. Its next() throws InputError "FILE:LINE: what" when the
/// log holds no usable fix or heading.
std::unique_ptr<RowSource> open_nmea_source(LogInput& input, const Config& config);

}  // namespace jaia_aie::log
