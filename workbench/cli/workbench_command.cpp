// rockdem workbench: the interactive session (session.h) from a terminal or a script.
#include "workbench/cli/commands.h"

#include "workbench/live/session.h"

#include <fstream>
#include <iostream>
#include <stdexcept>
#include <unistd.h>

namespace rockdem::workbench {

int workbench_command(const WorkbenchOptions& options) {
    Session session(options.frames, std::cout, std::cerr);
    const bool from_script = !options.script.empty();
    std::ifstream script;
    if (from_script) {
        script.open(options.script);
        if (!script) throw std::runtime_error(options.script + ": cannot open the script");
    }
    std::istream& in = from_script ? static_cast<std::istream&>(script) : std::cin;
    if (!options.preset.empty()) session.execute("load " + options.preset);
    const bool prompt = !from_script && isatty(0);
    if (prompt) std::cout << "rockdem workbench: " << Session::help_text();
    for (std::string line;;) {
        if (prompt) std::cout << "rockdem> " << std::flush;
        if (!std::getline(in, line)) break;
        if (!session.execute(line)) break;
    }
    return session.errors() > 0 && from_script ? 1 : 0;
}

}  // namespace rockdem::workbench
