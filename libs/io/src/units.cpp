#include "soilbin/io/units.h"

#include <array>

#include "soilbin/core/strings.h"

namespace soilbin::io {
namespace {

struct UnitEntry {
  const char* symbol;
  Quantity quantity;
  double to_si;
};

constexpr double kStandardGravity = 9.80665;                   // m/s^2, exact by definition.
constexpr double kPoundMass = 0.45359237;                      // kg, exact by definition.
constexpr double kPoundForce = kPoundMass * kStandardGravity;  // 4.4482216152605 N.

constexpr std::array<UnitEntry, 27> kUnits = {{
    {"N", Quantity::kForce, 1.0},
    {"kN", Quantity::kForce, 1000.0},
    {"daN", Quantity::kForce, 10.0},
    {"mN", Quantity::kForce, 1e-3},
    {"kgf", Quantity::kForce, kStandardGravity},
    {"kp", Quantity::kForce, kStandardGravity},
    {"lbf", Quantity::kForce, kPoundForce},
    {"s", Quantity::kTime, 1.0},
    {"ms", Quantity::kTime, 1e-3},
    {"us", Quantity::kTime, 1e-6},
    {"min", Quantity::kTime, 60.0},
    {"h", Quantity::kTime, 3600.0},
    {"m", Quantity::kLength, 1.0},
    {"cm", Quantity::kLength, 1e-2},
    {"mm", Quantity::kLength, 1e-3},
    {"in", Quantity::kLength, 0.0254},
    {"V", Quantity::kVoltage, 1.0},
    {"mV", Quantity::kVoltage, 1e-3},
    {"mV/V", Quantity::kDimensionless, 1.0},
    {"m/s", Quantity::kSpeed, 1.0},
    {"mm/s", Quantity::kSpeed, 1e-3},
    {"km/h", Quantity::kSpeed, 1.0 / 3.6},
    {"-", Quantity::kDimensionless, 1.0},
    {"", Quantity::kDimensionless, 1.0},
    {"%", Quantity::kDimensionless, 0.01},
    {"Hz", Quantity::kDimensionless, 1.0},
    {"ue", Quantity::kDimensionless, 1e-6},
}};

}  // namespace

const char* ToString(Quantity q) {
  switch (q) {
    case Quantity::kForce:
      return "force";
    case Quantity::kTime:
      return "time";
    case Quantity::kLength:
      return "length";
    case Quantity::kVoltage:
      return "voltage";
    case Quantity::kSpeed:
      return "speed";
    case Quantity::kDimensionless:
      return "dimensionless";
  }
  return "dimensionless";
}

std::optional<Quantity> QuantityFromString(std::string_view s) {
  for (Quantity q : {Quantity::kForce, Quantity::kTime, Quantity::kLength, Quantity::kVoltage,
                     Quantity::kSpeed, Quantity::kDimensionless}) {
    if (s == ToString(q)) return q;
  }
  return std::nullopt;
}

std::optional<Unit> ParseUnit(std::string_view symbol) {
  symbol = Trim(symbol);
  for (const auto& e : kUnits) {
    if (symbol == e.symbol) return Unit{std::string(symbol), e.quantity, e.to_si};
  }
  return std::nullopt;
}

std::string KnownForceUnits() {
  std::string out;
  for (const auto& e : kUnits) {
    if (e.quantity != Quantity::kForce) continue;
    if (!out.empty()) out += ", ";
    out += e.symbol;
  }
  return out;
}

}  // namespace soilbin::io
