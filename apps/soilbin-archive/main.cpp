// soilbin-archive: the lab's experiment archive (an SQLite file) of processed sessions.
//   soilbin-archive add FOLDER [--replace]
//   soilbin-archive list [filters] [--format text|csv|json] [--output FILE]
//   soilbin-archive show SESSION_ID [--format text|json] [--output FILE]
//   soilbin-archive export [filters] [--responses R1,R2] [--output FILE]
//   soilbin-archive remove SESSION_ID --yes
// The flags of every command, declared once (libs/cli command_set.h: a flag that does not belong
// to the command is a usage error); the commands are libs/archive (commands.h). Every command and
// flag is documented in docs/soilbin-archive.md.
#include <boost/program_options.hpp>
#include <string>
#include <vector>

#include "soilbin/archive/commands.h"
#include "soilbin/cli/command_set.h"
#include "soilbin/core/strings.h"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  namespace ar = soilbin::archive;
  using soilbin::Status;
  ar::ArchiveFlags common_flags;
  ar::FilterFlags filter;
  bool replace = false, yes = false;
  std::string format = "text", output, responses;
  po::options_description common("Options");
  // clang-format off
  common.add_options()
      ("archive", po::value(&common_flags.archive)->default_value(ar::DefaultArchivePath()),
       "the archive file (default: $SOILBIN_ARCHIVE, else ./soilbin-archive.sqlite)")
      ("wait-s", po::value(&common_flags.wait_s)->default_value(common_flags.wait_s),
       "how long to wait for another process writing to the archive, then give up (s)");
  po::options_description add("add FOLDER");
  add.add_options()
      ("replace", po::bool_switch(&replace),
       "replace a session with the same id (default: refuse)");
  po::options_description query("list and export: filters (all must match)");
  query.add_options()
      ("session", po::value(&filter.sessions)->composing(),
       "session id(s), comma-separated or repeated")
      ("soil", po::value(&filter.soil), "soil name (case-insensitive)")
      ("tool", po::value(&filter.tool), "tool id (case-insensitive)")
      ("speed", po::value(&filter.speed), "sessions with a run at this speed, mm/s (export: only "
       "its conditions)")
      ("depth", po::value(&filter.depth), "sessions with a run at this depth, mm (export: only its "
       "conditions)")
      ("from", po::value(&filter.date_from), "sessions on or after this date, YYYY-MM-DD")
      ("to", po::value(&filter.date_to), "sessions on or before this date, YYYY-MM-DD");
  po::options_description out("list, show, export: output");
  out.add_options()
      ("format", po::value(&format)->default_value(format),
       "list: text, csv or json; show: text or json; export: csv")
      ("output,o", po::value(&output), "write to this file (atomically) instead of stdout")
      ("responses", po::value(&responses),
       "export: comma-separated responses, e.g. draft_N,rupture_mm2 (default: all)");
  po::options_description remove("remove SESSION_ID");
  remove.add_options()("yes", po::bool_switch(&yes), "confirm the deletion");
  // clang-format on
  const std::vector<std::string> filters = {"session", "soil", "tool", "speed",
                                            "depth",   "from", "to"};
  const auto with = [&](std::vector<std::string> names) {
    names.insert(names.end(), filters.begin(), filters.end());
    return names;
  };
  soilbin::cli::CommandSet set;
  set.tool = ar::kTool;
  set.usage =
      "Usage: soilbin-archive COMMAND [ARG] [options]\n\n"
      "The lab's experiment archive (SQLite) of processed sessions.\n\n"
      "Commands:\n"
      "  add FOLDER          file a processed-session folder (session.yaml, runs.csv,\n"
      "                      conditions.csv, provenance.json); refused if the id exists\n"
      "  list                list sessions (filters below)\n"
      "  show SESSION_ID     one session: metadata, conditions, provenance\n"
      "  export              condition table in soilbin-validate's experiment layout\n"
      "  remove SESSION_ID   delete one session (needs --yes)\n\n";
  set.common = &common;
  set.groups = {&add, &query, &out, &remove};
  set.commands = {
      {"add",
       "FOLDER",
       {"replace"},
       [&](const std::string& folder) {
         return ar::RunAdd({common_flags, folder, replace});
       }},
      {"list", "", with({"format", "output"}),
       [&](const std::string&) -> Status {
         SOILBIN_ASSIGN_OR_RETURN(const auto f, ar::OutputFormatFromString(format));
         return ar::RunList({common_flags, filter, f, output});
       }},
      {"show",
       "SESSION_ID",
       {"format", "output"},
       [&](const std::string& id) -> Status {
         SOILBIN_ASSIGN_OR_RETURN(const auto f, ar::OutputFormatFromString(format));
         return ar::RunShow({common_flags, id, f, output});
       }},
      {"export", "", with({"format", "output", "responses"}),
       [&](const std::string&) -> Status {
         SOILBIN_ASSIGN_OR_RETURN(const auto f, ar::ExportFormatFromString(format));
         return ar::RunExport({common_flags, filter, soilbin::SplitList(responses), f, output});
       }},
      {"remove",
       "SESSION_ID",
       {"yes"},
       [&](const std::string& id) {
         return ar::RunRemove({common_flags, id, yes});
       }},
  };
  return soilbin::cli::RunCommandSet(set, argc, argv);
}
