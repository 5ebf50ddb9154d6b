// The navigation filter (jaia_aie/navigation_filter.hpp) as the Python classes NavigationFilter
// and its subclass NavigationFilterWithCompassBias (compass_bias on): settings are the documented
// defaults for an input source, with overrides from a dict whose keys are the C++ field names; the
// event-driven methods as in C++, and run() over a table of events in C++ without the GIL.
#include <nanobind/eigen/dense.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "bindings.hpp"
#include "common/filter_names.hpp"
#include "jaia_aie/navigation_filter.hpp"

namespace jaia_aie::python {

namespace {

using Settings = NavigationSettings<double>;

InputSource parse_source(const std::string& name) {
  if (const auto source = parse_input_source_name(name)) return *source;
  throw std::invalid_argument("input_source: expected " + filter_names::input_source_choices('\'') +
                              ", got '" + name + "'");
}

using Setter = std::function<void(nb::handle value, const std::string& key)>;

Setter number(double& field) {
  return [&field](nb::handle v, const std::string&) { field = nb::cast<double>(v); };
}
Setter integer(int& field) {
  return [&field](nb::handle v, const std::string&) { field = nb::cast<int>(v); };
}

void apply(const std::map<std::string, Setter>& fields, nb::handle overrides,
           const std::string& where);

Setter group(std::map<std::string, Setter> fields) {
  return [fields = std::move(fields)](nb::handle v, const std::string& key) {
    apply(fields, v, key + ".");
  };
}

void apply(const std::map<std::string, Setter>& fields, nb::handle overrides,
           const std::string& where) {
  if (!nb::isinstance<nb::dict>(overrides))
    throw std::invalid_argument("navigation settings '" + where + "': expected a dict");
  for (auto [key, value] : nb::borrow<nb::dict>(overrides)) {
    const std::string name = nb::cast<std::string>(key);
    const auto field = fields.find(name);
    if (field == fields.end())
      throw std::invalid_argument("navigation settings: unknown key '" + where + name + "'");
    field->second(value, where + name);
  }
}

Setter boolean(bool& field) {
  return [&field](nb::handle v, const std::string&) { field = nb::cast<bool>(v); };
}

Setter state_vector(Settings::StateVector& field) {
  return [&field](nb::handle v, const std::string& key) {
    const auto values = nb::cast<std::vector<double>>(v);
    if (values.size() > static_cast<std::size_t>(kNavMaxStates))
      throw std::invalid_argument("navigation settings '" + key + "': at most " +
                                  std::to_string(kNavMaxStates) + " numbers");
    for (std::size_t i = 0; i < values.size(); ++i) field(static_cast<Eigen::Index>(i)) = values[i];
  };
}

Setter channel(NavigationChannel<double>& c) {
  return group({{"a", number(c.a)},
                {"b", number(c.b)},
                {"gain", number(c.gain)},
                {"process_noise", number(c.process_noise)},
                {"source", [&c](nb::handle v, const std::string&) {
                   c.source = parse_source(nb::cast<std::string>(v));
                 }}});
}

Setter gate(MeasurementGate<double>& g) {
  return group({{"threshold", number(g.threshold)},
                {"reset_rejections", integer(g.reset_rejections)},
                {"reset_seconds", number(g.reset_seconds)}});
}

Settings make_settings(const std::string& input_source, nb::handle overrides) {
  Settings s = default_navigation_settings<double>(parse_source(input_source));
  if (overrides.is_none()) return s;
  const std::map<std::string, Setter> fields = {
      {"speed", channel(s.speed)},
      {"yaw", channel(s.yaw)},
      {"heading_noise", number(s.heading_noise)},
      {"current_noise", number(s.current_noise)},
      {"sway_noise", number(s.sway_noise)},
      {"compass_bias_noise", number(s.compass_bias_noise)},
      {"gps_bias", boolean(s.gps_bias)},
      {"gps_bias_sd", number(s.gps_bias_sd)},
      {"gps_bias_time_constant", number(s.gps_bias_time_constant)},
      {"compass_bias", boolean(s.compass_bias)},
      {"yaw_noise_schedule",
       group({{"enabled", boolean(s.yaw_noise_schedule.enabled)},
              {"quiet_noise", number(s.yaw_noise_schedule.quiet_noise)},
              {"full_noise", number(s.yaw_noise_schedule.full_noise)},
              {"full_command", number(s.yaw_noise_schedule.full_command)},
              {"compass_window", number(s.yaw_noise_schedule.compass_window)},
              {"compass_full_nis", number(s.yaw_noise_schedule.compass_full_nis)},
              {"compass_quiet_fraction", number(s.yaw_noise_schedule.compass_quiet_fraction)}})},
      {"speed_noise_schedule", group({{"enabled", boolean(s.speed_noise_schedule.enabled)},
                                      {"full_noise", number(s.speed_noise_schedule.full_noise)},
                                      {"full_change", number(s.speed_noise_schedule.full_change)},
                                      {"window", number(s.speed_noise_schedule.window)}})},
      {"x0", state_vector(s.x0)},
      {"P0_diagonal", state_vector(s.P0_diagonal)},
      {"gps", gate(s.gps)},
      {"heading", gate(s.heading)},
      {"sog", gate(s.sog)},
      {"cog", gate(s.cog)},
      {"min_sog_speed", number(s.min_sog_speed)},
      {"min_course_speed", number(s.min_course_speed)},
      {"velocity_significance", number(s.velocity_significance)},
      {"compass_stuck_seconds", number(s.compass_stuck_seconds)},
      {"max_substep_s", number(s.max_substep_s)},
      {"max_substeps", integer(s.max_substeps)}};
  apply(fields, overrides, "");
  return s;
}

NavigationSensor sensor(const std::string& name) {
  if (name == "gps") return kSensorGps;
  if (name == "heading") return kSensorHeading;
  if (name == "sog") return kSensorSog;
  if (name == "cog") return kSensorCog;
  throw std::invalid_argument("sensor: expected 'gps', 'heading', 'sog' or 'cog', got '" + name +
                              "'");
}

/// The events of run(): one row per time, NaN where a sensor has no sample (or no command).
struct Events {
  InputArray time, north, east, gps_variance, heading, heading_variance, sog, sog_variance, cog,
      cog_variance, speed_input, yaw_input;
  std::optional<InputArray> yaw_command, speed_command;
};

template <class Filter>
nb::dict run_events(Filter& f, const Events& e) {
  const std::size_t n = e.time.shape(0);
  for (const InputArray* a :
       {&e.north, &e.east, &e.gps_variance, &e.heading, &e.heading_variance, &e.sog,
        &e.sog_variance, &e.cog, &e.cog_variance, &e.speed_input, &e.yaw_input,
        e.yaw_command ? &*e.yaw_command : &e.time, e.speed_command ? &*e.speed_command : &e.time})
    if (a->shape(0) != n && a->shape(0) != 1)
      throw std::invalid_argument("run: every column needs one value per time (or one value)");
  auto at = [](const InputArray& a, std::size_t k) { return a.data()[a.shape(0) == 1 ? 0 : k]; };
  constexpr int kStates = Filter::kStates;
  std::vector<double> states(n * kStates), variances(n * kStates);
  std::vector<std::uint32_t> status(n);
  run_in_blocks(&f, n, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      std::uint32_t bits = 0;
      if (std::isfinite(at(e.speed_input, k)) && std::isfinite(at(e.yaw_input, k)))
        bits |= f.set_inputs(at(e.speed_input, k), at(e.yaw_input, k)).bits;
      if (e.yaw_command && std::isfinite(at(*e.yaw_command, k)))
        bits |= f.set_yaw_command(at(*e.yaw_command, k)).bits;
      if (e.speed_command && std::isfinite(at(*e.speed_command, k)))
        bits |= f.set_speed_command(at(*e.speed_command, k)).bits;
      bits |= f.predict_to(at(e.time, k)).bits;
      const double var = at(e.gps_variance, k);
      if (std::isfinite(at(e.north, k)))
        bits |= f.fuse_gps(at(e.north, k), at(e.east, k), var, var).bits;
      if (std::isfinite(at(e.heading, k)))
        bits |= f.fuse_heading(at(e.heading, k), at(e.heading_variance, k)).bits;
      if (std::isfinite(at(e.sog, k)))
        bits |= f.fuse_speed_over_ground(at(e.sog, k), at(e.sog_variance, k)).bits;
      if (std::isfinite(at(e.cog, k)))
        bits |= f.fuse_course_over_ground(at(e.cog, k), at(e.cog_variance, k)).bits;
      status[k] = bits;
      for (int i = 0; i < kStates; ++i) {
        states[k * kStates + i] = f.state()(i);
        variances[k * kStates + i] = f.covariance()(i, i);
      }
    }
  });
  nb::dict d;
  d["state"] = to_numpy_2d(std::move(states), n, kStates);
  d["variance"] = to_numpy_2d(std::move(variances), n, kStates);
  d["status"] = to_numpy(std::move(status));
  return d;
}

