// Figures of one soil-bin run (like the article's Figures 7 and 8).
#ifndef SOILBIN_SOIL_BIN_SRC_FIGURES_H_
#define SOILBIN_SOIL_BIN_SRC_FIGURES_H_

#include <filesystem>
#include <string>
#include <vector>

#include "soilbin/dem/simulation.h"
#include "soilbin/profile/rupture.h"
#include "soilbin/soil_bin/soil_bin.h"

namespace soilbin::soil_bin {

// velocity_views.{png,svg}: top (x-y) and side (x-z, particles within the middle third of the
// width) views coloured by speed classes; energy.{png,svg}: kinetic against potential energy
// change and both against time; forces.{png,svg}: the traces with the steady window.
Result<std::vector<std::filesystem::path>> DrawBinFigures(
    const dem::Simulation& sim, const BinSettings& s, const BedSummary& bed,
    const ForceTrace& trace, const std::string& energy_csv,
    const std::vector<profile::ProfilePoint>& profile, const BinRunSummary& sum,
    const std::filesystem::path& out_dir);

}  // namespace soilbin::soil_bin

#endif  // SOILBIN_SOIL_BIN_SRC_FIGURES_H_
