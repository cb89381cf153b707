#include "soilbin/cli/flags.h"

#include <fmt/format.h>

#include <deque>
#include <iostream>

namespace soilbin::cli {

Result<sweep::SchedulingOptions> ResolveScheduling(const SchedulerFlagValues& values,
                                                   std::vector<std::string> command_line) {
  SOILBIN_ASSIGN_OR_RETURN(SchedulerFlags f,
                           ResolveSchedulerFlags(values, std::move(command_line)));
  sweep::SchedulingOptions s;
  s.scheduler = f.scheduler;
  s.slurm = std::move(f.slurm);
  s.dry_run = f.dry_run;
  s.collect = f.collect;
  s.task_file = std::move(f.task_file);
  s.task = f.task;
  s.command_line = std::move(f.command_line);
  return s;
}

std::vector<std::string> TaskCommandLine(int argc, char** argv) {
  std::vector<std::string> line = {ThisProgram(nullptr)};
  for (int i = 0; i < argc; ++i) line.emplace_back(argv[i]);
  return line;
}

int RejectForeignFlags(const std::string& tool, const std::string& command, int argc, char** argv,
                       const boost::program_options::options_description& own,
                       const std::vector<std::string>& commands, const DescribeFlags& describe) {
  std::deque<boost::program_options::options_description> flags;
  for (const std::string& c : commands) {
    boost::program_options::positional_options_description unused;
    describe(c, &flags.emplace_back(), &unused);
  }
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;  // The rest are positional.
    if (arg.size() < 3 || arg.compare(0, 2, "--") != 0) continue;
    const std::string name = arg.substr(2, arg.find('=') - 2);
    // Abbreviations as the parser allows them (its default style guesses a unique prefix).
    try {
      if (own.find_nothrow(name, /*approx=*/true) != nullptr) continue;
    } catch (const boost::program_options::error&) {
      continue;  // An ambiguous abbreviation: the parser says so.
    }
    if (name == "help" || name == "version" || name == "quiet" || name == "verbose") continue;
    std::string names;
    for (std::size_t k = 0; k < commands.size(); ++k) {
      if (commands[k] != command && flags[k].find_nothrow(name, /*approx=*/false) != nullptr) {
        names += (names.empty() ? "" : ", ") + commands[k];
      }
    }
    if (names.empty()) continue;  // Nobody's flag: the parser's "unrecognised option".
    std::cerr << fmt::format("{}: usage error: --{} is not a flag of `{} {}` (it belongs to: {})\n",
                             tool, name, tool, command, names);
    return 2;
  }
  return 0;
}

int ParseSubcommand(const std::string& tool, const std::string& command, int argc, char** argv,
                    const std::vector<std::string>& commands, const DescribeFlags& describe,
                    const std::function<Status()>& run, const SubcommandText& text) {
  boost::program_options::options_description desc(
      text.caption.empty() ? fmt::format("{} {} options", tool, command) : text.caption);
  boost::program_options::positional_options_description positional;
  describe(command, &desc, &positional);
  if (const int code = RejectForeignFlags(tool, command, argc, argv, desc, commands, describe)) {
    return code;
  }
  return ParseAndRun(text.prefix.empty() ? tool + " " + command : text.prefix, argc, argv, desc,
                     &positional, run);
}

}  // namespace soilbin::cli