/// The state, the covariances and the per-sensor innovations, NIS and counts.
template <class Filter>
void bind_accessors(nb::class_<Filter>& cls) {
  cls.def_prop_ro("time", &Filter::time)
      .def_prop_ro("state", [](const Filter& f) { return f.state(); })
      .def_prop_ro("covariance", [](const Filter& f) { return f.covariance(); })
      .def_prop_ro("predicted_state", [](const Filter& f) { return f.predicted_state(); })
      .def_prop_ro("predicted_covariance", [](const Filter& f) { return f.predicted_covariance(); })
      .def_prop_ro("transition", [](const Filter& f) { return f.transition(); })
      .def_prop_ro("ground_velocity", [](const Filter& f) { return f.ground_velocity(); })
      .def(
          "innovation",
          [](const Filter& f, const std::string& s) { return f.innovation(sensor(s)); },
          nb::arg("sensor"))
      .def(
          "innovation_covariance",
          [](const Filter& f, const std::string& s) { return f.innovation_covariance(sensor(s)); },
          nb::arg("sensor"))
      .def(
          "nis", [](const Filter& f, const std::string& s) { return f.nis(sensor(s)); },
          nb::arg("sensor"))
      .def(
          "counts",
          [](const Filter& f, const std::string& s) {
            const NavigationSensorCounts& c = f.counts(sensor(s));
            nb::dict d;
            d["fused"] = c.fused;
            d["rejected"] = c.rejected;
            d["resets"] = c.resets;
            d["skipped"] = c.skipped;
            return d;
          },
          nb::arg("sensor"));
}

