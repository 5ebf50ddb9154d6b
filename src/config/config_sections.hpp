#pragma once
// The configuration's self-contained sections (the AIE's health and forgetting keys, the
// navigation filter's block, the HDF5 reader's block): parsed and written here, so that
// config.cpp keeps the channels and the document (docs/configuration.md lists every key).
#include <nlohmann/json.hpp>

#include "common/json_binding.hpp"
#include "config/config.hpp"
#include "config/config_parameters.hpp"

namespace jaia_aie::config_sections {

void parse_aie_health(const JsonObject& h, AieHealthSettings<double>& health);
void parse_variable_forgetting(const JsonObject& f, VariableForgettingSettings<double>& vf);
AieForgetting parse_forgetting(const JsonValue& value);

/// A channel's kf and augkf blocks, one declaration each (channel_parameters.cpp).
const config_parameters::Parameters<ChannelConfig>& kf_parameters();
const config_parameters::Parameters<AugmentedKfSettings<double>>& augkf_parameters();

/// The navigation block's parameters, one declaration each (navigation_parameters.cpp).
const config_parameters::Parameters<NavigationConfig>& navigation_config_parameters();
void parse_navigation(const JsonObject& node, NavigationConfig& n);
nlohmann::json navigation_json(const NavigationConfig& n);

void parse_hdf5(const JsonObject& node, Hdf5Config& hdf5);
nlohmann::json hdf5_json(const Hdf5Config& hdf5);
void parse_ulog(const JsonObject& node, ULogConfig& ulog);
nlohmann::json ulog_json(const ULogConfig& ulog);

/// A CSV log's own layout: "columns", "units", "commands", "drop_repeated_fixes" (config_csv.cpp).
void parse_csv_layout(const JsonObject& root, Config& config);
void csv_layout_json(const Config& config, nlohmann::json& out);

void parse_dataflash(const JsonObject& node, DataFlashConfig& dataflash);
nlohmann::json dataflash_json(const DataFlashConfig& dataflash);

}  // namespace jaia_aie::config_sections
