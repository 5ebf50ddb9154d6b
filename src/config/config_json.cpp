// The configuration written back as JSON (to_json: every key, as parse_config reads it) and the
// discretised models (models_json); the parsing is in config.cpp and the sections' files
// (config_sections.hpp).
#include <nlohmann/json.hpp>

#include "config/config.hpp"
#include "config/config_sections.hpp"

namespace jaia_aie {

namespace {

using json = nlohmann::json;
using namespace config_sections;  // the sections' writers (config_sections.hpp)

json channel_json(const ChannelConfig& c) {
  const bool surge = c.channel == Channel::kSurge;
  json out;
  out["model"] = model_json(c);
  out["noise"] = noise_json(c);
  out["aie"] = aie_json(c);
  out["kf"] = config_parameters::parameters_json(kf_parameters(), c.kf);
  out["augkf"] = config_parameters::parameters_json(augkf_parameters(), c.augkf);
  if (surge) out["measurement"] = configured_surge_measurement_name(c);
  return out;
}

/// The members of `changed` (an object) that differ from `base`'s, recursing into objects.
json object_difference(const json& base, const json& changed) {
  json out = json::object();
  for (const auto& item : changed.items()) {
    const auto in_base = base.find(item.key());
    if (in_base == base.end()) {
      out[item.key()] = item.value();
    } else if (item.value().is_object() && in_base->is_object() && !item.value().empty()) {
      json inner = object_difference(*in_base, item.value());
      if (!inner.empty()) out[item.key()] = std::move(inner);
    } else if (*in_base != item.value()) {
      out[item.key()] = item.value();
    }
  }
  return out;
}

}  // namespace

json config_difference(const Config& base, const Config& changed) {
  return object_difference(to_json(base), to_json(changed));
}

json to_json(const Config& config) {
  json out;
  root_json(config, out);
  out["hdf5"] = hdf5_json(config.hdf5);
  out["ulog"] = ulog_json(config.ulog);
  out["dataflash"] = dataflash_json(config.dataflash);
  out["surge"] = channel_json(config.surge);
  out["heading"] = channel_json(config.heading);
  out["navigation"] = navigation_json(config.navigation);
  return out;
}

json models_json(const Config& config) {
  json out;
  for (const ChannelConfig* c : {&config.surge, &config.heading}) {
    const IncrementModel<double> model = c->make_model(config.step_s);
    json A = json::array();
    for (int i = 0; i < 3; ++i) A.push_back({model.A()(i, 0), model.A()(i, 1), model.A()(i, 2)});
    out[channel_name(c->channel)] = {
        {"A", A},
        {"B", {model.B()(0), model.B()(1), model.B()(2)}},
        {"C", {model.C()(0), model.C()(1), model.C()(2)}},
        {"a", model.a()},
        {"b", model.b()},
        {"gain", model.gain()},
        {"step_s", config.step_s},
    };
  }
  return out;
}

}  // namespace jaia_aie
