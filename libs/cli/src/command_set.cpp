#include "soilbin/cli/command_set.h"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>

#include "soilbin/core/cli.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/version.h"

namespace soilbin::cli {

namespace po = boost::program_options;

namespace {

constexpr char kCommand[] = "command";
constexpr char kOperand[] = "operand";

// "add, list, show" / "add, list or show".
std::string Names(const std::vector<CommandSpec>& commands, const char* last_separator) {
  std::string s;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    if (i > 0) s += i + 1 == commands.size() ? last_separator : ", ";
    s += commands[i].name;
  }
  return s;
}

}  // namespace

Status CheckCommandFlags(const po::variables_map& vm, const std::string& command,
                         const std::vector<std::string>& allowed,
                         const std::vector<std::string>& common) {
  for (const auto& [name, value] : vm) {
    // A bool_switch or a flag with a default that was not given reads as defaulted.
    if (value.defaulted() || name == kCommand || name == kOperand) continue;
    if (std::find(common.begin(), common.end(), name) != common.end()) continue;
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
      return InvalidArgumentError(fmt::format("--{} does not apply to '{}'", name, command));
  }
  return Status::Ok();
}

int RunCommandSet(const CommandSet& set, int argc, char** argv) {
  // clang-format off
  set.common->add_options()
      ("help,h", "print this help and exit")
      ("version", "print the version and exit")
      ("quiet,q", "only errors on stderr")
      ("verbose,v", "more detail on stderr");
  // clang-format on
  std::string command_name, operand;
  po::options_description hidden;
  hidden.add_options()(kCommand, po::value(&command_name))(kOperand, po::value(&operand));
  po::options_description all;
  all.add(*set.common);
  for (const auto* g : set.groups) all.add(*g);
  all.add(hidden);
  po::positional_options_description positional;
  positional.add(kCommand, 1).add(kOperand, 1);
  std::vector<std::string> common;
  for (const auto& o : set.common->options()) common.push_back(o->long_name());

  const auto usage_error = [&](const std::string& message) {
    std::cerr << set.tool << ": usage error: " << message << "\n(see --help)\n";
    return kExitUsage;
  };
  po::variables_map vm;
  const CommandSpec* command = nullptr;
  try {
    po::store(po::command_line_parser(argc, argv).options(all).positional(positional).run(), vm);
    if (vm.count("help")) {
      std::cout << set.usage << *set.common << "\n";
      for (const auto* g : set.groups) std::cout << *g << "\n";
      return kExitOk;
    }
    if (vm.count("version")) {
      std::cout << VersionString() << "\n";
      return kExitOk;
    }
    po::notify(vm);
  } catch (const po::error& e) {
    return usage_error(e.what());
  }
  if (!vm.count(kCommand))
    return usage_error(fmt::format("missing COMMAND ({})", Names(set.commands, ", ")));
  for (const auto& c : set.commands)
    if (c.name == command_name) command = &c;
  if (command == nullptr)
    return usage_error(fmt::format("unknown command '{}', expected {}", command_name,
                                   Names(set.commands, " or ")));
  const Status flags = CheckCommandFlags(vm, command->name, command->flags, common);
  if (!flags.ok()) return usage_error(flags.message());
  if (command->operand.empty() && vm.count(kOperand))
    return usage_error(fmt::format("'{}' takes no argument, found '{}'", command->name, operand));
  if (!command->operand.empty() && operand.empty())
    return usage_error(fmt::format("'{}' needs a {}", command->name, command->operand));
  if (vm.count("quiet") && vm.count("verbose"))
    return usage_error("--quiet and --verbose exclude each other");
  if (vm.count("quiet")) SetVerbosity(Verbosity::kQuiet);
  if (vm.count("verbose")) SetVerbosity(Verbosity::kVerbose);
  return ReportAndExit(set.tool.c_str(), command->run(operand));
}

}  // namespace soilbin::cli
