// soilbin-draft's commands (draft/commands.h) as library calls: flag precedence over the channel
// configuration, the input scan, the typed flag values, and a run over sample_data/draft/.
#include "soilbin/draft/commands.h"

#include <gtest/gtest.h>

#include "soilbin/core/file_util.h"
#include "soilbin/io/csv_table.h"
#include "test_util.h"

namespace soilbin::draft {
namespace {

namespace fs = std::filesystem;
using testing::SampleDataPath;
using testing::ScratchDir;

TEST(DraftFlagsTest, FlagsOverrideTheConfigurationWhichOverridesTheDefaults) {
  DraftFlags f;
  f.config = SampleDataPath("draft/channels.json").string();
  auto options = ResolveDraftOptions(f);
  ASSERT_TRUE(options.ok()) << options.status().ToString();
  EXPECT_EQ(options->steady.tolerance, 0.05);   // The file's.
  EXPECT_EQ(options->channels[1]->sign, -1.0);  // The file's vertical sign.
  const double default_rate = DraftOptions{}.steady.rate_hz;
  EXPECT_EQ(options->steady.rate_hz, default_rate);  // Not in the file: the default.
  f.tolerance = 0.1;
  f.channel_signs[1] = 1.0;
  f.channel_names[0] = "Other Fx";
  f.rate_hz = 2 * default_rate;
  f.force_unit = "kN";
  options = ResolveDraftOptions(f);
  ASSERT_TRUE(options.ok()) << options.status().ToString();
  EXPECT_EQ(options->steady.tolerance, 0.1);
  EXPECT_EQ(options->channels[1]->sign, 1.0);
  EXPECT_EQ(options->channels[0]->name, "Other Fx");
  EXPECT_EQ(options->steady.rate_hz, 2 * default_rate);
  for (const auto& c : options->channels) EXPECT_EQ(c->unit, "kN");
}

TEST(DraftFlagsTest, InconsistentFlagsAreUsageErrors) {
  DraftFlags f;
  f.channel_names[0] = "Fx";
  f.channel_signs[2] = -1;  // No lateral channel.
  EXPECT_EQ(ResolveDraftOptions(f).status().message(), "--lateral-sign without a lateral channel");
  f.channel_signs[2] = 0;
  f.force_unit = "furlong";
  const auto unit = ResolveDraftOptions(f);
  EXPECT_EQ(unit.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(unit.status().message().find("--force-unit 'furlong'"), std::string::npos);
  f.force_unit.clear();
  f.tolerance = 2.0;
  EXPECT_EQ(ResolveDraftOptions(f).status().code(), StatusCode::kInvalidArgument);
  f.tolerance.reset();
  f.config = "/no/such/channels.json";
  EXPECT_EQ(ResolveDraftOptions(f).status().code(), StatusCode::kInvalidArgument);
}

TEST(DraftFlagsTest, TypedValues) {
  EXPECT_EQ(*DelimiterFromString("auto"), '\0');
  EXPECT_EQ(*DelimiterFromString(";"), ';');
  EXPECT_EQ(*DelimiterFromString("tab"), '\t');
  EXPECT_EQ(DelimiterFromString("pipe").status().message(),
            "--delimiter 'pipe': expected auto, comma, semicolon or tab");
  EXPECT_EQ(*DecimalFromString("comma"), io::DecimalSeparator::kComma);
  EXPECT_FALSE(DecimalFromString("dot").ok());
  EXPECT_EQ(
      *FigureFormatsFromList("svg, png"),
      (std::vector<figure::ImageFormat>{figure::ImageFormat::kSvg, figure::ImageFormat::kPng}));
  EXPECT_EQ(FigureFormatsFromList("png,pdf").status().message(),
            "--figure-formats: 'pdf' is not png or svg");
}

TEST(DraftInputsTest, FolderScanLeavesOutSkippedHiddenOtherAndOutputFiles) {
  ScratchDir dir;
  for (const char* name :
       {"b.txt", "a.csv", "sub/c.mat", ".hidden.csv", "notes.md", "manifest.csv", "out/runs.csv"}) {
    fs::create_directories((dir / name).parent_path());
    SOILBIN_ASSERT_OK(WriteFileAtomically(dir / name, "x"));
  }
  const auto files =
      ExpandInputs({dir.path().string()}, {(dir / "manifest.csv").string()}, dir / "out");
  ASSERT_TRUE(files.ok()) << files.status().ToString();
  std::vector<std::string> names;
  for (const auto& [file, root] : *files) {
    names.push_back(fs::relative(file, dir.path()).string());
    EXPECT_EQ(root, dir.path());
  }
  EXPECT_EQ(names, (std::vector<std::string>{"a.csv", "b.txt", "sub/c.mat"}));
  const auto one = ExpandInputs({(dir / "notes.md").string()}, {}, {});  // A file as given.
  ASSERT_TRUE(one.ok());
  ASSERT_EQ(one->size(), 1u);
  EXPECT_EQ((*one)[0].second, dir.path());
  EXPECT_EQ(ExpandInputs({(dir / "nope.csv").string()}, {}, {}).status().code(),
            StatusCode::kInvalidArgument);
}

TEST(DraftRunTest, WritesTheTablesAndReportsFailedRuns) {
  ScratchDir dir;
  fs::create_directories(dir / "in");
  for (const auto& e : fs::directory_iterator(SampleDataPath("draft")))
    fs::copy(e.path(), dir / "in" / e.path().filename(), fs::copy_options::recursive);
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "in/broken.csv", "not a dewesoft export\n"));
  DraftFlags f;
  f.inputs = {(dir / "in").string()};
  f.out_dir = (dir / "out").string();
  f.config = (dir / "in/channels.json").string();
  f.manifest = (dir / "in/manifest.csv").string();
  f.no_figures = true;
  const Status s = RunDraft(f);
  EXPECT_EQ(s.code(), StatusCode::kDataError) << s.ToString();
  EXPECT_NE(s.message().find("1 run(s) failed"), std::string::npos) << s.ToString();
  const auto runs = io::ReadCsvFile(dir / "out/runs.csv");
  ASSERT_TRUE(runs.ok()) << runs.status().ToString();
  EXPECT_EQ(runs->num_rows(), 7u);  // Six exports and the broken file.
  const auto conditions = io::ReadCsvFile(dir / "out/conditions.csv");
  ASSERT_TRUE(conditions.ok()) << conditions.status().ToString();
  EXPECT_EQ(conditions->num_rows(), 2u);  // 350 and 450 mm/s at 150 mm.
  EXPECT_FALSE(fs::exists(dir / "out/figures"));
  f.out_dir.clear();
  EXPECT_EQ(RunDraft(f).code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace soilbin::draft
