#pragma once
// One home for the name of each estimator as the user reads and writes it: configuration values
// (navigation.input_source), JSON keys of summary.json and tune's report, estimates.csv's column
// groups and the Python API. Replay's Estimator (src/replay/evaluation.hpp) is the one enum of a
// channel's filters, for replay, evaluate and tune alike; the library's InputSource says where the
// navigation filter's input comes from (a filter's estimate, the nominal input or none). Their
// names all come from here.
#include <optional>
#include <string>
#include <string_view>

#include "jaia_aie/navigation_settings.hpp"

namespace jaia_aie::filter_names {

inline constexpr const char* kMeasured = "meas";  // the measurement itself, not a filter
inline constexpr const char* kAie = "aie";
inline constexpr const char* kKf = "kf";
inline constexpr const char* kAugkf = "augkf";
inline constexpr const char* kNominal = "nominal";  // an input source only: the nominal input
inline constexpr const char* kNone = "none";        // an input source only: no input term

/// The input sources in the order listed to a user; the names are input_source_name's.
inline constexpr InputSource kInputSources[] = {InputSource::kAie, InputSource::kAugkf,
                                                InputSource::kNominal, InputSource::kNone};

/// The choices as an error message lists them, with the given quote: "aie", "augkf", ...
inline std::string input_source_choices(char quote) {
  const std::string q(1, quote);
  return q + kAie + q + ", " + q + kAugkf + q + ", " + q + kNominal + q + " or " + q + kNone + q;
}

}  // namespace jaia_aie::filter_names

namespace jaia_aie {

inline const char* input_source_name(InputSource source) noexcept {
  switch (source) {
    case InputSource::kAugkf:
      return filter_names::kAugkf;
    case InputSource::kNominal:
      return filter_names::kNominal;
    case InputSource::kNone:
      return filter_names::kNone;
    case InputSource::kAie:
      break;
  }
  return filter_names::kAie;
}

/// The input source of that name, or none.
inline std::optional<InputSource> parse_input_source_name(std::string_view name) noexcept {
  for (const InputSource source : filter_names::kInputSources)
    if (name == input_source_name(source)) return source;
  return std::nullopt;
}

}  // namespace jaia_aie
