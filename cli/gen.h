// `bodyskel gen`: synthetic bodies with exact ground-truth joints (datasets_gen/).
#pragma once

namespace CLI {
class App;
}

namespace bodyskel::cli {
void add_gen_command(CLI::App& app);
}
