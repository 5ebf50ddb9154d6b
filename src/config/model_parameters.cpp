// A channel's model block (<ch>.model): either a, b (and gain) or the physical pair (surge m, d;
// heading I, c), each key declared once (config_parameters.hpp), its row of docs/configuration.md
// generated from here (`jaia-aie model --config-table model`). Which keys may go together is
// checked first; a model given physically is written back physically.
#include <cmath>
#include <limits>

#include "config/config_parameters.hpp"
#include "config/config_sections.hpp"

namespace jaia_aie::config_sections {

using json = nlohmann::json;
namespace rule = number_rule;
using config_parameters::Parameters;
using config_parameters::parameters_json;
using config_parameters::parse_parameters;

namespace {
constexpr double kNotGiven = std::numeric_limits<double>::quiet_NaN();  // written as null
}  // namespace

const Parameters<ModelConfig>& model_parameters() {
  static const Parameters<ModelConfig> parameters = {
      {"a", &ModelConfig::a, rule::non_negative(), "1/s",
       "drag over inertia in `p'' = −a p' + b u` (the paper's printed exponents)"},
      {"b", &ModelConfig::b, rule::non_zero(), "(unit of p)/s² per unit of u", "input gain"},
      {"gain", &ModelConfig::gain, rule::non_zero(), "",
       "output gain `γ` of `y = γ (p_k − p_{k−1})`"},
  };
  return parameters;
}

const Parameters<PhysicalModel>& physical_model_parameters(Channel channel) {
  static const Parameters<PhysicalModel> surge = {
      {"m", &PhysicalModel::inertia, rule::positive(), "kg",
       "instead of `a`, `b`, with `d`: `a = d/m`, `b = 1/m`"},
      {"d", &PhysicalModel::drag, rule::non_negative(), "kg/s", "the drag, with `m`"},
  };
  static const Parameters<PhysicalModel> heading = {
      {"I", &PhysicalModel::inertia, rule::positive(), "kg·m²",
       "instead of `a`, `b`, with `c`: `a = c/I`, `b = 1/I`"},
      {"c", &PhysicalModel::drag, rule::non_negative(), "kg·m²/s", "the drag, with `I`"},
  };
  return channel == Channel::kSurge ? surge : heading;
}

PhysicalModel physical_model_not_given() { return {kNotGiven, kNotGiven}; }

void parse_model(const JsonObject& m, ChannelConfig& c) {
  const Parameters<PhysicalModel>& physical_keys = physical_model_parameters(c.channel);
  const std::string inertia_key = physical_keys[0].key, drag_key = physical_keys[1].key;
  m.allow_only({"a", "b", "gain", inertia_key, drag_key});
  const bool physical = m.has(inertia_key) || m.has(drag_key);
  if (physical && (m.has("a") || m.has("b")))
    m.fail(m.has("a") ? "a" : "b",
           "give either 'a' and 'b' or '" + inertia_key + "' and '" + drag_key + "', not both");
  if (physical && !(m.has(inertia_key) && m.has(drag_key)))
    m.fail(m.has(inertia_key) ? drag_key : inertia_key,
           "missing: '" + inertia_key + "' and '" + drag_key + "' go together");
  parse_parameters(model_parameters(), m, c.model, {inertia_key, drag_key});
  if (physical) {
    PhysicalModel given = physical_model_not_given();
    parse_parameters(physical_keys, m, given, {"a", "b", "gain"});
    c.model.inertia = given.inertia;
    c.model.drag = given.drag;
    c.model.a = given.drag / given.inertia;
    c.model.b = 1.0 / given.inertia;
  } else if (m.has("a") || m.has("b")) {
    c.model.inertia.reset();
    c.model.drag.reset();
  }
}

json model_json(const ChannelConfig& c) {
  json out = parameters_json(model_parameters(), c.model);
  if (c.model.inertia && c.model.drag) {
    out.erase("a");
    out.erase("b");
    const json physical = parameters_json(physical_model_parameters(c.channel),
                                          PhysicalModel{*c.model.inertia, *c.model.drag});
    for (const auto& item : physical.items()) out[item.key()] = item.value();
  }
  return out;
}

}  // namespace jaia_aie::config_sections
