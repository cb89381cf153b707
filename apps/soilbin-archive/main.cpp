// soilbin-archive: the lab's experiment archive (an SQLite file) of processed sessions.
//   soilbin-archive add FOLDER [--replace]
//   soilbin-archive list [filters] [--format text|csv|json] [--output FILE]
//   soilbin-archive show SESSION_ID [--format text|json] [--output FILE]
//   soilbin-archive export [filters] [--responses R1,R2] [--output FILE]
//   soilbin-archive remove SESSION_ID --yes
// Each command parses its own flags into its typed flags struct (libs/cli flags.h: a flag of
// another command is a usage error naming the commands it belongs to); the commands are
// libs/archive (commands.h). Every command and flag is documented in docs/soilbin-archive.md.
#include <boost/program_options.hpp>
#include <string>
#include <vector>

#include "soilbin/archive/commands.h"
#include "soilbin/cli/cli.h"
#include "soilbin/cli/flags.h"
#include "soilbin/cli/optional_value.h"
#include "soilbin/core/strings.h"

namespace po = boost::program_options;

namespace soilbin {
namespace {

namespace ar = archive;

// Every command's flags; `archive` and `filter` go into the command's struct when it runs.
struct Flags {
  ar::ArchiveFlags archive;
  ar::FilterFlags filter;
  ar::AddFlags add;
  ar::ListFlags list;
  ar::ShowFlags show;
  ar::ExportFlags export_table;
  ar::RemoveFlags remove;
};

const std::vector<std::string> kCommands = {"add", "list", "show", "export", "remove"};

// The flags of command `cmd` into `d`, bound to `f`; its positional argument into `pos`.
void Describe(const std::string& cmd, po::options_description& d, Flags* f,
              po::positional_options_description* pos) {
  // clang-format off
  d.add_options()
      ("archive", po::value(&f->archive.archive)->default_value(ar::DefaultArchivePath()),
       "the archive file (default: $SOILBIN_ARCHIVE, else ./soilbin-archive.sqlite)")
      ("wait-s", po::value(&f->archive.wait_s)->default_value(f->archive.wait_s),
       "how long to wait for another process writing to the archive, then give up (s)");
  if (cmd == "add") {
    d.add_options()
        ("folder", po::value(&f->add.folder), "the processed-session folder (positional)")
        ("replace", po::bool_switch(&f->add.replace),
         "replace a session with the same id (default: refuse)");
    pos->add("folder", 1);
  }
  if (cmd == "show" || cmd == "remove") {
    std::string* id = cmd == "show" ? &f->show.session_id : &f->remove.session_id;
    d.add_options()("id", po::value(id), "the session id (positional)");
    pos->add("id", 1);
  }
  if (cmd == "list" || cmd == "export") {
    ar::FilterFlags& filter = f->filter;
    d.add_options()
        ("session", po::value(&filter.sessions)->composing(),
         "session id(s), comma-separated or repeated (all filters must match)")
        ("soil", po::value(&filter.soil), "soil name (case-insensitive)")
        ("tool", po::value(&filter.tool), "tool id (case-insensitive)")
        ("speed", po::value(&filter.speed), "sessions with a run at this speed, mm/s (export: only "
         "its conditions)")
        ("depth", po::value(&filter.depth), "sessions with a run at this depth, mm (export: only "
         "its conditions)")
        ("from", po::value(&filter.date_from), "sessions on or after this date, YYYY-MM-DD")
        ("to", po::value(&filter.date_to), "sessions on or before this date, YYYY-MM-DD");
  }
  if (cmd == "list")
    d.add_options()("format", cli::ParsedValue(&f->list.format, ar::OutputFormatFromString),
                    "text (default), csv or json");
  if (cmd == "show")
    d.add_options()("format", cli::ParsedValue(&f->show.format, ar::OutputFormatFromString),
                    "text (default) or json");
  if (cmd == "export") {
    d.add_options()
        ("format", cli::ParsedValue(&f->export_table.format, ar::ExportFormatFromString),
         "csv (the default; text is csv too)")
        ("responses", po::value<std::string>()->notifier([f](const std::string& s) {
           f->export_table.responses = SplitList(s);
         }), "comma-separated responses, e.g. draft_N,rupture_mm2 (default: all)");
  }
  std::string* output = cmd == "list"     ? &f->list.output
                        : cmd == "show"   ? &f->show.output
                        : cmd == "export" ? &f->export_table.output
                                          : nullptr;
  if (output != nullptr)
    d.add_options()("output,o", po::value(output),
                    "write to this file (atomically) instead of stdout");
  if (cmd == "remove")
    d.add_options()("yes", po::bool_switch(&f->remove.yes), "confirm the deletion");
  // clang-format on
}

Status Run(const std::string& cmd, Flags& f) {
  if (cmd == "add") {
    if (f.add.folder.empty()) return InvalidArgumentError("'add' needs a FOLDER");
    f.add.archive = f.archive;
    return ar::RunAdd(f.add);
  }
  if (cmd == "list") {
    f.list.archive = f.archive;
    f.list.filter = f.filter;
    return ar::RunList(f.list);
  }
  if (cmd == "export") {
    f.export_table.archive = f.archive;
    f.export_table.filter = f.filter;
    return ar::RunExport(f.export_table);
  }
  ar::RemoveFlags& r = f.remove;
  const std::string& id = cmd == "show" ? f.show.session_id : r.session_id;
  if (id.empty()) return InvalidArgumentError("'" + cmd + "' needs a SESSION_ID");
  if (cmd == "show") {
    f.show.archive = f.archive;
    return ar::RunShow(f.show);
  }
  r.archive = f.archive;
  return ar::RunRemove(r);
}

int SubMain(const std::string& cmd, int argc, char** argv) {
  Flags f;
  f.export_table.format = ar::OutputFormat::kCsv;
  return cli::ParseSubcommand(
      ar::kTool, cmd, argc, argv, kCommands,
      [&f](const std::string& c, po::options_description* d,
           po::positional_options_description* pos) { Describe(c, *d, &f, pos); },
      [&] { return Run(cmd, f); });
}

}  // namespace
}  // namespace soilbin

int main(int argc, char** argv) {
  auto sub = [](const char* name, const char* summary) -> soilbin::cli::Subcommand {
    return {name, summary,
            [cmd = std::string(name)](int ac, char** av) { return soilbin::SubMain(cmd, ac, av); }};
  };
  return soilbin::cli::RunSubcommands(
      soilbin::archive::kTool, argc, argv,
      {sub("add", "FOLDER: file a processed-session folder; refused if its id exists"),
       sub("list",
           "list sessions (filters: --session, --soil, --tool, --speed, --depth, --from, "
           "--to)"),
       sub("show", "SESSION_ID: one session: metadata, conditions, provenance"),
       sub("export", "condition table in soilbin-validate's experiment layout"),
       sub("remove", "SESSION_ID: delete one session (needs --yes)")});
}
