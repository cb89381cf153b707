#include "soilbin/session/manifest.h"

#include <gtest/gtest.h>

#include <string>

#include "soilbin/core/file_util.h"
#include "test_util.h"

namespace soilbin::session {
namespace {

namespace fs = std::filesystem;

// A valid manifest whose runs are given by `runs` (YAML list items, indented by two spaces).
std::string Manifest(const std::string& runs) {
  return "schema_version: 1\n"                                                            // 1
         "session:\n"                                                                     // 2
         "  id: s1\n"                                                                     // 3
         "  date: 2025-06-12\n"                                                           // 4
         "  operator: A. Sedara\n"                                                        // 5
         "  soil: {name: Bayer sandy loam, moisture_pct: 4, bulk_density_mg_m3: 1.34}\n"  // 6
         "  tool: {id: shank-A, width_mm: 25}\n"                                          // 7
         "acquisition:\n"                                                                 // 8
         "  sample_rate_hz: 100\n"                                                        // 9
         "  channels:\n"                                                                  // 10
         "    - {role: draft, name: Draft Fx}\n"                                          // 11
         "runs:\n" +                                                                      // 12
         runs;                                                                            // 13...
}

std::string RunYaml(const std::string& id, const std::string& speed, int depth, int rep,
                    const std::string& extra = "") {
  return "  - id: " + id + "\n    speed_mm_s: " + speed +
         "\n    depth_mm: " + std::to_string(depth) + "\n    replicate: " + std::to_string(rep) +
         "\n    log: logs/" + id + ".txt\n" + extra;
}

ManifestLoadOptions NoFiles() {
  ManifestLoadOptions o;
  o.check_files = false;
  return o;
}

std::string SchemaError(const std::string& yaml) {
  const auto r = ParseSessionManifest(yaml, "session.yaml", NoFiles());
  EXPECT_FALSE(r.ok());
  return r.ok() ? "" : r.status().message();
}

TEST(ManifestTest, EmbeddedSchemaIsTheDataSchemaFile) {
  const auto file =
      ReadFileToString(testing::SourcePath("data_schema/session_manifest.schema.json"));
  ASSERT_TRUE(file.ok());
  EXPECT_EQ(SessionManifestSchemaJson(), *file);
}

TEST(ManifestTest, LoadsTypedManifestAndResolvesPaths) {
  const fs::path path = testing::TestDataPath("session/session.yaml");
  const auto m = LoadSessionManifest(path);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->session.id, "2025-06-12-bayer-shank");
  EXPECT_EQ(m->session.date, "2025-06-12");  // A plain date stays text, not a number.
  EXPECT_EQ(m->session.operator_name, "A. Sedara");
  EXPECT_EQ(m->session.soil.moisture_pct, 4.0);
  EXPECT_EQ(m->session.soil.bulk_density_mg_m3, 1.34);
  EXPECT_FALSE(m->session.soil.cone_index_kpa.has_value());
  EXPECT_EQ(m->session.tool.width_mm, 25.0);
  ASSERT_TRUE(m->session.tool.rake_angle_deg.has_value());
  EXPECT_EQ(*m->session.tool.rake_angle_deg, 90.0);
  ASSERT_EQ(m->acquisition.channels.size(), 2u);
  const ChannelSetting* draft = m->acquisition.Channel(io::ChannelRole::kDraft);
  ASSERT_NE(draft, nullptr);
  EXPECT_EQ(draft->name, "Draft Fx");
  EXPECT_EQ(draft->sign, -1);
  EXPECT_EQ(draft->unit, "kN");
  EXPECT_EQ(m->acquisition.Channel(io::ChannelRole::kVertical)->sign, 1);  // Default.
  EXPECT_EQ(m->acquisition.Channel(io::ChannelRole::kLateral), nullptr);
  EXPECT_EQ(m->acquisition.tare.source, signal::TareSource::kSegment);
  EXPECT_EQ(m->acquisition.markers.method, MarkerMethod::kAruco);
  EXPECT_EQ(m->acquisition.markers.min_markers, 3);  // Default, as soilbin-rupture.
  EXPECT_TRUE(m->acquisition.camera_calibration.empty());
  ASSERT_EQ(m->runs.size(), 4u);
  EXPECT_EQ(m->runs[0].log, path.parent_path() / "logs/r1.txt");
  ASSERT_EQ(m->runs[1].frames.size(), 1u);
  EXPECT_EQ(m->runs[1].frames[0], path.parent_path() / "frames/r2.jpg");
  EXPECT_EQ(m->runs[2].video, path.parent_path() / "video/r3.mp4");
  EXPECT_EQ(m->runs[2].notes, "stone hit at 1.2 m");
  EXPECT_EQ(m->runs[2].line, 21);
  EXPECT_TRUE(m->runs[3].exclude);
  EXPECT_EQ(m->runs[3].exclude_reason, "carriage stalled");
  EXPECT_FALSE(m->RunUsable(3));
  // 400 mm/s keeps one usable replicate (the other is excluded): a warning, not an error.
  ASSERT_EQ(m->issues.size(), 1u) << m->issues[0].ToString();
  EXPECT_EQ(m->issues[0].severity, IssueSeverity::kWarning);
  EXPECT_EQ(m->issues[0].ToString(),
            path.string() +
                ":21:5: warning: runs[2]: condition speed 400 mm/s, depth 100 mm has 1 usable "
                "replicate(s), expected at least 2: its SD is undefined");
  EXPECT_FALSE(m->HasErrors());
  const auto conditions = m->Conditions();
  ASSERT_EQ(conditions.size(), 2u);
  EXPECT_EQ(conditions[0].speed_mm_s, 350.0);
  EXPECT_EQ(conditions[0].runs, (std::vector<int>{0, 1}));
  EXPECT_EQ(conditions[1].runs, (std::vector<int>{2}));
}

TEST(ManifestTest, WrongTypeNamesLineColumnAndKeyPath) {
  const std::string yaml = Manifest(RunYaml("r1", "350", 100, 1) + RunYaml("r2", "fast", 100, 2));
  const std::string m = SchemaError(yaml);
  // runs[1].speed_mm_s is on line 19, its value at column 17.
  EXPECT_NE(m.find("session.yaml:19:17: runs[1].speed_mm_s: expected a number ≥ 0, found \"fast\""),
            std::string::npos)
      << m;
}

TEST(ManifestTest, QuotedNumberIsTextAndNegativeIsBelowMinimum) {
  const std::string m =
      SchemaError(Manifest(RunYaml("r1", "\"350\"", 100, 1) + RunYaml("r2", "-5", 100, 2)));
  EXPECT_NE(m.find("session.yaml:14:17: runs[0].speed_mm_s: expected a number ≥ 0, found \"350\""),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("session.yaml:19:17: runs[1].speed_mm_s: expected a number ≥ 0, found -5"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("2 schema violation(s)"), std::string::npos) << m;
}

TEST(ManifestTest, MissingRequiredUnknownKeyEnumAndDate) {
  std::string yaml = Manifest(RunYaml("r1", "350", 100, 1, "    spead: 3\n"));
  yaml.replace(yaml.find("date: 2025-06-12"), 16, "date: 12/06/2025");
  yaml.replace(yaml.find("role: draft"), 11, "role: drag");
  yaml.replace(yaml.find("    replicate: 1\n"), 17, "");
  const std::string m = SchemaError(yaml);
  EXPECT_NE(m.find("session.yaml:4:9: session.date: expected a date YYYY-MM-DD, found "
                   "\"12/06/2025\""),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("session.yaml:11:14: acquisition.channels[0].role: expected one of draft, "
                   "vertical, lateral, found \"drag\""),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("session.yaml:13:5: runs[0]: missing required key 'replicate'"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("session.yaml:17:5: runs[0].spead: unknown key 'spead', expected one of:"),
            std::string::npos)
      << m;
}

TEST(ManifestTest, ExcludeNeedsAReason) {
  const std::string m = SchemaError(Manifest(RunYaml("r1", "350", 100, 1, "    exclude: true\n")));
  EXPECT_NE(m.find("session.yaml:13:5: runs[0]: missing required key 'exclude_reason'"),
            std::string::npos)
      << m;
}

TEST(ManifestTest, YamlSyntaxAndDuplicateKeys) {
  const auto bad = ParseSessionManifest("session: [1, 2\n", "s.yaml", NoFiles());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("s.yaml:"), std::string::npos);
  EXPECT_NE(bad.status().message().find("YAML syntax error"), std::string::npos)
      << bad.status().message();
  const auto dup = ParseSessionManifest(
      Manifest(RunYaml("r1", "350", 100, 1, "    depth_mm: 150\n")), "s.yaml", NoFiles());
  ASSERT_FALSE(dup.ok());
  EXPECT_NE(dup.status().message().find("s.yaml:18:5: key 'depth_mm' repeats the one on line 15"),
            std::string::npos)
      << dup.status().message();
  const auto list = ParseSessionManifest("- 1\n- 2\n", "s.yaml", NoFiles());
  ASSERT_FALSE(list.ok());
  EXPECT_NE(list.status().message().find("s.yaml:1:1: expected a mapping"), std::string::npos);
}

TEST(ManifestTest, DuplicateRunIdsAreErrorsOfTheLaterRun) {
  const auto m =
      ParseSessionManifest(Manifest(RunYaml("r1", "350", 100, 1) + RunYaml("r1", "350", 100, 2) +
                                    RunYaml("r3", "350", 100, 3)),
                           "session.yaml", NoFiles());
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  ASSERT_EQ(m->issues.size(), 1u);
  EXPECT_EQ(m->issues[0].ToString(),
            "session.yaml:18:9: error: runs[1].id: duplicate run id 'r1' (first used by runs[0] "
            "on line 13); this run is skipped");
  EXPECT_TRUE(m->RunUsable(0));
  EXPECT_FALSE(m->RunUsable(1));
  EXPECT_TRUE(m->RunUsable(2));
  EXPECT_TRUE(m->HasErrors());
}

TEST(ManifestTest, MissingFilesAreRunErrorsRelativeToTheManifestFolder) {
  testing::ScratchDir dir;
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "logs/r1.txt", "Time [s];Draft Fx [kN]\n"));
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "logs/r2.txt", "Time [s];Draft Fx [kN]\n"));
  fs::create_directories(dir / "frames/r2.jpg");  // A folder where a file is expected.
  const std::string yaml = Manifest(
      RunYaml("r1", "350", 100, 1, "    frames: [frames/r1_a.jpg]\n") +
      RunYaml("r2", "350", 100, 2, "    frames: [frames/r2.jpg]\n") + RunYaml("r3", "400", 100, 1));
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "session.yaml", yaml));
  const auto m = LoadSessionManifest(dir / "session.yaml");
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  std::vector<std::string> messages;
  for (const auto& i : m->issues) messages.push_back(i.ToString());
  const std::string s = (dir / "session.yaml").string();
  ASSERT_EQ(messages.size(), 3u) << ::testing::PrintToString(messages);
  EXPECT_EQ(messages[0], s +
                             ":18:14: error: runs[0].frames[0]: file 'frames/r1_a.jpg' not found "
                             "(paths are relative to the manifest's folder " +
                             dir.path().string() + ")");
  EXPECT_NE(messages[1].find(":24:14: error: runs[1].frames[0]: path 'frames/r2.jpg' is a folder, "
                             "expected a file"),
            std::string::npos)
      << messages[1];
  EXPECT_NE(messages[2].find(":29:10: error: runs[2].log: file 'logs/r3.txt' not found"),
            std::string::npos)
      << messages[2];
  for (std::size_t i = 0; i < 3; ++i) EXPECT_FALSE(m->RunUsable(i));
  // No usable run is left, so there is no condition (and no single-replicate warning).
  EXPECT_TRUE(m->Conditions().empty());
}

