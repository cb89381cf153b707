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

Registrar::Registrar(const char* name, const char* summary, RunFunction run) {
  Registry().push_back({name, summary, run});
}

}  // namespace soilbin::synth_cli

// Dispatch, usage text, --help, --version and the exit codes are the project's (libs/cli).
int main(int argc, char** argv) {
  std::vector<soilbin::cli::Subcommand> subcommands;
  for (const auto& s : soilbin::synth_cli::Subcommands())
    subcommands.push_back({s.name, s.summary, s.run});
  return soilbin::cli::RunSubcommands("soilbin-synth", argc, argv, subcommands);
}
