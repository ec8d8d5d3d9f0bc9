// Batch mode (pipeline/batch.h, cli/batch.cpp) on a small generated archive: three
// synthetic bodies in nested folders and three inputs that must fail on their own (a
// truncated PLY, an empty file, a sphere), plus a file that is no mesh.
#include "core/error.h"
#include "datasets_gen/synthetic_body.h"
#include "io/mesh_io.h"
#include "pipeline/batch.h"
#include "tests/bvh/shapes.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

extern char** environ;

namespace bodyskel {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::UnorderedElementsAre;

fs::path scratch_root() {
  static const fs::path root = [] {
    const fs::path p = fs::path(BODYSKEL_BINARY_DIR) / "test_batch_scratch" / std::to_string(getpid());
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
  }();
  return root;
}

// The scratch folder goes when the test program ends (each ctest process has its own).
struct RemoveScratch : ::testing::Environment {
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(scratch_root(), ec);
  }
};
const auto* const kRemoveScratch = ::testing::AddGlobalTestEnvironment(new RemoveScratch);

void write_text(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// The archive, built once: IN/a/body1.ply, IN/a/b/body2.obj, IN/body3.ply (good);
// IN/bad/corrupt.ply (binary PLY cut in half), IN/bad/empty.obj, IN/bad/sphere.ply
// (a closed mesh, but no body); IN/notes.txt (not a mesh: ignored).
const fs::path& archive() {
  static const fs::path in = [] {
    const fs::path dir = scratch_root() / "in";
    auto body = [](uint64_t seed, uint32_t triangles) {
      GenOptions gen;
      gen.target_triangles = triangles;
      return generate_body(random_body_params(seed), gen).mesh;
    };
    fs::create_directories(dir / "a" / "b");
    fs::create_directories(dir / "bad");
    save_mesh((dir / "a" / "body1.ply").string(), body(1, 8000));
    save_mesh((dir / "a" / "b" / "body2.obj").string(), body(2, 12000));
    save_mesh((dir / "body3.ply").string(), body(3, 16000));
    const fs::path corrupt = dir / "bad" / "corrupt.ply";
    save_mesh(corrupt.string(), body(4, 8000));
    fs::resize_file(corrupt, fs::file_size(corrupt) / 2);
    write_text(dir / "bad" / "empty.obj", "");
    save_mesh((dir / "bad" / "sphere.ply").string(), shapes::uv_sphere(Vec3(0, 0, 0), 1.0f, 40, 80));
    write_text(dir / "notes.txt", "not a mesh\n");
    return dir;
  }();
  return in;
}

const LevelSetEngine& engine() {
  static const std::unique_ptr<LevelSetEngine> e = make_level_set_engine(Backend::OpenCL);
  return *e;
}

struct Report {
  std::map<std::string, nlohmann::json> items;  // by input path relative to the archive
  nlohmann::json summary;
  size_t lines = 0;
};

Report read_report(const fs::path& out, const fs::path& in = archive()) {
  Report r;
  std::ifstream file(out / "report.jsonl");
  std::string line;
  while (std::getline(file, line)) {
    ++r.lines;
    nlohmann::json j = nlohmann::json::parse(line);
    if (j.contains("summary")) {
      r.summary = j["summary"];
    } else {
      const std::string key = fs::path(j["input"].get<std::string>()).lexically_relative(in).generic_string();
      EXPECT_FALSE(r.items.count(key)) << "two report lines for " << key;
      r.items[key] = j;
    }
  }
  return r;
}

BatchOptions options(const fs::path& in, const fs::path& out) {
  BatchOptions o;
  o.input = in.string();
  o.out_dir = out.string();
  o.jobs = 2;
  // Keep the tests about batch mode: the rigged files have their own tests.
  o.outputs.glb = o.outputs.dae = o.outputs.bvh = o.outputs.svg = false;
  return o;
}

fs::path fresh_out(const std::string& name) {
  const fs::path out = scratch_root() / name;
  fs::remove_all(out);
  return out;
}

std::vector<std::string> keys(const std::vector<BatchInput>& inputs) {
  std::vector<std::string> k;
  for (const BatchInput& i : inputs) k.push_back(i.key);
  return k;
}

TEST(CollectInputs, FolderIsSearchedRecursivelyForMeshesSortedAndSkipsTheOutputFolder) {
  const fs::path in = scratch_root() / "collect";
  for (const char* f : {"z.ply", "a/y.obj", "a/b/x.stl", "m.off", "s.glb", "t.gltf", "u.dae", "readme.md"})
    write_text(in / f, "x");
  write_text(in / "out" / "old" / "rig.glb", "x");  // a result of an earlier run, inside IN
  const std::vector<BatchInput> inputs = collect_inputs(in.string(), (in / "out").string());
  EXPECT_THAT(keys(inputs), ElementsAre("a/b/x", "a/y", "m", "s", "t", "u", "z"));
  EXPECT_EQ(inputs[0].path, (in / "a" / "b" / "x.stl").string());
  EXPECT_EQ(collect_inputs(in.string()).size(), 8u) << "without skip_dir the old result is an input";
}

TEST(CollectInputs, CollidingKeysKeepTheirExtension) {
  const fs::path in = scratch_root() / "collide";
  for (const char* f : {"x.ply", "x.obj", "y.ply", "y/z.ply"}) write_text(in / f, "x");
  // x.ply and x.obj would share OUT/x; y would be both a result and the folder of y/z.
  EXPECT_THAT(keys(collect_inputs(in.string())), ElementsAre("x.obj", "x.ply", "y.ply", "y/z"));
}

TEST(CollectInputs, ManifestPathsAreRelativeToItsFolderWithComments) {
  const fs::path dir = scratch_root() / "manifest";
  write_text(dir / "lists" / "all.txt",
             "# scans of day 1\n"
             "\n"
             "day1/p01.ply\r\n"
             "  day1/sub/p02.obj  \n"
             "../elsewhere/p03.stl\n"
             "day1/p01.ply\n");  // listed twice: one input
  const std::vector<BatchInput> inputs = collect_inputs((dir / "lists" / "all.txt").string());
  ASSERT_EQ(inputs.size(), 3u);
  EXPECT_EQ(inputs[0].path, fs::absolute(dir / "elsewhere" / "p03.stl").lexically_normal().string());
  EXPECT_EQ(inputs[0].key, fs::absolute(dir / "elsewhere" / "p03").lexically_normal().relative_path().generic_string());
  EXPECT_EQ(inputs[1].key, "day1/p01");
  EXPECT_EQ(inputs[2].key, "day1/sub/p02");
}

TEST(CollectInputs, MissingOrEmptyInputIsAnInputError) {
  EXPECT_THROW(collect_inputs((scratch_root() / "no-such-folder").string()), InputError);
  fs::create_directories(scratch_root() / "empty-folder");
  write_text(scratch_root() / "empty-folder" / "readme.txt", "x");
  EXPECT_THROW(collect_inputs((scratch_root() / "empty-folder").string()), InputError);
  write_text(scratch_root() / "empty-manifest.txt", "# nothing\n\n");
  EXPECT_THROW(collect_inputs((scratch_root() / "empty-manifest.txt").string()), InputError);
}

// The whole archive: the good bodies succeed, each bad file fails alone with its kind.
TEST(RunBatch, GoodInputsSucceedAndEachBadOneFailsAlone) {
  const fs::path out = fresh_out("run");
  std::vector<BatchProgress> seen;
  const BatchSummary s = run_batch(options(archive(), out), engine(), [&](const BatchProgress& p) {
    if (p.item) seen.push_back(p);
  });
  EXPECT_EQ(s.total, 6u);
  EXPECT_EQ(s.ok, 3u) << "the synthetic bodies must all extract (see report.jsonl in " << out << ")";
  EXPECT_EQ(s.failed, 3u);
  EXPECT_EQ(s.skipped, 0u);
  EXPECT_EQ(s.exit_code(), 1);
  EXPECT_GT(s.triangles, 30000u);
  ASSERT_EQ(seen.size(), 6u);
  EXPECT_EQ(seen.back().done, 6u);
  EXPECT_EQ(seen.back().failed, 3u);

  const Report r = read_report(out);
  EXPECT_EQ(r.lines, 7u);
  ASSERT_EQ(r.items.size(), 6u);
  for (const char* good : {"a/body1.ply", "a/b/body2.obj", "body3.ply"}) {
    const nlohmann::json& j = r.items.at(good);
    EXPECT_EQ(j["status"], "ok") << good << ": " << j.dump();
    EXPECT_GT(j["triangles"].get<uint32_t>(), 5000u);
    for (const char* stage : {"load", "orientation", "smoothing", "segmentation", "curve_skeleton", "joints", "outputs"})
      EXPECT_TRUE(j["timings"].contains(stage)) << good << " lacks the timing of " << stage;
    EXPECT_TRUE(j["warnings"].is_array());
  }
  EXPECT_EQ(r.items.at("bad/corrupt.ply")["error_kind"], "input");
  EXPECT_EQ(r.items.at("bad/empty.obj")["error_kind"], "input");
  EXPECT_EQ(r.items.at("bad/sphere.ply")["error_kind"], "not_humanoid");
  for (const char* bad : {"bad/corrupt.ply", "bad/empty.obj", "bad/sphere.ply"}) {
    EXPECT_EQ(r.items.at(bad)["status"], "failed");
    EXPECT_FALSE(r.items.at(bad)["error"].get<std::string>().empty());
  }
  EXPECT_EQ(r.summary["total"], 6);
  EXPECT_EQ(r.summary["ok"], 3);
  EXPECT_EQ(r.summary["failed"], 3);
  EXPECT_EQ(r.summary["slowest"].size(), 5u);

  // Layout IN/a/b/body2.obj -> OUT/a/b/body2/, complete; no folder for a failure; no temporaries.
  for (const char* key : {"a/body1", "a/b/body2", "body3"}) {
    std::ifstream f(out / key / "joints.json");
    ASSERT_TRUE(f) << key;
    const nlohmann::json joints = nlohmann::json::parse(f);
    EXPECT_EQ(joints["joints"].size(), 21u);
    EXPECT_TRUE(fs::is_regular_file(out / key / "curve_skeleton.obj"));
  }
  EXPECT_FALSE(fs::exists(out / "bad"));
  EXPECT_FALSE(fs::exists(out / ".bodyskel-tmp"));
}

TEST(RunBatch, ResumeSkipsExactlyTheCompleteResultsAndRedoesAHalfWrittenOne) {
  const fs::path out = fresh_out("resume");
  const BatchOptions opt = options(archive(), out);
  ASSERT_EQ(run_batch(opt, engine()).ok, 3u);

  // What a kill leaves: a folder without joints.json (as an extract writing in place
  // would), and a temporary folder.
  fs::remove(out / "a" / "b" / "body2" / "joints.json");
  ASSERT_TRUE(fs::exists(out / "a" / "b" / "body2" / "curve_skeleton.obj"));
  write_text(out / ".bodyskel-tmp" / "1" / "curve_skeleton.obj", "half");
  write_text(out / "a" / "body1" / "marker", "kept");  // must survive a skip

  BatchOptions again = opt;
  again.resume = true;
  const BatchSummary s = run_batch(again, engine());
  EXPECT_EQ(s.skipped, 2u);
  EXPECT_EQ(s.ok, 1u);
  EXPECT_EQ(s.failed, 3u) << "failed inputs have no result, so they are retried";
  EXPECT_EQ(s.exit_code(), 1);
  const Report r = read_report(out);
  EXPECT_EQ(r.items.at("a/body1.ply")["status"], "skipped");
  EXPECT_EQ(r.items.at("body3.ply")["status"], "skipped");
  EXPECT_EQ(r.items.at("a/b/body2.obj")["status"], "ok");
  EXPECT_TRUE(fs::is_regular_file(out / "a" / "b" / "body2" / "joints.json"));
  EXPECT_TRUE(fs::exists(out / "a" / "body1" / "marker"));
  EXPECT_FALSE(fs::exists(out / ".bodyskel-tmp"));

  // Without --resume every result is redone and replaced as a whole.
  const BatchSummary redo = run_batch(opt, engine());
  EXPECT_EQ(redo.ok, 3u);
  EXPECT_EQ(redo.skipped, 0u);
  EXPECT_FALSE(fs::exists(out / "a" / "body1" / "marker"));
}

TEST(RunBatch, AFailingInputRemovesItsOlderResult) {
  const fs::path out = fresh_out("stale");
  write_text(out / "sphere" / "joints.json", "{}");  // from a run on an older file
  const BatchSummary s = run_batch(options(archive() / "bad", out), engine());
  EXPECT_EQ(s.failed, 3u);
  EXPECT_FALSE(fs::exists(out / "sphere"));
}

TEST(RunBatch, ManifestInputWithAMissingEntry) {
  const fs::path out = fresh_out("manifest-run");
  const fs::path manifest = archive() / "list.txt";
  write_text(manifest, "# two bodies and a file that is not there\na/body1.ply\nbody3.ply\nmissing/gone.ply\n");
  BatchOptions opt = options(manifest, out);
  opt.jobs = 1;
  const BatchSummary s = run_batch(opt, engine());
  fs::remove(manifest);
  EXPECT_EQ(s.total, 3u);
  EXPECT_EQ(s.ok, 2u);
  EXPECT_EQ(s.failed, 1u);
  EXPECT_TRUE(fs::is_regular_file(out / "a" / "body1" / "joints.json"));
  EXPECT_TRUE(fs::is_regular_file(out / "body3" / "joints.json"));
  EXPECT_FALSE(fs::exists(out / "missing"));
  EXPECT_EQ(read_report(out).items.at("missing/gone.ply")["error_kind"], "input");
}

// A budget smaller than any file: every file runs alone (and the batch still finishes).
TEST(RunBatch, TinyMemoryBudgetRunsFilesOneAtATime) {
  const fs::path out = fresh_out("budget");
  BatchOptions opt = options(archive(), out);
  opt.memory_budget = 1;
  const BatchSummary s = run_batch(opt, engine());
  EXPECT_EQ(s.ok, 3u);
  EXPECT_EQ(s.failed, 3u);
}

TEST(RunBatch, AllGoodIsExitCodeZero) {
  const fs::path out = fresh_out("good");
  const BatchSummary s = run_batch(options(archive() / "a", out), engine());
  EXPECT_EQ(s.total, 2u);
  EXPECT_EQ(s.ok, 2u);
  EXPECT_EQ(s.exit_code(), 0);
  EXPECT_TRUE(fs::is_regular_file(out / "b" / "body2" / "joints.json"));
}

// The command line: exit codes 0 / 1 / 2. Spawned (fork + exec in one step), never forked.
int run_cli(const std::vector<std::string>& args) {
  std::vector<std::string> all = {std::string(BODYSKEL_BINARY_DIR) + "/bodyskel", "batch", "-q"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(BatchCli, ExitCodes) {
  const fs::path out = fresh_out("cli");
  EXPECT_EQ(run_cli({(archive() / "a").string(), "--out", (out / "good").string(), "--no-glb", "--no-dae"}), 0);
  EXPECT_TRUE(fs::is_regular_file(out / "good" / "body1" / "joints.json"));
  EXPECT_TRUE(fs::is_regular_file(out / "good" / "body1" / "body1.bvh"));
  EXPECT_EQ(run_cli({(archive() / "bad").string(), "--out", (out / "bad").string(), "--jobs", "1"}), 1);
  EXPECT_EQ(run_cli({(scratch_root() / "no-such-folder").string(), "--out", (out / "x").string()}), 2);
  EXPECT_EQ(run_cli({(archive() / "a").string()}), 2) << "--out is required";
}

}  // namespace
}  // namespace bodyskel
