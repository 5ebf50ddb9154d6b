// The increment filters of the header library as Python classes with the C++ names: built from
// a configuration (the replay's construction, replay/pipeline.cpp) or a preset, step() as in
// C++, the accessors as properties, and run() looping in C++ with the GIL released.
#include <nanobind/eigen/dense.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <stdexcept>
#include <string>

#include "bindings.hpp"
#include "common/errors.hpp"
#include "jaia_aie/adaptive_input_estimator.hpp"
#include "jaia_aie/augmented_kalman_filter.hpp"
#include "jaia_aie/kalman_filter.hpp"
#include "jaia_aie/presets.hpp"

namespace jaia_aie::python {

namespace {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;

/// One channel's model and settings, from a configuration or a preset.
struct ChannelSetup {
  IncrementModel<double> model;
  NoiseSettings<double> noise;
  AieSettings<double> aie;
  AugmentedKfSettings<double> augkf;
  double nominal_input;
  std::string channel;
};

ChannelSetup from_config(nb::handle config_object, const std::string& channel) {
  const Config config = to_config(config_object);
  const ChannelConfig c = channel_config(config, parse_channel(channel));
  return {c.make_model(config.step_s), c.noise, c.aie, c.augkf, c.kf.nominal_input, channel};
}

ChannelSetup from_preset(const std::string& channel, double step_s) {
  const ChannelPreset<double> p =
      parse_channel(channel) == Channel::kSurge ? surge_preset<double>() : heading_preset<double>();
  return {p.model(step_s), p.noise, p.aie, p.augkf, p.nominal_input, channel};
}

/// The filter's own check, reported as the replay reports it.
template <class Make>
auto construct(const ChannelSetup& s, Make make) {
  try {
    return make(s);
  } catch (const std::invalid_argument& error) {
    throw InputError("configuration, channel '" + s.channel + "': " + error.what());
  }
}

nb::dict model_dict(const IncrementModel<double>& model) {
  nb::dict d;
  d["A"] = Matrix3(model.A());
  d["B"] = Vector3(model.B());
  d["C"] = Eigen::RowVector3d(model.C());
  d["gain"] = model.gain();
  d["step_s"] = model.step_s();
  return d;
}

const char* const kConfigDoc =
    "config: None (the defaults), a dict with the keys of the JSON configuration, a path to a "
    "JSON file or a jaia_aie.Config; channel: 'surge' or 'heading'.";

// ---- AdaptiveInputEstimator ----

struct AieRun {
  explicit AieRun(std::size_t n) : output(n), input(n), innovation(n), status(n) {}
  Buffer<double> output, input, innovation;
  Buffer<std::uint32_t> status;
  std::vector<double> coefficients;
};

AieRun run_aie(RuntimeAie& aie, const double* y, std::size_t n, bool coefficients) {
  AieRun r(n);
  const auto theta = static_cast<std::size_t>(aie.theta_size());
  if (coefficients) r.coefficients.resize(n * theta);
  run_in_blocks(&aie, n, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      r.status[k] = aie.step(y[k]).bits;
      r.output[k] = aie.output();
      r.input[k] = aie.input();
      r.innovation[k] = aie.innovation();
      if (coefficients)
        for (std::size_t i = 0; i < theta; ++i)
          r.coefficients[k * theta + i] = aie.coefficients()(static_cast<Eigen::Index>(i));
    }
  });
  return r;
}

