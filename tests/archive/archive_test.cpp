#include "soilbin/archive/archive.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>

#include "archive_test_util.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/sha256.h"
#include "soilbin/core/strings.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/io/table_schema.h"
#include "test_util.h"

namespace soilbin::archive {
namespace {

namespace fs = std::filesystem;

ProcessedSession Example() {
  auto s = LoadProcessedSession(testing::SampleDataPath("archive_example"));
  SOILBIN_CHECK(s.ok()) << s.status().ToString();
  return std::move(s).value();
}

Archive OpenRw(const fs::path& path) {
  auto a = Archive::Open(path, Archive::Mode::kReadWrite);
  SOILBIN_CHECK(a.ok()) << a.status().ToString();
  return std::move(a).value();
}

// A small session built in code: one condition (350 mm/s, 100 mm) with the given draft values.
ProcessedSession Small(const std::string& id, const std::string& date, const std::string& soil,
                       const std::vector<double>& drafts) {
  std::string yaml = "schema_version: 1\nsession:\n  id: " + id + "\n  date: " + date +
                     "\n  operator: T\n  soil: {name: " + soil +
                     ", moisture_pct: 4, bulk_density_mg_m3: 1.3}\n  tool: {id: shank-A, "
                     "width_mm: 25}\nacquisition:\n  sample_rate_hz: 100\n  channels: [{role: "
                     "draft, name: Fx}]\nruns:\n";
  ProcessedSession s;
  s.responses = {"draft_N"};
  double sum = 0;
  for (std::size_t i = 0; i < drafts.size(); ++i) {
    const std::string rid = "r" + std::to_string(i + 1);
    yaml += "  - {id: " + rid +
            ", speed_mm_s: 350, depth_mm: 100, replicate: " + std::to_string(i + 1) +
            ", log: " + rid + ".txt}\n";
    s.runs.push_back(
        {rid, 350, 100, static_cast<int>(i + 1), RunStatus::kOk, "", {{"draft_N", drafts[i]}}});
    sum += drafts[i];
  }
  const double mean = sum / static_cast<double>(drafts.size());
  double ss = 0;
  for (double d : drafts) ss += (d - mean) * (d - mean);
  ResponseStats st{"draft_N", mean, std::nullopt, static_cast<int>(drafts.size())};
  if (drafts.size() > 1) st.sd = std::sqrt(ss / static_cast<double>(drafts.size() - 1));
  s.conditions.push_back({350, 100, {st}});
  session::ManifestLoadOptions o;
  o.check_files = false;
  auto m = session::ParseSessionManifest(yaml, "session.yaml", o);
  SOILBIN_CHECK(m.ok()) << m.status().ToString();
  s.manifest = std::move(m).value();
  s.manifest_yaml = yaml;
  s.manifest_sha256 = Sha256Hex(yaml);
  s.provenance.soilbin_version = "0.1.0";
  s.provenance.inputs = {{"session.yaml", s.manifest_sha256}};
  return s;
}

// Everything the archive holds, as text, to compare before and after a failed write.
std::string Snapshot(const Archive& a) {
  std::string out;
  const auto list = a.ListSessions();
  SOILBIN_CHECK(list.ok()) << list.status().ToString();
  for (const auto& s : *list) {
    const auto d = a.GetSession(s.session_id);
    SOILBIN_CHECK(d.ok());
    out += s.session_id + " " + s.added_at + " " + std::to_string(d->runs.size()) + " " +
           std::to_string(d->conditions.size()) + " " +
           std::to_string(d->provenance.inputs.size()) + "\n";
    for (const auto& r : d->runs)
      for (const auto& v : r.values)
        out += r.run_id + v.response + (v.value ? FormatDoubleRoundTrip(*v.value) : "-") + ";";
    out += "\n";
  }
  return out;
}

TEST(ArchiveTest, AddListShowExportTheExample) {
  testing::ScratchDir dir;
  Archive a = OpenRw(dir / "lab.sqlite");
  EXPECT_EQ(a.schema_version(), kArchiveSchemaVersion);
  const auto added = a.AddSession(Example());
  ASSERT_TRUE(added.ok()) << added.status().ToString();
  EXPECT_EQ(added->runs, 45);
  EXPECT_EQ(added->run_values, 90);
  EXPECT_EQ(added->conditions, 15);
  EXPECT_EQ(added->inputs, 91);
  EXPECT_FALSE(added->replaced);

  const auto list = a.ListSessions();
  ASSERT_TRUE(list.ok()) << list.status().ToString();
  ASSERT_EQ(list->size(), 1u);
  EXPECT_EQ((*list)[0].session_id, "2025-06-12-bayer-shank");
  EXPECT_EQ((*list)[0].soil, "Bayer sandy loam");
  EXPECT_EQ((*list)[0].runs, 45);
  EXPECT_EQ((*list)[0].ok_runs, 43);
  EXPECT_EQ((*list)[0].conditions, 15);

  const auto d = a.GetSession("2025-06-12-bayer-shank");
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  EXPECT_EQ(d->info.soil.bulk_density_mg_m3, 1.34);
  EXPECT_EQ(d->info.tool.rake_angle_deg, 90.0);
  EXPECT_EQ(d->runs.size(), 45u);
  EXPECT_EQ(d->runs[44].status, RunStatus::kExcluded);
  EXPECT_EQ(d->runs[44].note, "carriage slipped, speed 380 mm/s");
  EXPECT_FALSE(d->runs[44].values[0].value.has_value());
  EXPECT_EQ(d->manifest_sha256, Sha256Hex(d->manifest_yaml));
  EXPECT_EQ(d->provenance.inputs.size(), 91u);
  EXPECT_NE(d->provenance.settings_json.find("\"plateau\""), std::string::npos);

  // The export reproduces conditions.csv value for value, and satisfies the schema
  // soilbin-validate's experiment side uses.
  ExportOptions eo;
  const auto table = a.ExportConditions(eo);
  ASSERT_TRUE(table.ok()) << table.status().ToString();
  const std::string csv = FormatConditionTableCsv(*table, "from the test");
  const auto parsed = io::ParseCsv(csv, "export.csv");
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  const auto original = io::ReadCsvFile(testing::SampleDataPath("archive_example/conditions.csv"));
  ASSERT_TRUE(original.ok());
  EXPECT_EQ(parsed->header(), original->header());
  ASSERT_EQ(parsed->num_rows(), original->num_rows());
  for (std::size_t r = 0; r < parsed->num_rows(); ++r)
    for (std::size_t c = 0; c < parsed->num_columns(); ++c)
      EXPECT_EQ(*parsed->Number(r, c), *original->Number(r, c)) << "row " << r << " col " << c;
  const auto schema =
      io::ReadTableSchema(testing::SourcePath("data_schema/experiment_conditions.schema.json"));
  ASSERT_TRUE(schema.ok());
  SOILBIN_EXPECT_OK(io::ValidateTable(*parsed, *schema));
  EXPECT_EQ(csv.substr(0, 16), "# from the test\n");
}

TEST(ArchiveTest, AddingTheSameSessionTwiceIsRefusedUnlessReplace) {
  testing::ScratchDir dir;
  Archive a = OpenRw(dir / "lab.sqlite");
  ASSERT_TRUE(a.AddSession(Example()).ok());
  const std::string before = Snapshot(a);
  const auto again = a.AddSession(Example());
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(again.status().message().find("session '2025-06-12-bayer-shank' is already in the "
                                          "archive"),
            std::string::npos);
  EXPECT_NE(again.status().message().find("use --replace"), std::string::npos);
  EXPECT_EQ(Snapshot(a), before);

  ProcessedSession changed = Example();
  changed.runs[0].values[0].value = 99.5;
  AddOptions replace;
  replace.replace = true;
  const auto replaced = a.AddSession(changed, replace);
  ASSERT_TRUE(replaced.ok()) << replaced.status().ToString();
  EXPECT_TRUE(replaced->replaced);
  const auto list = a.ListSessions();
  ASSERT_EQ(list->size(), 1u);
  EXPECT_EQ(a.GetSession("2025-06-12-bayer-shank")->runs[0].values[0].value, 99.5);
}

// A write that fails part-way (here at every statement in turn, as a full disk would) leaves the
// archive exactly as it was.
TEST(ArchiveTest, FailureMidInsertLeavesTheArchiveUnchanged) {
  testing::ScratchDir dir;
  Archive a = OpenRw(dir / "lab.sqlite");
  ASSERT_TRUE(a.AddSession(Small("earlier", "2025-05-01", "Loam", {100, 104, 108})).ok());
  const std::string before = Snapshot(a);
  const ProcessedSession example = Example();
  for (int fail_at : {0, 1, 2, 40, 150, 229}) {
    a.SetStatementHookForTesting([fail_at](int i) { return i < fail_at; });
    const auto r = a.AddSession(example);
    ASSERT_FALSE(r.ok()) << "fail_at " << fail_at;
    EXPECT_NE(r.status().message().find(fmt::format("write failed at statement {}", fail_at)),
              std::string::npos)
        << r.status().message();
    EXPECT_EQ(Snapshot(a), before) << "fail_at " << fail_at;
  }
  // The replace path: the old session is deleted first, inside the same transaction.
  AddOptions replace;
  replace.replace = true;
  a.SetStatementHookForTesting([](int i) { return i < 3; });
  EXPECT_FALSE(a.AddSession(Small("earlier", "2025-05-01", "Loam", {1, 2, 3}), replace).ok());
  EXPECT_EQ(Snapshot(a), before);
  a.SetStatementHookForTesting([](int) { return false; });
  EXPECT_FALSE(a.RemoveSession("earlier").ok());
  EXPECT_EQ(Snapshot(a), before);
  // 1 session + 45 runs + 90 values + 30 condition stats + 91 inputs = 257 statements.
  int statements = 0;
  a.SetStatementHookForTesting([&statements](int) { return ++statements > 0; });
  ASSERT_TRUE(a.AddSession(example).ok());
  EXPECT_EQ(statements, 257);
}

// The process dies in the middle of the insert (no rollback, no close): on the next open SQLite
// rolls the hot journal back and the archive is as before the add.
TEST(ArchiveTest, CrashMidInsertLeavesTheArchiveUnchanged) {
  testing::ScratchDir dir;
  const fs::path db = dir / "lab.sqlite";
  std::string before;
  {
    Archive a = OpenRw(db);
    ASSERT_TRUE(a.AddSession(Small("earlier", "2025-05-01", "Loam", {100, 104, 108})).ok());
    before = Snapshot(a);
  }
  const ProcessedSession example = Example();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    auto a = Archive::Open(db, Archive::Mode::kReadWrite);
    if (!a.ok()) _exit(2);
    a->SetStatementHookForTesting([](int i) {
      if (i == 120) _exit(7);  // Killed mid-insert.
      return true;
    });
    (void)a->AddSession(example);
    _exit(3);  // Not reached.
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 7);
  EXPECT_TRUE(fs::exists(dir / "lab.sqlite-journal"));  // The crash left a hot journal.
  Archive a = OpenRw(db);
  EXPECT_EQ(Snapshot(a), before);
  EXPECT_FALSE(a.GetSession("2025-06-12-bayer-shank").ok());
  ASSERT_TRUE(a.AddSession(example).ok());  // And it is usable afterwards.
}

TEST(ArchiveTest, ExportPoolsSessionsExactly) {
  testing::ScratchDir dir;
  Archive a = OpenRw(dir / "lab.sqlite");
  ASSERT_TRUE(a.AddSession(Small("s1", "2025-05-01", "Loam", {100, 104, 108})).ok());
  ASSERT_TRUE(a.AddSession(Small("s2", "2025-05-08", "Loam", {110, 112})).ok());
  const auto t = a.ExportConditions({});
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  ASSERT_EQ(t->rows.size(), 1u);
  const auto& s = *t->rows[0].stats[0];
  // The five replicates 100, 104, 108, 110, 112: mean 106.8, SD sqrt(92.8 / 4).
  EXPECT_EQ(s.n, 5);
  testing::ExpectClose(s.mean, 106.8, 1e-12);
  testing::ExpectClose(*s.sd, std::sqrt(92.8 / 4), 1e-12);
  EXPECT_EQ(t->rows[0].sessions, (std::vector<std::string>{"s1", "s2"}));
  // One session: its values unchanged; a single replicate has no SD.
  ASSERT_TRUE(a.AddSession(Small("s3", "2025-06-01", "Clay", {90})).ok());
  ExportOptions only;
  only.filter.soil = "clay";  // Case-insensitive.
  const auto c = a.ExportConditions(only);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->rows[0].stats[0]->mean, 90.0);
  EXPECT_FALSE(c->rows[0].stats[0]->sd.has_value());
  EXPECT_NE(FormatConditionTableCsv(*c, "").find("\n350,100,90,,1\n"), std::string::npos);
}

