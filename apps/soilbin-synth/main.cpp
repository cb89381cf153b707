// soilbin-synth: synthetic inputs with a known truth for every soilbin tool.
//
//   soilbin-synth log --out DIR --variant all --speed-mm-s 350,400,450 --replicates 3
//   soilbin-synth <subcommand> --help
//
// Subcommands live in their own files (subcommand.h); docs/soilbin-synth.md documents them.
#include <algorithm>
#include <string>
#include <vector>

#include "soilbin/cli/cli.h"
#include "soilbin/cli/flags.h"
#include "subcommand.h"

namespace soilbin::synth_cli {
namespace {

std::vector<Subcommand>& Registry() {
  static std::vector<Subcommand> registry;
  return registry;
}

}  // namespace

const std::vector<Subcommand>& Subcommands() {
  auto& r = Registry();
  std::sort(r.begin(), r.end(),
            [](const Subcommand& a, const Subcommand& b) { return a.name < b.name; });
  return r;
}

Registrar::Registrar(const char* name, const char* summary, RunFunction run,
                     DescribeFunction describe) {
  Registry().push_back({name, summary, run, describe});
}

int ParseSubcommand(const std::string& command, const std::string& caption, int argc, char** argv,
                    const std::function<void(boost::program_options::options_description*)>& own,
                    const std::function<Status()>& run) {
  const std::vector<Subcommand>& all = Subcommands();
  std::vector<std::string> names;
  for (const Subcommand& s : all) names.push_back(s.name);
  return cli::ParseSubcommand(
      "soilbin-synth", command, argc, argv, names,
      [&](const std::string& c, boost::program_options::options_description* d,
          boost::program_options::positional_options_description*) {
        if (c == command) return own(d);
        for (const Subcommand& s : all)
          if (s.name == c) s.describe(d);
      },
      run, {.caption = caption, .prefix = ""});
}

}  // namespace soilbin::synth_cli

// Dispatch, usage text, --help, --version and the exit codes are the project's (libs/cli).
int main(int argc, char** argv) {
  std::vector<soilbin::cli::Subcommand> subcommands;
  for (const auto& s : soilbin::synth_cli::Subcommands())
    subcommands.push_back({s.name, s.summary, s.run});
  return soilbin::cli::RunSubcommands("soilbin-synth", argc, argv, subcommands);
}
