// The extension module jaia_aie._core: the configuration, the status bits, InputError, and the
// registration of the filters (filters.cpp, navigation.cpp), the commands (commands.cpp) and the
// geometry (geometry.cpp).
#include <nanobind/stl/string.h>

#include <stdexcept>

#include "bindings.hpp"
#include "common/errors.hpp"
#include "common/json_text.hpp"
#include "jaia_aie/status.hpp"
#include "replay/resolved_settings.hpp"

namespace jaia_aie::python {

Channel parse_channel(const std::string& name) {
  if (name == "surge") return Channel::kSurge;
  if (name == "heading") return Channel::kHeading;
  throw std::invalid_argument("channel: expected 'surge' or 'heading', got '" + name + "'");
}

ChannelConfig channel_config(const Config& config, Channel channel) {
  return resolve_settings(config).channel(channel);  // surge: V2 of its measurement
}

Config to_config(nb::handle config) {
  if (config.is_none()) return default_config();
  if (nb::isinstance<Config>(config)) return nb::cast<const Config&>(config);
  if (nb::isinstance<nb::dict>(config)) {
    // jaia_aie._config_json: numpy values become numbers, and a value JSON cannot hold is an
    // InputError naming its key.
    const std::string text =
        nb::cast<std::string>(nb::module_::import_("jaia_aie").attr("_config_json")(config));
    Config parsed = parse_config(parse_json_text(text, "<config>"), "<config>");
    parsed.files.push_back("<config>");
    return parsed;
  }
  const nb::object os = nb::module_::import_("os");
  if (nb::isinstance<nb::str>(config) || nb::hasattr(config, "__fspath__"))
    return load_config(nb::cast<std::string>(os.attr("fspath")(config)));
  throw nb::type_error("config: expected None, a dict, a path or a jaia_aie.Config");
}

void bind_config(nb::module_& m) {
  nb::class_<Config>(m, "Config",
                     "The JSON configuration (docs/configuration.md), parsed and validated.")
      .def(nb::new_([](nb::handle config) { return to_config(config); }), nb::arg("config").none(),
           "From None (defaults), a dict with the configuration's keys or a path to a JSON file.")
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& source) {
            return parse_config(parse_json_text(text, source), source);
          },
          nb::arg("text"), nb::arg("source") = "<config>",
          "Parses a JSON text; errors name source:line:column or the key.")
      .def(
          "to_json", [](const Config& c) { return dump_json(to_json(c), 2); },
          "The effective configuration, every key, as a JSON text (as summary.json's 'config').")
      .def(
          "models_json", [](const Config& c) { return dump_json(models_json(c), 2); },
          "The discrete models {surge: {A, B, C}, heading: ...} at step_s, as a JSON text.")
      .def_prop_ro("step_s", [](const Config& c) { return c.step_s; })
      .def_prop_ro("max_gap_s", [](const Config& c) { return c.max_gap_s; })
      .def("__repr__", [](const Config& c) {
        return "jaia_aie.Config(step_s=" + std::to_string(c.step_s) + ")";
      });
}

}  // namespace jaia_aie::python

NB_MODULE(_core, m) {
  namespace nb = nanobind;
  using namespace jaia_aie;
  m.doc() = "C++ core of jaia_aie (use the package jaia_aie, not this module).";
  m.attr("__version__") = JAIA_AIE_VERSION;  // project(VERSION) in CMakeLists.txt
  nb::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  // Registered after nb::exception's own translator, so tried first: a message naming a file or
  // a column that is not UTF-8 keeps its text (U+FFFD for each bad byte) instead of failing to
  // convert and surfacing as another error.
  nb::register_exception_translator(
      [](const std::exception_ptr& error, void* type) {
        try {
          std::rethrow_exception(error);
        } catch (const InputError& e) {
          const std::string what = e.what();
          PyObject* message =
              PyUnicode_DecodeUTF8(what.data(), static_cast<Py_ssize_t>(what.size()), "replace");
          PyErr_SetObject(static_cast<PyObject*>(type), message);
          Py_XDECREF(message);
        }
      },
      input_error.ptr());
  nb::dict bits;
  for (const auto& [bit, name] : kStatusBitNames) bits[name] = static_cast<std::uint32_t>(bit);
  m.attr("STATUS_BITS") = bits;
  python::bind_config(m);
  python::bind_filters(m);
  python::bind_navigation(m);
  python::bind_commands(m);
  python::bind_geometry(m);
  m.def("request_interrupt", &request_interrupt);  // batch's Ctrl-C (python/src/bindings.hpp)
}