TEST(ArchiveTest, QueriesBySoilToolConditionAndDate) {
  testing::ScratchDir dir;
  Archive a = OpenRw(dir / "lab.sqlite");
  ASSERT_TRUE(a.AddSession(Example()).ok());
  ASSERT_TRUE(a.AddSession(Small("s1", "2025-05-01", "Loam", {100, 104})).ok());
  const auto ids = [&](const SessionFilter& f) {
    std::vector<std::string> out;
    const auto l = a.ListSessions(f);
    SOILBIN_CHECK(l.ok()) << l.status().ToString();
    for (const auto& s : *l) out.push_back(s.session_id);
    return out;
  };
  EXPECT_EQ(ids({}), (std::vector<std::string>{"s1", "2025-06-12-bayer-shank"}));  // By date.
  SessionFilter f;
  f.soil = "BAYER SANDY LOAM";
  EXPECT_EQ(ids(f), (std::vector<std::string>{"2025-06-12-bayer-shank"}));
  f = {};
  f.tool = "shank-A";
  EXPECT_EQ(ids(f), (std::vector<std::string>{"s1"}));
  f = {};
  f.date_from = "2025-06-01";
  f.date_to = "2025-06-30";
  EXPECT_EQ(ids(f), (std::vector<std::string>{"2025-06-12-bayer-shank"}));
  f = {};
  f.depth_mm = 200;
  EXPECT_EQ(ids(f), (std::vector<std::string>{"2025-06-12-bayer-shank"}));
  f.speed_mm_s = 350;
  ExportOptions eo;
  eo.filter = f;
  eo.responses = {"rupture_mm2"};
  const auto t = a.ExportConditions(eo);
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  ASSERT_EQ(t->rows.size(), 1u);
  EXPECT_EQ(t->responses, (std::vector<std::string>{"rupture_mm2"}));
  EXPECT_EQ(t->rows[0].stats[0]->n, 2);  // One of the three runs failed.
  eo.responses = {"cone_kpa"};
  const auto none = a.ExportConditions(eo);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("no archived condition has the response 'cone_kpa'"),
            std::string::npos);
  f = {};
  f.date_from = "12/06/2025";
  const auto bad = a.ListSessions(f);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("date '12/06/2025': expected YYYY-MM-DD"),
            std::string::npos);
}

