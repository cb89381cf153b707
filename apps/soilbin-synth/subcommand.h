// soilbin-synth's subcommands register themselves: a new subcommand is one new .cpp file in this
// folder (globbed by CMakeLists.txt) that defines its Run function and the declaration of its
// flags, and registers them with
//   SOILBIN_SYNTH_SUBCOMMAND(frames, "synthetic video frames ...", RunFrames, DescribeFrames);
// main.cpp dispatches on the first argument and lists the registered subcommands in --help. A
// Run function parses its flags with ParseSubcommand below, which refuses a flag of another
// registered subcommand by naming it.
#ifndef SOILBIN_APPS_SYNTH_SUBCOMMAND_H_
#define SOILBIN_APPS_SYNTH_SUBCOMMAND_H_

#include <boost/program_options.hpp>
#include <functional>
#include <string>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::synth_cli {

// argv[0] is "soilbin-synth <name>"; returns the process exit code (cli::ParseAndRun: 0, 1, 2).
using RunFunction = int (*)(int argc, char** argv);
// Declares the subcommand's flags over a flags struct of its own that is never parsed (for
// naming the subcommands that a foreign flag belongs to).
using DescribeFunction = void (*)(boost::program_options::options_description*);

struct Subcommand {
  std::string name;
  std::string summary;
  RunFunction run = nullptr;
  DescribeFunction describe = nullptr;
};

// Sorted by name.
const std::vector<Subcommand>& Subcommands();

class Registrar {
 public:
  Registrar(const char* name, const char* summary, RunFunction run, DescribeFunction describe);
};

// cli::ParseSubcommand for `soilbin-synth command` (argv from its name on): `own` declares its
// flags over the caller's struct, `caption` heads its --help, errors are prefixed
// "soilbin-synth command".
int ParseSubcommand(const std::string& command, const std::string& caption, int argc, char** argv,
                    const std::function<void(boost::program_options::options_description*)>& own,
                    const std::function<Status()>& run);

}  // namespace soilbin::synth_cli

#define SOILBIN_SYNTH_SUBCOMMAND(name, summary, run, describe)                                     \
  static const ::soilbin::synth_cli::Registrar soilbin_synth_registrar_##name(#name, summary, run, \
                                                                              describe)

#endif  // SOILBIN_APPS_SYNTH_SUBCOMMAND_H_
