#include "soilbin/cli/cli.h"

#include <fmt/format.h>

#include <iostream>

#include "soilbin/core/logging.h"
#include "soilbin/core/version.h"

namespace soilbin::cli {

int ParseAndRun(const std::string& tool, int argc, char** argv, po::options_description& desc,
                const po::positional_options_description* positional,
                const std::function<Status()>& run) {
  // clang-format off
  desc.add_options()
      ("help,h", "print this help and exit")
      ("version", "print the version and exit")
      ("quiet,q", "only errors on stderr")
      ("verbose,v", "more detail on stderr");
  // clang-format on
  po::variables_map vm;
  try {
    po::command_line_parser parser(argc, argv);
    parser.options(desc);
    if (positional != nullptr) parser.positional(*positional);
    po::store(parser.run(), vm);
    if (vm.count("help")) {
      std::cout << desc << "\n";
      return kExitOk;
    }
    if (vm.count("version")) {
      std::cout << VersionString() << "\n";
      return kExitOk;
    }
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << tool << ": usage error: " << e.what() << "\n(see " << tool << " --help)\n";
    return kExitUsage;
  }
  if (vm.count("quiet") && vm.count("verbose")) {
    std::cerr << tool << ": usage error: --quiet and --verbose exclude each other\n";
    return kExitUsage;
  }
  if (vm.count("quiet")) SetVerbosity(Verbosity::kQuiet);
  if (vm.count("verbose")) SetVerbosity(Verbosity::kVerbose);
  return ReportAndExit(tool.c_str(), run());
}

int RunSubcommands(const std::string& tool, int argc, char** argv,
                   const std::vector<Subcommand>& subcommands) {
  std::string names;
  std::string usage;
  for (const auto& s : subcommands) {
    names += (names.empty() ? "" : "|") + s.name;
    usage += fmt::format("  {:<10} {}\n", s.name, s.summary);
  }
  usage =
      fmt::format("Usage: {} {} [options]   ({} <command> --help)\n", tool, names, tool) + usage;
  if (argc < 2) {
    std::cerr << usage;
    return kExitUsage;
  }
  const std::string command = argv[1];
  if (command == "--help" || command == "-h" || command == "help") {
    std::cout << usage;
    return kExitOk;
  }
  if (command == "--version") {
    std::cout << VersionString() << "\n";
    return kExitOk;
  }
  for (const auto& s : subcommands)
    if (s.name == command) return s.main(argc - 1, argv + 1);
  std::cerr << tool << ": usage error: unknown command '" << command << "'\n" << usage;
  return kExitUsage;
}

}  // namespace soilbin::cli