TEST(ManifestTest, ConditionalRequirementsAndSessionLevelFiles) {
  std::string yaml = Manifest(RunYaml("r1", "350", 100, 1) + RunYaml("r2", "350", 100, 2));
  const std::string acquisition = "  sample_rate_hz: 100\n";
  const std::size_t at = yaml.find(acquisition) + acquisition.size();
  // A manual scale needs mm_per_px.
  std::string scale = yaml;
  scale.insert(at, "  markers: {method: scale}\n");
  EXPECT_NE(SchemaError(scale).find(
                "session.yaml:10:12: acquisition.markers: missing required key 'mm_per_px'"),
            std::string::npos)
      << SchemaError(scale);
  // A zero-file tare needs the file, and a missing one concerns the whole session.
  std::string zero = yaml;
  zero.insert(at, "  tare: {source: zero-file, zero_file: logs/zero.txt}\n");
  testing::ScratchDir dir;
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "session.yaml", zero));
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "logs/r1.txt", "x\n"));
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "logs/r2.txt", "x\n"));
  const auto m = LoadSessionManifest(dir / "session.yaml");
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  ASSERT_EQ(m->issues.size(), 1u);
  EXPECT_EQ(m->issues[0].run_index, -1);
  EXPECT_NE(m->issues[0].ToString().find(
                ":10:40: error: acquisition.tare.zero_file: file 'logs/zero.txt' not found"),
            std::string::npos)
      << m->issues[0].ToString();
  EXPECT_EQ(m->acquisition.tare.source, signal::TareSource::kZeroFile);
  EXPECT_EQ(m->acquisition.tare.zero_file, dir / "logs/zero.txt");
  EXPECT_TRUE(m->RunUsable(0));
  // So does the camera calibration, relative to the manifest's folder too.
  std::string lens = yaml;
  lens.insert(at, "  camera_calibration: camera/g7x.json\n");
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "lens/session.yaml", lens));
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "lens/logs/r1.txt", "x\n"));
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "lens/logs/r2.txt", "x\n"));
  const auto l = LoadSessionManifest(dir / "lens/session.yaml");
  ASSERT_TRUE(l.ok()) << l.status().ToString();
  EXPECT_EQ(l->acquisition.camera_calibration, dir / "lens/camera/g7x.json");
  ASSERT_EQ(l->issues.size(), 1u);
  EXPECT_EQ(l->issues[0].run_index, -1);
  EXPECT_NE(l->issues[0].ToString().find(
                ":10:23: error: acquisition.camera_calibration: file 'camera/g7x.json' not found"),
            std::string::npos)
      << l->issues[0].ToString();
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "lens/camera/g7x.json", "{}"));
  const auto l2 = LoadSessionManifest(dir / "lens/session.yaml");
  ASSERT_TRUE(l2.ok()) << l2.status().ToString();
  EXPECT_TRUE(l2->issues.empty()) << l2->issues[0].ToString();
  lens.replace(lens.find("camera/g7x.json"), 15, "\"\"");
  EXPECT_NE(SchemaError(lens).find("acquisition.camera_calibration"), std::string::npos)
      << SchemaError(lens);
}

