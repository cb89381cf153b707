// Flag values for typed flags structs, set only when the flag is given:
//  - OptionalValue: `--rate-hz 200` overrides what a configuration file or the defaults say, its
//    absence leaves them (std::optional members: soilbin-draft's overrides of its configuration);
//  - ParsedValue: the text is converted by a FromString-style function (string -> Result<T>);
//    a conversion error is a usage error (exit 2) with that function's message.
//   desc.add_options()("rate-hz", cli::OptionalValue(&flags.rate_hz), "analysis rate (Hz)")
//       ("decimal", cli::ParsedValue(&flags.decimal, DecimalFromString), "auto, point, comma");
#ifndef SOILBIN_CLI_OPTIONAL_VALUE_H_
#define SOILBIN_CLI_OPTIONAL_VALUE_H_

#include <boost/program_options.hpp>
#include <optional>
#include <string>
#include <utility>

namespace soilbin::cli {

template <typename T>
boost::program_options::typed_value<T>* OptionalValue(std::optional<T>* target) {
  return boost::program_options::value<T>()->notifier([target](const T& v) { *target = v; });
}

// `target` is a T or a std::optional<T>; `parse` takes the flag's text and returns a Result that
// converts to it.
template <typename Target, typename Parse>
boost::program_options::typed_value<std::string>* ParsedValue(Target* target, Parse parse) {
  return boost::program_options::value<std::string>()->notifier(
      [target, parse](const std::string& text) {
        auto value = parse(text);
        if (!value.ok()) throw boost::program_options::error(value.status().message());
        *target = std::move(*value);
      });
}

}  // namespace soilbin::cli

#endif  // SOILBIN_CLI_OPTIONAL_VALUE_H_
