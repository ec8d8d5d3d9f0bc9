#include "datasets_gen/synthetic_body.h"

#include "core/error.h"
#include "io/mesh_io.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace bodyskel {
namespace {

namespace fs = std::filesystem;

std::string scratch(const std::string& name) {
  fs::path p = fs::path(BODYSKEL_BINARY_DIR) / "test_tmp" / "datasets_gen" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

SyntheticBody small_body(OutputFrame frame = {}) {
  GenOptions g;
  g.target_triangles = 5000;
  g.frame = frame;
  return generate_body(random_body_params(9), g);
}

TEST(WriteBody, EveryFormatRoundTripsThroughLoadMesh) {
  OutputFrame frame;
  frame.up = SignedAxis{Axis::Z, 1};
  frame.units = Units::Cm;
  const SyntheticBody b = small_body(frame);
  const std::string dir = scratch("formats");
  for (const char* fmt : {"ply", "obj", "stl", "dae"}) {
    write_body(b, dir + "/" + fmt, fmt);
    Mesh m = load_mesh(dir + "/" + fmt + "/mesh." + fmt);
    EXPECT_EQ(m.triangle_count(), b.mesh.triangle_count()) << fmt;
    EXPECT_EQ(m.vertex_count(), b.mesh.vertex_count()) << fmt << ": welding merged distinct vertices?";
    Aabb x = bounds(m), y = bounds(b.mesh);
    EXPECT_LT((x.lo - y.lo).norm() + (x.hi - y.hi).norm(), 1e-3f) << fmt;
    if (std::string(fmt) == "dae") {
      ASSERT_TRUE(m.meta.declared_up.has_value());
      EXPECT_EQ(*m.meta.declared_up, frame.up);
      ASSERT_TRUE(m.meta.unit_meters.has_value());
      EXPECT_NEAR(*m.meta.unit_meters, 0.01, 1e-9);
    }
  }
  EXPECT_THROW(write_body(b, dir + "/x", "fbx"), OutputError);
}

TEST(WriteBody, GroundTruthHasTheRealDatasetLayout) {
  const SyntheticBody b = small_body();
  const std::string dir = scratch("gt");
  write_body(b, dir, "obj");
  nlohmann::json g = nlohmann::json::parse(slurp(dir + "/joints_gt.json"));
  for (const char* key : {"up_axis", "units", "joints", "parents", "semantic", "frame", "source", "notes", "generator"})
    EXPECT_TRUE(g.contains(key)) << key;
  EXPECT_EQ(g["up_axis"], "y");
  EXPECT_EQ(g["units"], "metre");
  EXPECT_EQ(g["frame"]["forward"], "+z");
  EXPECT_EQ(g["frame"]["anatomical_left"], "+x");
  EXPECT_EQ(g["frame"]["source_l_is_anatomical_left"], true);
  ASSERT_EQ(g["joints"].size(), size_t(kJointCount));
  for (int j = 0; j < kJointCount; ++j) {
    auto v = g["joints"][std::string(joint_name(Joint(j)))];
    EXPECT_EQ(v[0].get<float>(), b.joints.position[j].x());
    EXPECT_EQ(v[2].get<float>(), b.joints.position[j].z());
  }
  // score.py's roles, each naming one of our joints.
  EXPECT_EQ(g["semantic"]["hip"], "pelvis");
  EXPECT_EQ(g["semantic"]["l_upper_leg"], "left_hip");
  EXPECT_EQ(g["semantic"]["r_ankle"], "right_ankle");
  EXPECT_EQ(g["semantic"].size(), 21u);
  for (auto& [role, name] : g["semantic"].items()) EXPECT_TRUE(g["joints"].contains(name.get<std::string>())) << role;
  EXPECT_EQ(g["parents"]["left_elbow"], "left_shoulder");
  EXPECT_EQ(g["generator"]["mesh"]["triangles"], b.mesh.triangle_count());
}

TEST(WriteArchive, ManifestListsEveryBodyAndBytesRepeat) {
  ArchiveOptions o;
  o.count = 3;
  o.seed = 77;
  o.gen.target_triangles = 2000;
  o.gen.artefacts = Artefacts::all();
  o.artefact_probability = 0.5f;
  o.random_frame = true;
  o.format = "ply";
  const std::string first = scratch("archive_a");
  o.out_dir = first;
  ArchiveResult a = write_archive(o);
  EXPECT_EQ(slurp(a.manifest), "body_0000/mesh.ply\nbody_0001/mesh.ply\nbody_0002/mesh.ply\n");
  o.out_dir = scratch("archive_b");
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    write_archive(o);
  }
  for (const std::string& n : a.names)
    for (const char* f : {"/mesh.ply", "/joints_gt.json"}) {
      std::string x = slurp(first + "/" + n + f);
      std::string y = slurp(o.out_dir + "/" + n + f);
      EXPECT_FALSE(x.empty());
      EXPECT_EQ(x, y) << n << f;
    }
  ArchiveOptions bad = o;
  bad.format = "fbx";
  EXPECT_THROW(write_archive(bad), OutputError);
  bad = o;
  bad.count = 0;
  EXPECT_THROW(write_archive(bad), InputError);
}

// score.py --set reads a synthetic set unchanged: the ground truth as prediction scores 0.
TEST(WriteArchive, ScorePyScoresTheSetUnchanged) {
  const std::string score = std::string(BODYSKEL_SHARED_DIR) + "/tools/score.py";
  if (!fs::exists(score) || std::system("python3 --version > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "needs python3 and " << score;
  ArchiveOptions o;
  o.count = 2;
  o.gen.target_triangles = 3000;
  o.random_frame = true;
  o.out_dir = scratch("scored/set");
  ArchiveResult a = write_archive(o);
  const std::string pred = scratch("scored/pred");
  for (const std::string& n : a.names) {
    nlohmann::json g = nlohmann::json::parse(slurp(o.out_dir + "/" + n + "/joints_gt.json"));
    fs::create_directories(pred + "/" + n);
    std::ofstream(pred + "/" + n + "/joints.json") << nlohmann::json{{"joints", g["joints"]}}.dump();
  }
  FILE* p = popen(("python3 " + score + " --set " + o.out_dir + " " + pred + " --json").c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  ASSERT_EQ(pclose(p), 0) << out;
  nlohmann::json r = nlohmann::json::parse(out);
  EXPECT_EQ(r["summary"]["scored"], 2);
  EXPECT_TRUE(r["summary"]["failed"].empty());
  EXPECT_NEAR(r["summary"]["mean_core"].get<double>(), 0.0, 1e-9);
  for (auto& row : r["rows"]) EXPECT_EQ(row["joints_scored"], 21);
}

}  // namespace
}  // namespace bodyskel
