// `bodyskel batch`: a folder or manifest of meshes, in parallel, surviving bad files.
#pragma once

#include "cli/exit_code.h"

namespace CLI {
class App;
}

namespace bodyskel::cli {
void add_batch_command(CLI::App& app);
}
