// soilbin-synth's subcommands register themselves: a new subcommand is one new .cpp file in this
// folder (globbed by CMakeLists.txt) that defines its Run function and registers it with
//   SOILBIN_SYNTH_SUBCOMMAND(frames, "synthetic video frames ...", RunFrames);
// main.cpp dispatches on the first argument and lists the registered subcommands in --help.
#ifndef SOILBIN_APPS_SYNTH_SUBCOMMAND_H_
#define SOILBIN_APPS_SYNTH_SUBCOMMAND_H_

#include <string>
#include <vector>

namespace soilbin::synth_cli {

// argv[0] is "soilbin-synth <name>"; returns the process exit code (cli::ParseAndRun: 0, 1, 2).
using RunFunction = int (*)(int argc, char** argv);

struct Subcommand {
  std::string name;
  std::string summary;
  RunFunction run = nullptr;
};

// Sorted by name.
const std::vector<Subcommand>& Subcommands();

class Registrar {
 public:
  Registrar(const char* name, const char* summary, RunFunction run);
};

}  // namespace soilbin::synth_cli

#define SOILBIN_SYNTH_SUBCOMMAND(name, summary, run) \
  static const ::soilbin::synth_cli::Registrar soilbin_synth_registrar_##name(#name, summary, run)

#endif  // SOILBIN_APPS_SYNTH_SUBCOMMAND_H_
