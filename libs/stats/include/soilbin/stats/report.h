// Plain-text renderings of designs, fits and optimisations: CSV for machines (every number in the
// shortest form that reads back exactly, LF line ends, a header row) and a fixed-width text report
// for people. The tools (soilbin-doe, soilbin-optimize) write these with WriteFileAtomically; the
// column meanings are in data_schema/doe_*.json and optimize_*.json.
#ifndef SOILBIN_STATS_REPORT_H_
#define SOILBIN_STATS_REPORT_H_

#include <string>
#include <vector>

#include "soilbin/stats/design.h"
#include "soilbin/stats/optimize.h"
#include "soilbin/stats/response_surface.h"

namespace soilbin::stats {

// std_order,run_order,point_type,<factor>...,<factor>_coded...
std::string FormatDesignCsv(const Design& design);

// term,estimate,std_error,t_value,p_value (coded units).
std::string FormatCoefficientsCsv(const ResponseSurface& fit);
// source,df,sum_sq,mean_sq,f_value,p_value; partial (type III) with lack of fit when
// `sequential` is false, else sequential (type I) as R's anova().
std::string FormatAnovaCsv(const ResponseSurface& fit, bool sequential);
// run,<factor>...,observed,fitted,residual,leverage (observed = fitted + residual).
std::string FormatFittedCsv(const ResponseSurface& fit, const Eigen::MatrixXd& natural);
// <factor x>,<factor y>,predicted,std_error on the grid (row-major, x fastest).
std::string FormatSurfaceGridCsv(const ResponseSurface& fit, const SurfaceGrid& grid);
// A Design-Expert-like text report: ANOVA, fit statistics, coded equation, stationary point.
std::string FormatFitReport(const ResponseSurface& fit);

// <factor>...,<response>...,d_<response>...,D ; one row per point.
std::string FormatDesirabilityPointsCsv(const std::vector<const ResponseSurface*>& surfaces,
                                        const std::vector<DesirabilityPoint>& points);

}  // namespace soilbin::stats

#endif  // SOILBIN_STATS_REPORT_H_
