// Subcommands end with a specific exit code by throwing ExitCode (main returns it).
#pragma once

namespace bodyskel::cli {
struct ExitCode {
  int value = 0;
};
}  // namespace bodyskel::cli