void bind_aie(nb::module_& m) {
  auto make = [](const ChannelSetup& s) { return new RuntimeAie(s.model, s.noise, s.aie); };
  nb::class_<RuntimeAie>(m, "AdaptiveInputEstimator",
                         "The adaptive input estimator (RCIE feeding the increment Kalman "
                         "filter, docs/algorithm.md §4), orders from the configuration.")
      .def(nb::new_([make](nb::handle config, const std::string& channel) {
             return construct(from_config(config, channel), make);
           }),
           nb::arg("config").none() = nb::none(), nb::arg("channel") = "surge", kConfigDoc)
      .def_static(
          "preset",
          [make](const std::string& channel, double step_s) {
            return construct(from_preset(channel, step_s), make);
          },
          nb::arg("channel") = "surge", nb::arg("step_s") = kDefaultStepS,
          "The paper's configuration of the channel (jaia_aie/presets.hpp).")
      .def(
          "step",
          [](RuntimeAie& a, double y) {
            refuse_while_running(&a);
            return a.step(y).bits;
          },
          nb::arg("y"),
          "One step with the measured increment y (NaN: no measurement); returns the status "
          "bits (jaia_aie.Status).")
      .def(
          "run",
          [](RuntimeAie& a, InputArray y, bool coefficients) {
            const std::size_t n = y.shape(0);
            AieRun r = run_aie(a, y.data(), n, coefficients);
            nb::dict d;
            d["output"] = to_numpy(std::move(r.output));
            d["input"] = to_numpy(std::move(r.input));
            d["innovation"] = to_numpy(std::move(r.innovation));
            d["status"] = to_numpy(std::move(r.status));
            if (coefficients)
              d["coefficients"] = to_numpy_2d(std::move(r.coefficients), n,
                                              static_cast<std::size_t>(a.theta_size()));
            return d;
          },
          nb::arg("measurements"), nb::arg("coefficients") = false,
          "step() over every measurement, continuing from the current state, in C++ without "
          "the GIL. Returns {'output', 'input', 'innovation', 'status'} arrays (and "
          "'coefficients', steps x theta_size, when asked).")
      .def(
          "reset",
          [](RuntimeAie& a) {
            refuse_while_running(&a);
            a.reset();
          },
          "Back to the state right after construction.")
      .def_prop_ro("output", &RuntimeAie::output, "ŷ_k, the filtered increment")
      .def_prop_ro("input", &RuntimeAie::input, "û_k, the estimated input")
      .def_prop_ro("innovation", &RuntimeAie::innovation, "z_k = C x_k - y_k")
      .def_prop_ro("innovation_variance", &RuntimeAie::innovation_variance)
      .def_prop_ro(
          "coefficients", [](const RuntimeAie& a) { return Eigen::VectorXd(a.coefficients()); },
          "θ_{k+1}")
      .def_prop_ro("coefficient_covariance",
                   [](const RuntimeAie& a) { return Eigen::MatrixXd(a.coefficient_covariance()); })
      .def_prop_ro("state", &RuntimeAie::state, "xda_k in model coordinates [p, v, p_prev]")
      .def_prop_ro("covariance", &RuntimeAie::covariance)
      .def_prop_ro("forecast", &RuntimeAie::forecast, "x_{k+1} in model coordinates")
      .def_prop_ro("markov_parameters",
                   [](const RuntimeAie& a) { return Eigen::VectorXd(a.markov_parameters()); })
      .def_prop_ro("regressor",
                   [](const RuntimeAie& a) { return Eigen::RowVectorXd(a.regressor()); })
      .def_prop_ro("filtered_regressor",
                   [](const RuntimeAie& a) { return Eigen::RowVectorXd(a.filtered_regressor()); })
      .def_prop_ro("filtered_input", &RuntimeAie::filtered_input)
      .def_prop_ro("ne", &RuntimeAie::ne)
      .def_prop_ro("nf", &RuntimeAie::nf)
      .def_prop_ro("theta_size", &RuntimeAie::theta_size)
      .def_prop_ro("steps", &RuntimeAie::steps)
      .def_prop_ro(
          "model", [](const RuntimeAie& a) { return model_dict(a.model()); },
          "{'A', 'B', 'C', 'gain', 'step_s'} of the discrete increment model");
}

// ---- KalmanFilter (known input) ----

/// The KF with the configuration's nominal input (kf.nominal_input) kept beside it.
struct PyKalmanFilter {
  KalmanFilter<double> filter;
  double nominal_input;
};

/// `input(k)` is the input of step k: one loop per kind of input, so that a constant one is
/// seen as loop-invariant.
template <class Input>
void run_kf_loop(PyKalmanFilter& f, const double* y, Input input, std::size_t n,
                 Buffer<double>& output, Buffer<double>& innovation,
                 Buffer<std::uint32_t>& status) {
  run_in_blocks(&f, n, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      status[k] = f.filter.step(y[k], input(k)).bits;
      output[k] = f.filter.output();
      innovation[k] = f.filter.innovation();
    }
  });
}

nb::dict run_kf(PyKalmanFilter& f, const double* y, const double* u, double u_constant,
                std::size_t n) {
  Buffer<double> output(n), innovation(n);
  Buffer<std::uint32_t> status(n);
  if (u != nullptr)
    run_kf_loop(
        f, y, [u](std::size_t k) { return u[k]; }, n, output, innovation, status);
  else
    run_kf_loop(
        f, y, [u_constant](std::size_t) { return u_constant; }, n, output, innovation, status);
  nb::dict d;
  d["output"] = to_numpy(std::move(output));
  d["innovation"] = to_numpy(std::move(innovation));
  d["status"] = to_numpy(std::move(status));
  return d;
}

