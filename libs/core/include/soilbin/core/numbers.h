// Numeric constants shared by the libraries, so that no file defines its own copy (one
// definition of each; a unity build, which compiles several files as one, sees no duplicates).
#ifndef SOILBIN_CORE_NUMBERS_H_
#define SOILBIN_CORE_NUMBERS_H_

#include <limits>
#include <numbers>

namespace soilbin {

// "No value": a missing or undefined number (an empty CSV cell, a statistic of too few values).
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Radians per degree and degrees per radian (angles given in degrees, trigonometry in radians).
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

}  // namespace soilbin

#endif  // SOILBIN_CORE_NUMBERS_H_