using Filter = NavigationFilter<double>;

/// The filter with the compass-bias state switched on: a distinct C++ type for its Python
/// subclass (the state has the same ten entries, docs/navigation.md).
struct NavigationFilterWithCompassBias : Filter {
  explicit NavigationFilterWithCompassBias(Settings s) : Filter(with_compass_bias(std::move(s))) {}
  static Settings with_compass_bias(Settings s) {
    s.compass_bias = true;
    return s;
  }
};

void bind_navigation_filter(nb::module_& m) {
  nb::class_<Filter> cls(m, "NavigationFilter",
                         "The event-driven navigation EKF (docs/navigation.md): position, heading, "
                         "speed through the water, yaw rate, current, the GPS bias (and the "
                         "compass bias).");
  cls.attr("STATES") = Filter::kStates;
  cls.def(nb::new_([](const std::string& input_source, nb::handle settings) {
            return new Filter(make_settings(input_source, settings));
          }),
          nb::arg("input_source") = input_source_name(kDefaultInputSource),
          nb::arg("settings").none() = nb::none(),
          "The documented defaults for the input source ('none', the default as in replay, or "
          "'aie', 'augkf', 'nominal'), "
          "with overrides from a dict keyed by the C++ field names (e.g. {'gps': "
          "{'threshold': 9.0}, 'max_substep_s': 0.1, 'gps_bias': False}).")
      .def("reset",
           [](Filter& f) {
             refuse_while_running(&f);
             f.reset();
           })
      .def(
          "set_inputs",
          [](Filter& f, double u_s, double u_h) {
            refuse_while_running(&f);
            return f.set_inputs(u_s, u_h).bits;
          },
          nb::arg("speed_input"), nb::arg("yaw_input"))
      .def(
          "set_yaw_command",
          [](Filter& f, double command) {
            refuse_while_running(&f);
            return f.set_yaw_command(command).bits;
          },
          nb::arg("command"),
          "The rudder command held over the following predictions, for the yaw-rate noise "
          "schedule ('yaw_noise_schedule' in the settings).")
      .def(
          "set_speed_command",
          [](Filter& f, double command) {
            refuse_while_running(&f);
            return f.set_speed_command(command).bits;
          },
          nb::arg("command"),
          "The throttle command from now on, for the speed-noise schedule "
          "('speed_noise_schedule' in the settings).")
      .def(
          "predict_to",
          [](Filter& f, double t) {
            refuse_while_running(&f);
            return f.predict_to(t).bits;
          },
          nb::arg("t"))
      .def(
          "fuse_gps",
          [](Filter& f, double n, double e, double vn, double ve) {
            refuse_while_running(&f);
            return f.fuse_gps(n, e, vn, ve).bits;
          },
          nb::arg("north"), nb::arg("east"), nb::arg("variance_north"), nb::arg("variance_east"))
      .def(
          "fuse_heading",
          [](Filter& f, double h, double v) {
            refuse_while_running(&f);
            return f.fuse_heading(h, v).bits;
          },
          nb::arg("heading"), nb::arg("variance"))
      .def(
          "fuse_speed_over_ground",
          [](Filter& f, double s, double v) {
            refuse_while_running(&f);
            return f.fuse_speed_over_ground(s, v).bits;
          },
          nb::arg("sog"), nb::arg("variance"))
      .def(
          "fuse_course_over_ground",
          [](Filter& f, double c, double v) {
            refuse_while_running(&f);
            return f.fuse_course_over_ground(c, v).bits;
          },
          nb::arg("cog"), nb::arg("variance"))
      .def(
          "run",
          [](Filter& f, InputArray time, InputArray north, InputArray east, InputArray gps_variance,
             InputArray heading, InputArray heading_variance, InputArray sog,
             InputArray sog_variance, InputArray cog, InputArray cog_variance,
             InputArray speed_input, InputArray yaw_input, std::optional<InputArray> yaw_command,
             std::optional<InputArray> speed_command) {
            return run_events(f, Events{time, north, east, gps_variance, heading, heading_variance,
                                        sog, sog_variance, cog, cog_variance, speed_input,
                                        yaw_input, yaw_command, speed_command});
          },
          nb::arg("time"), nb::arg("north"), nb::arg("east"), nb::arg("gps_variance"),
          nb::arg("heading"), nb::arg("heading_variance"), nb::arg("sog"), nb::arg("sog_variance"),
          nb::arg("cog"), nb::arg("cog_variance"), nb::arg("speed_input"), nb::arg("yaw_input"),
          nb::arg("yaw_command").none() = nb::none(), nb::arg("speed_command").none() = nb::none(),
          "Per row: set_inputs (if both finite), set_yaw_command and set_speed_command (each if "
          "given and finite), "
          "predict_to(time), then fuse each sensor whose "
          "value is finite (GPS with gps_variance on both axes). Returns {'state', 'variance' "
          "(the covariance's diagonal), 'status'} after each row.");
  bind_accessors(cls);
  nb::class_<NavigationFilterWithCompassBias, Filter>(
      m, "NavigationFilterWithCompassBias",
      "NavigationFilter with the compass-bias state switched on ('compass_bias': True).")
      .def(nb::new_([](const std::string& input_source, nb::handle settings) {
             return new NavigationFilterWithCompassBias(make_settings(input_source, settings));
           }),
           nb::arg("input_source") = input_source_name(kDefaultInputSource),
           nb::arg("settings").none() = nb::none());
}

}  // namespace

void bind_navigation(nb::module_& m) { bind_navigation_filter(m); }

}  // namespace jaia_aie::python
