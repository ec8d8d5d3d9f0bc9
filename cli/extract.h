// `bodyskel extract`: one mesh to joints.json and the rigged files.
#pragma once

namespace CLI {
class App;
}

namespace bodyskel::cli {
void add_extract_command(CLI::App& app);
}
