// bodyskel: the command-line front end. It parses arguments, calls the engine and
// reports; all the work lives in the libraries.
#include "cli/batch.h"
#include "cli/extract.h"
#include "cli/gen.h"
#include "cli/info.h"
#include "core/error.h"
#include "core/huge_pages.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cstdio>

int main(int argc, char** argv) {
  bodyskel::restart_with_huge_pages(argv);  // first: before any thread or OpenCL
  CLI::App app{"bodyskel: finds the 21-joint skeleton of a standing human body in a triangle mesh"};
  app.require_subcommand(1);
  bodyskel::cli::add_info_command(app);
  bodyskel::cli::add_extract_command(app);
  bodyskel::cli::add_batch_command(app);
  bodyskel::cli::add_gen_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const bodyskel::cli::ExitCode& code) {
    return code.value;
  } catch (const bodyskel::Error& e) {
    fmt::print(stderr, "bodyskel: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "bodyskel: internal error: {}\n", e.what());
    return 1;
  }
  return 0;
}
