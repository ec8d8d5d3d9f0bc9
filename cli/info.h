// `bodyskel info MESH [--json]`: what a mesh file holds, as the engine sees it after
// loading (welded, cleaned): counts, bounding box, topology, declared frame, load time.
#pragma once

namespace CLI {
class App;
}

namespace bodyskel::cli {
void add_info_command(CLI::App& app);
}
