// Physical units found in data-acquisition headers ("Draft Fx (kN)"), and their conversion to SI.
//
// A unit string is parsed case-sensitively after trimming (SI prefixes are case-significant: "mN"
// is millinewton, "MN" meganewton). Forces are converted to newtons with exact factors:
//   1 kN = 1000 N, 1 daN = 10 N, 1 mN = 1e-3 N,
//   1 kgf = 9.80665 N (standard gravity), 1 lbf = 4.4482216152605 N (0.45359237 kg x g0).
// Times convert to seconds (s, ms, us, min, h). Other quantities (length, voltage, speed,
// dimensionless) are recognised so that a header can be classified, but are never converted.
#ifndef SOILBIN_IO_UNITS_H_
#define SOILBIN_IO_UNITS_H_

#include <optional>
#include <string>
#include <string_view>

namespace soilbin::io {

enum class Quantity { kForce, kTime, kLength, kVoltage, kSpeed, kDimensionless };

const char* ToString(Quantity q);
std::optional<Quantity> QuantityFromString(std::string_view s);

struct Unit {
  std::string symbol;  // As written in the header, trimmed ("kN").
  Quantity quantity = Quantity::kDimensionless;
  double to_si = 1.0;  // value_si = value * to_si (N for forces, s for times).
};

// The unit for `symbol`, or std::nullopt when it is not known. "" and "-" are dimensionless.
std::optional<Unit> ParseUnit(std::string_view symbol);

// The known force units, for messages: "N, kN, daN, mN, kgf, lbf".
std::string KnownForceUnits();

}  // namespace soilbin::io

#endif  // SOILBIN_IO_UNITS_H_
