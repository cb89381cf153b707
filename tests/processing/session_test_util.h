// Helpers of the session-processing tests.
#ifndef SOILBIN_TESTS_PROCESSING_SESSION_TEST_UTIL_H_
#define SOILBIN_TESTS_PROCESSING_SESSION_TEST_UTIL_H_

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "soilbin/core/sha256.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/processing/session_processing.h"
#include "test_util.h"

namespace soilbin::processing {

inline constexpr char kSample[] = "session/2026-08-03-bayer-shank";

using Rows = std::map<std::string, std::map<std::string, std::string>>;

// Rows of a CSV keyed by the values of `key` columns joined with '/'.
inline Rows ReadRows(const std::filesystem::path& p, const std::vector<std::string>& key) {
  const auto t = io::ReadCsvFile(p);
  EXPECT_TRUE(t.ok()) << t.status().ToString();
  Rows rows;
  if (!t.ok()) return rows;
  for (std::size_t r = 0; r < t->num_rows(); ++r) {
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < t->num_columns(); ++c) row[t->header()[c]] = t->cell(r, c);
    std::string k;
    for (const auto& col : key) k += (k.empty() ? "" : "/") + row[col];
    rows[k] = row;
  }
  return rows;
}

// SHA-256 of every file under `dir`, by relative path.
inline std::map<std::string, std::string> Digests(const std::filesystem::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      out[e.path().lexically_relative(dir).string()] = Sha256File(e.path()).value();
  return out;
}

inline ProcessOptions FastOptions() {
  ProcessOptions o;
  o.jobs = 2;
  o.progress = false;
  o.figures = false;
  o.overlays = false;
  o.report = false;
  // The sample frames are 800 px wide (about 1.1 px per board mm): a 1 px/mm grid keeps their
  // detail and is 4 times cheaper than the default 2 px/mm.
  o.px_per_mm = 1.0;
  o.processed_at = "2026-08-03T20:00:00Z";
  return o;
}

}  // namespace soilbin::processing

#endif  // SOILBIN_TESTS_PROCESSING_SESSION_TEST_UTIL_H_
