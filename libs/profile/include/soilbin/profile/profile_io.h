// Reading and writing digitised profiles.
//
// Two input formats:
//  - a plain CSV with a header naming the columns `x_mm` and `z_mm` (other columns ignored,
//    '#' comment lines allowed), x lateral and z up in millimetres, ordered left to right;
//  - ImageJ's "Save As > XY Coordinates" export of a line or polygon selection: one point per
//    line, X and Y separated by a tab (a comma, a space, or a leading index column and a header
//    line, as written by ImageJ's results tables, are accepted too). The values are pixels when
//    the image was not calibrated, otherwise calibrated units; image Y grows downwards.
//    Conversion: x_mm = X * mm_per_unit, z_mm = -Y * mm_per_unit (y_down) or +Y * mm_per_unit.
//    A polygon traced right to left is reversed so the profile runs left to right.
#ifndef SOILBIN_PROFILE_PROFILE_IO_H_
#define SOILBIN_PROFILE_PROFILE_IO_H_

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/profile/rupture.h"

namespace soilbin::profile {

Result<std::vector<ProfilePoint>> ParseProfileCsv(std::string_view text, const std::string& source);
Result<std::vector<ProfilePoint>> ReadProfileCsv(const std::filesystem::path& path);

struct ImageJOptions {
  // Millimetres per file unit: the pixel size in mm for pixel coordinates, 1 for coordinates
  // calibrated in mm, 10 for cm.
  double mm_per_unit = 1.0;
  bool y_down = true;  // ImageJ's default; false when "Invert Y coordinates" was set.

  bool IsValid(std::string* error) const;
};

Result<std::vector<ProfilePoint>> ParseImageJCoordinates(std::string_view text,
                                                         const std::string& source,
                                                         const ImageJOptions& options);
Result<std::vector<ProfilePoint>> ReadImageJCoordinates(const std::filesystem::path& path,
                                                        const ImageJOptions& options);

// "x_mm,z_mm\n" then one round-trip-exact row per point.
std::string FormatProfileCsv(const std::vector<ProfilePoint>& points);

}  // namespace soilbin::profile

#endif  // SOILBIN_PROFILE_PROFILE_IO_H_
