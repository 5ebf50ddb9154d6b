// A channel's known-input KF block (<ch>.kf) and augmented-KF block (<ch>.augkf): each key
// declared once (config_parameters.hpp); defaults the channel presets' (jaia_aie/presets.hpp),
// the tables of docs/configuration.md generated from here (`jaia-aie model --config-table kf`).
#include "config/config_parameters.hpp"
#include "config/config_sections.hpp"

namespace jaia_aie::config_sections {

using json = nlohmann::json;
using config_parameters::Custom;
using config_parameters::Parameters;

namespace {

KfInput parse_kf_input(const JsonValue& value) {
  const json& v = value.json();
  if (v == "nominal") return KfInput::kNominal;
  if (v == "command") return KfInput::kCommand;
  value.fail_expected("\"nominal\" or \"command\"");
}

const Custom<ChannelConfig> kKfInput = {
    [](const JsonValue& v, ChannelConfig& c) { c.kf_input = parse_kf_input(v); },
    [](const ChannelConfig& c) {
      return json(c.kf_input == KfInput::kCommand ? "command" : "nominal");
    },
    nullptr, "`\"nominal\"`, `\"command\"`"};

const NumberRule kNotANumber{};  // a custom value: no number to check

}  // namespace

const Parameters<ChannelConfig>& kf_parameters() {
  static const Parameters<ChannelConfig> parameters = {
      {"nominal_input", &ChannelConfig::nominal_input, number_rule::finite(), "unit of u",
       "the baseline filter's constant known input (the paper's `u = 1`)"},
      {"input", kKfInput, kNotANumber, "",
       "`\"command\"`: feed the baseline filter the logged command (`throttle_pct` for surge, "
       "`rudder_pct` for heading, held between samples, 0 before the first) as `command_scale · "
       "(c + command_offset)`, 0 inside the dead band; the log must have the column. Meant for a "
       "model from `identify log -o`, which fits b for scale 1 and writes `command_offset`"},
      {"command_scale", &ChannelConfig::command_scale, number_rule::finite(), "unit of u per %",
       "see `input`"},
      {"command_offset", &ChannelConfig::command_offset, number_rule::finite(), "%",
       "see `input` (`identify log -o` writes its fitted offset)"},
      {"command_dead_band", &ChannelConfig::command_dead_band, number_rule::non_negative(), "%",
       "commands with `|c|` ≤ this give u = 0"},
  };
  return parameters;
}

const Parameters<AugmentedKfSettings<double>>& augkf_parameters() {
  using Augkf = AugmentedKfSettings<double>;
  static const Parameters<Augkf> parameters = {
      {"q_u", &Augkf::q_u, number_rule::non_negative(), "u² per step",
       "random-walk variance of the input state (heading torque changes faster)"},
      {"input_variance0", &Augkf::input_variance0, number_rule::positive(), "u²",
       "initial variance of the input state"},
      {"input0", &Augkf::input0, number_rule::finite(), "unit of u", "initial input estimate"},
  };
  return parameters;
}

}  // namespace jaia_aie::config_sections