TEST(ManifestTest, SingleReplicateThresholdIsAnOption) {
  ManifestLoadOptions o = NoFiles();
  o.min_replicates = 3;
  const auto m = ParseSessionManifest(
      Manifest(RunYaml("r1", "350", 100, 1) + RunYaml("r2", "350", 100, 2)), "session.yaml", o);
  ASSERT_TRUE(m.ok());
  ASSERT_EQ(m->issues.size(), 1u);
  EXPECT_NE(m->issues[0].message.find("has 2 usable replicate(s), expected at least 3"),
            std::string::npos);
  o.min_replicates = 0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("min_replicates"), std::string::npos);
}

// valijson keeps JSON's number kinds: -1.0 is not the integer -1 of the sign's enum.
TEST(ManifestTest, FloatWhereAnIntegerIsExpected) {
  std::string yaml = Manifest(RunYaml("r1", "350", 100, 1) + RunYaml("r2", "350", 100, 2));
  yaml.replace(yaml.find("{role: draft, name: Draft Fx}"), 29,
               "{role: draft, name: Draft Fx, sign: -1.0}");
  const std::string m = SchemaError(yaml);
  EXPECT_NE(m.find("session.yaml:11:43: acquisition.channels[0].sign: expected one of 1, -1, "
                   "found -1.0"),
            std::string::npos)
      << m;
}

