// soilbin-synth: synthetic inputs with a known truth for every soilbin tool.
//
//   soilbin-synth log --out DIR --variant all --speed-mm-s 350,400,450 --replicates 3
//   soilbin-synth <subcommand> --help
//
// Subcommands live in their own files (subcommand.h); docs/soilbin-synth.md documents them.
#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <string>

#include "soilbin/core/cli.h"
#include "soilbin/core/version.h"
#include "subcommand.h"

namespace soilbin::synth_cli {
namespace {

std::vector<Subcommand>& Registry() {
  static std::vector<Subcommand> registry;
  return registry;
}

void PrintUsage(std::FILE* out) {
  fmt::print(out,
             "Usage: soilbin-synth <subcommand> [options]\n"
             "Synthetic inputs with a known truth (docs/soilbin-synth.md).\n\nSubcommands:\n");
  for (const auto& s : Subcommands()) fmt::print(out, "  {:<10} {}\n", s.name, s.summary);
  fmt::print(out, "\nRun 'soilbin-synth <subcommand> --help' for its options.\n");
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

int main(int argc, char** argv) {
  using namespace soilbin;
  if (argc < 2) {
    synth_cli::PrintUsage(stderr);
    return kExitUsage;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    synth_cli::PrintUsage(stdout);
    return kExitOk;
  }
  if (name == "--version") {
    fmt::print("{}\n", VersionString());
    return kExitOk;
  }
  for (const auto& s : synth_cli::Subcommands()) {
    if (s.name != name) continue;
    std::string program = "soilbin-synth " + name;
    argv[1] = program.data();
    return s.run(argc - 1, argv + 1);
  }
  fmt::print(stderr, "soilbin-synth: error: unknown subcommand '{}'\n", name);
  synth_cli::PrintUsage(stderr);
  return kExitUsage;
}
