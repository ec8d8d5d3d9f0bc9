#include "cli/gen.h"

#include "core/error.h"

#include <CLI/CLI.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace bodyskel {
namespace {

namespace fs = std::filesystem;

void run(std::vector<std::string> args) {
  CLI::App app{"test"};
  cli::add_gen_command(app);
  args.insert(args.begin(), "gen");
  std::reverse(args.begin(), args.end());  // CLI11 takes the vector in reverse order
  app.parse(args);
}

TEST(CliGen, WritesAnArchiveWithManifest) {
  const fs::path out = fs::path(BODYSKEL_BINARY_DIR) / "test_tmp" / "datasets_gen" / "cli";
  fs::remove_all(out);
  run({"--out", out.string(), "--count", "2", "--tris", "2000", "--seed", "5", "--pose", "down", "--artefacts",
       "noise,holes", "--format", "stl", "--up", "z", "--units", "mm", "--yaw", "90", "--touch", "hands_on_thighs", "--knees-together", "--hair", "pigtails", "-q"});
  std::ifstream m(out / "manifest.txt");
  std::stringstream s;
  s << m.rdbuf();
  EXPECT_EQ(s.str(), "body_0000/mesh.stl\nbody_0001/mesh.stl\n");
  for (const char* n : {"body_0000", "body_0001"}) {
    EXPECT_TRUE(fs::exists(out / n / "mesh.stl"));
    std::ifstream f(out / n / "joints_gt.json");
    nlohmann::json g = nlohmann::json::parse(f);
    EXPECT_EQ(g["up_axis"], "z");
    EXPECT_EQ(g["units"], "millimetre");
    EXPECT_EQ(g["frame"]["forward"], "+x");
    EXPECT_EQ(g["generator"]["body"]["pose"], "down");
    EXPECT_EQ(g["generator"]["body"]["touch"], "hands_on_thighs");
    EXPECT_EQ(g["generator"]["body"]["knees_together"], true);
    EXPECT_EQ(g["generator"]["body"]["hair"], "pigtails");
    EXPECT_EQ(g["generator"]["artefacts"]["enabled"], "noise,holes");
  }
}

TEST(CliGen, RejectsBadArguments) {
  EXPECT_THROW(run({"--count", "1"}), CLI::RequiredError);
  EXPECT_THROW(run({"--out", "x", "--pose", "sideways"}), CLI::ValidationError);
  EXPECT_THROW(run({"--out", "x", "--tris", "10"}), CLI::ValidationError);
  EXPECT_THROW(run({"--out", "x", "--format", "fbx"}), CLI::ValidationError);
  EXPECT_THROW(run({"--out", "x", "--touch", "knees"}), CLI::ValidationError);
  EXPECT_THROW(run({"--out", "x", "--hair", "bun"}), CLI::ValidationError);
  const fs::path out = fs::path(BODYSKEL_BINARY_DIR) / "test_tmp" / "datasets_gen" / "cli_bad";
  EXPECT_THROW(run({"--out", out.string(), "--artefacts", "mud", "--tris", "1000"}), InputError);
}

}  // namespace
}  // namespace bodyskel
