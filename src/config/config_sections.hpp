#pragma once
// The configuration's sections, each key declared once (config_parameters.hpp) in the file that
// parses and writes its section: the root keys and a CSV log's layout (config_csv.cpp), the
// readers' blocks (reader_parameters.cpp), a channel's noise, aie, kf and augkf blocks
// (channel_parameters.cpp) and the navigation block (navigation_parameters.cpp). config.cpp
// keeps the channel's model (its keys depend on each other) and the document.
#include <nlohmann/json.hpp>

#include "common/json_binding.hpp"
#include "config/config.hpp"
#include "config/config_parameters.hpp"

namespace jaia_aie::config_sections {

/// The root's own keys (step_s, max_gap_s, the CSV layout); the sections are parsed by the caller.
const config_parameters::Parameters<Config>& root_parameters();
/// The root keys that are sections of their own (parsed and written by the caller).
const std::vector<std::string>& root_sections();
/// The commands' blocks: commands.throttle and .rudder, commands.skid_steer.
const config_parameters::Parameters<PwmCommand>& pwm_parameters();
const config_parameters::Parameters<SkidSteer>& skid_steer_parameters();
void parse_root(const JsonObject& root, Config& config);
void root_json(const Config& config, nlohmann::json& out);

/// A channel's model (model_parameters.cpp): a, b, gain, or the physical pair of the channel
/// (surge m, d; heading I, c), read into a PhysicalModel (NaN: not given, written as null).
struct PhysicalModel {
  double inertia, drag;
};
const config_parameters::Parameters<ModelConfig>& model_parameters();
const config_parameters::Parameters<PhysicalModel>& physical_model_parameters(Channel channel);
PhysicalModel physical_model_not_given();
void parse_model(const JsonObject& m, ChannelConfig& c);
nlohmann::json model_json(const ChannelConfig& c);

/// A channel's blocks (channel_parameters.cpp); surge_parameters: the surge channel's own keys.
const config_parameters::Parameters<ChannelConfig>& surge_parameters();
const config_parameters::Parameters<NoiseSettings<double>>& noise_parameters();
const config_parameters::Parameters<AieSettings<double>>& aie_parameters();
const config_parameters::Parameters<AieHealthSettings<double>>& aie_health_parameters();
const config_parameters::Parameters<VariableForgettingSettings<double>>&
variable_forgetting_parameters();
const config_parameters::Parameters<KfConfig>& kf_parameters();
const config_parameters::Parameters<AugmentedKfSettings<double>>& augkf_parameters();
void parse_noise(const JsonObject& node, ChannelConfig& c);
nlohmann::json noise_json(const ChannelConfig& c);
void parse_aie(const JsonObject& node, ChannelConfig& c);
nlohmann::json aie_json(const ChannelConfig& c);

/// The navigation block's parameters, one declaration each (navigation_parameters.cpp).
const config_parameters::Parameters<NavigationConfig>& navigation_config_parameters();
/// The declared key, under "navigation", of a field ("gps_sd_m") or of a group's field
/// ("process_noise.speed"): for output that names the configuration's keys.
template <class T>
std::string navigation_key(T NavigationConfig::*member) {
  return config_parameters::key_of(navigation_config_parameters(), member);
}
template <class Group, class T>
std::string navigation_key(Group NavigationConfig::*group, T Group::*member) {
  return config_parameters::key_of(navigation_config_parameters(), group, member);
}
void parse_navigation(const JsonObject& node, NavigationConfig& n);
nlohmann::json navigation_json(const NavigationConfig& n);

/// The readers' blocks (reader_parameters.cpp).
const config_parameters::Parameters<Hdf5Config>& hdf5_parameters();
const config_parameters::Parameters<ULogConfig>& ulog_parameters();
const config_parameters::Parameters<DataFlashConfig>& dataflash_parameters();
void parse_hdf5(const JsonObject& node, Hdf5Config& hdf5);
nlohmann::json hdf5_json(const Hdf5Config& hdf5);
void parse_ulog(const JsonObject& node, ULogConfig& ulog);
nlohmann::json ulog_json(const ULogConfig& ulog);
void parse_dataflash(const JsonObject& node, DataFlashConfig& dataflash);
nlohmann::json dataflash_json(const DataFlashConfig& dataflash);

}  // namespace jaia_aie::config_sections