void bind_kf(nb::module_& m) {
  auto make = [](const ChannelSetup& s) {
    return new PyKalmanFilter{KalmanFilter<double>(s.model, s.noise), s.nominal_input};
  };
  nb::class_<PyKalmanFilter>(m, "KalmanFilter",
                             "The increment Kalman filter with a known input (the paper's "
                             "baseline, docs/algorithm.md §3).")
      .def(nb::new_([make](nb::handle config, const std::string& channel) {
             return construct(from_config(config, channel), make);
           }),
           nb::arg("config").none() = nb::none(), nb::arg("channel") = "surge", kConfigDoc)
      .def_static(
          "preset",
          [make](const std::string& channel, double step_s) {
            return construct(from_preset(channel, step_s), make);
          },
          nb::arg("channel") = "surge", nb::arg("step_s") = kDefaultStepS)
      .def(
          "step",
          [](PyKalmanFilter& f, double y, double u) {
            refuse_while_running(&f);
            return f.filter.step(y, u).bits;
          },
          nb::arg("y"), nb::arg("u"),
          "Assimilate y_k (NaN: no measurement), forecast with input u_k; returns status bits.")
      .def(
          "run",
          [](PyKalmanFilter& f, InputArray y, InputArray u) {
            if (u.shape(0) != y.shape(0))
              throw std::invalid_argument("run: measurements and inputs differ in length");
            return run_kf(f, y.data(), u.data(), 0.0, y.shape(0));
          },
          nb::arg("measurements"), nb::arg("inputs"))
      .def(
          "run",
          [](PyKalmanFilter& f, InputArray y, std::optional<double> u) {
            return run_kf(f, y.data(), nullptr, u.value_or(f.nominal_input), y.shape(0));
          },
          nb::arg("measurements"), nb::arg("inputs").none() = nb::none(),
          "step() over every measurement with one input per step, or a constant input (default: "
          "nominal_input), without the GIL. Returns {'output', 'innovation', 'status'}.")
      .def("reset",
           [](PyKalmanFilter& f) {
             refuse_while_running(&f);
             f.filter.reset();
           })
      .def_prop_ro(
          "nominal_input", [](const PyKalmanFilter& f) { return f.nominal_input; },
          "kf.nominal_input of the configuration (the paper's u = 1)")
      .def_prop_ro("output", [](const PyKalmanFilter& f) { return f.filter.output(); })
      .def_prop_ro("state", [](const PyKalmanFilter& f) { return f.filter.state(); })
      .def_prop_ro("covariance", [](const PyKalmanFilter& f) { return f.filter.covariance(); })
      .def_prop_ro("forecast", [](const PyKalmanFilter& f) { return f.filter.forecast(); })
      .def_prop_ro("forecast_covariance",
                   [](const PyKalmanFilter& f) { return f.filter.forecast_covariance(); })
      .def_prop_ro("kalman_gain", [](const PyKalmanFilter& f) { return f.filter.kalman_gain(); })
      .def_prop_ro("innovation", [](const PyKalmanFilter& f) { return f.filter.innovation(); })
      .def_prop_ro("innovation_variance",
                   [](const PyKalmanFilter& f) { return f.filter.innovation_variance(); })
      .def_prop_ro("steps", [](const PyKalmanFilter& f) { return f.filter.steps(); })
      .def_prop_ro("model", [](const PyKalmanFilter& f) { return model_dict(f.filter.model()); });
}

// ---- AugmentedKalmanFilter (random-walk input) ----

using AugKf = AugmentedKalmanFilter<double>;

void bind_augkf(nb::module_& m) {
  auto make = [](const ChannelSetup& s) { return new AugKf(s.model, s.noise, s.augkf); };
  nb::class_<AugKf>(m, "AugmentedKalmanFilter",
                    "The Kalman filter with a random-walk input state (the paper's second "
                    "baseline).")
      .def(nb::new_([make](nb::handle config, const std::string& channel) {
             return construct(from_config(config, channel), make);
           }),
           nb::arg("config").none() = nb::none(), nb::arg("channel") = "surge", kConfigDoc)
      .def_static(
          "preset",
          [make](const std::string& channel, double step_s) {
            return construct(from_preset(channel, step_s), make);
          },
          nb::arg("channel") = "surge", nb::arg("step_s") = kDefaultStepS)
      .def(
          "step",
          [](AugKf& f, double y) {
            refuse_while_running(&f);
            return f.step(y).bits;
          },
          nb::arg("y"))
      .def(
          "run",
          [](AugKf& f, InputArray y) {
            const std::size_t n = y.shape(0);
            Buffer<double> output(n), input(n), innovation(n);
            Buffer<std::uint32_t> status(n);
            const double* data = y.data();
            run_in_blocks(&f, n, [&](std::size_t begin, std::size_t end) {
              for (std::size_t k = begin; k < end; ++k) {
                status[k] = f.step(data[k]).bits;
                output[k] = f.output();
                input[k] = f.input();
                innovation[k] = f.innovation();
              }
            });
            nb::dict d;
            d["output"] = to_numpy(std::move(output));
            d["input"] = to_numpy(std::move(input));
            d["innovation"] = to_numpy(std::move(innovation));
            d["status"] = to_numpy(std::move(status));
            return d;
          },
          nb::arg("measurements"),
          "step() over every measurement without the GIL. Returns {'output', 'input', "
          "'innovation', 'status'}.")
      .def("reset",
           [](AugKf& f) {
             refuse_while_running(&f);
             f.reset();
           })
      .def_prop_ro("output", &AugKf::output)
      .def_prop_ro("input", &AugKf::input)
      .def_prop_ro("input_variance", &AugKf::input_variance)
      .def_prop_ro("innovation", &AugKf::innovation)
      .def_prop_ro("innovation_variance", &AugKf::innovation_variance)
      .def_prop_ro("state", &AugKf::state)
      .def_prop_ro("steps", &AugKf::steps);
}

}  // namespace

void bind_filters(nb::module_& m) {
  bind_aie(m);
  bind_kf(m);
  bind_augkf(m);
}

}  // namespace jaia_aie::python