TEST(ManifestTest, EnumNamesRoundTrip) {
  // Channel roles and tare sources are io::ChannelRole and signal::TareSource (tested there).
  for (auto k : {MarkerMethod::kAruco, MarkerMethod::kCheckerboard, MarkerMethod::kScale})
    EXPECT_EQ(*MarkerMethodFromString(ToString(k)), k);
  EXPECT_FALSE(MarkerMethodFromString("qr").ok());
}

// The full example in docs/session-manifest.md is a valid manifest.
TEST(ManifestTest, DocumentedExampleIsValid) {
  const auto doc = ReadFileToString(testing::SourcePath("docs/session-manifest.md"));
  ASSERT_TRUE(doc.ok()) << doc.status().ToString();
  const std::size_t start = doc->find("```yaml\n");
  ASSERT_NE(start, std::string::npos);
  const std::size_t end = doc->find("```\n", start + 8);
  ASSERT_NE(end, std::string::npos);
  const auto m =
      ParseSessionManifest(doc->substr(start + 8, end - start - 8), "example.yaml", NoFiles());
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->runs.size(), 45u);
  EXPECT_EQ(m->Conditions().size(), 15u);
  EXPECT_EQ(m->acquisition.tare.source, signal::TareSource::kSegment);
  for (const auto& i : m->issues) ADD_FAILURE() << i.ToString();
}

}  // namespace
}  // namespace soilbin::session
