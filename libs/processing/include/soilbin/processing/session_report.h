// The session report: one self-contained HTML file (libs/report) with the session's metadata, the
// problems list, the condition table (mean, SD, n per response), the replicate scatter, every
// run's draft trace with its steady window, and thumbnails of the frame overlays. Figures are
// inline SVG from libs/figure (gnuplot); thumbnails are JPEG data: URIs. Opens offline.
#ifndef SOILBIN_PROCESSING_SESSION_REPORT_H_
#define SOILBIN_PROCESSING_SESSION_REPORT_H_

#include <string>

#include "soilbin/processing/session_processing.h"

namespace soilbin::processing {

// The HTML text. Reads the SVG figures named in `summary` from summary.out_dir.
std::string RenderSessionReport(const SessionSummary& summary, const ProcessOptions& options);

}  // namespace soilbin::processing

#endif  // SOILBIN_PROCESSING_SESSION_REPORT_H_