TEST(ArchiveTest, RemoveNeedsAnExistingId) {
  testing::ScratchDir dir;
  Archive a = OpenRw(dir / "lab.sqlite");
  ASSERT_TRUE(a.AddSession(Example()).ok());
  const Status missing = a.RemoveSession("2025-06-13");
  EXPECT_EQ(missing.code(), StatusCode::kNotFound);
  EXPECT_NE(missing.message().find("no session '2025-06-13' in the archive; nothing was removed"),
            std::string::npos);
  SOILBIN_ASSERT_OK(a.RemoveSession("2025-06-12-bayer-shank"));
  EXPECT_TRUE(a.ListSessions()->empty());
  EXPECT_EQ(a.GetSession("2025-06-12-bayer-shank").status().code(), StatusCode::kNotFound);
  // Cascades removed every dependent row.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "lab.sqlite").c_str(), &db), SQLITE_OK);
  for (const char* table : {"runs", "run_results", "condition_results", "input_files"}) {
    sqlite3_stmt* st = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db, (std::string("SELECT count(*) FROM ") + table).c_str(), -1,
                                 &st, nullptr),
              SQLITE_OK);
    ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
    EXPECT_EQ(sqlite3_column_int(st, 0), 0) << table;
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
}

TEST(ArchiveTest, OpenErrors) {
  testing::ScratchDir dir;
  const auto missing = Archive::Open(dir / "none.sqlite", Archive::Mode::kReadOnly);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  EXPECT_FALSE(fs::exists(dir / "none.sqlite"));  // Read-only never creates.
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "notes.txt", "this is not a database, just text\n"));
  const auto text = Archive::Open(dir / "notes.txt", Archive::Mode::kReadWrite);
  ASSERT_FALSE(text.ok());
  EXPECT_NE(text.status().message().find("not a database"), std::string::npos)
      << text.status().message();
  EXPECT_EQ(*ReadFileToString(dir / "notes.txt"), "this is not a database, just text\n");
  // Another program's SQLite file.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "other.sqlite").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE t (x)", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  const auto other = Archive::Open(dir / "other.sqlite", Archive::Mode::kReadWrite);
  ASSERT_FALSE(other.ok());
  EXPECT_NE(other.status().message().find("not a soilbin archive (no schema_version table)"),
            std::string::npos);
  // An archive from a newer soilbin.
  { Archive a = OpenRw(dir / "new.sqlite"); }
  ASSERT_EQ(sqlite3_open((dir / "new.sqlite").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(
      sqlite3_exec(db, "INSERT INTO schema_version VALUES (2, 'later')", nullptr, nullptr, nullptr),
      SQLITE_OK);
  sqlite3_close(db);
  const auto newer = Archive::Open(dir / "new.sqlite", Archive::Mode::kReadOnly);
  ASSERT_FALSE(newer.ok());
  EXPECT_NE(newer.status().message().find("archive schema version 2 is newer than this soilbin "
                                          "supports (1)"),
            std::string::npos);
  // Writes need read-write.
  { Archive a = OpenRw(dir / "ro.sqlite"); }
  auto ro = Archive::Open(dir / "ro.sqlite", Archive::Mode::kReadOnly);
  ASSERT_TRUE(ro.ok());
  EXPECT_EQ(ro->AddSession(Example()).status().code(), StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace soilbin::archive
