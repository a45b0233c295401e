// Strict scenes, the typo suggestion, the ASCII PLY check and the all-or-nothing output
// folder (docs/robustness.md). The command-line table (tests/cli/bad_inputs.py) covers the
// same end to end; these pin the pieces.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "engine/errors.hpp"
#include "io/json_fields.hpp"
#include "io/output_folder.hpp"
#include "io/ply_check.hpp"
#include "io/scene.hpp"
#include "tests/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using scm::testing::TempDir;
using scm::testing::writeFile;

const char* kScene = R"({"scenario": "press",
  "soil": {"n": 0.63, "kc": 2370, "kphi": 63000, "c": 880, "phi": 24.8},
  "terrain": {"spacing": 0.01, "size": [1, 1], "origin": [-0.5, -0.5]}, "dt": 0.01, "steps": 3,
  "bodies": [{"name": "b", "mesh": {"type": "probe", "diameter": 0.15}, "position": [0, 0, 0]}]})";

std::string errorOf(const std::string& path) {
  try {
    (void)scm::io::readScene(path);
  } catch (const scm::InputError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

TEST(StrictScene, AValidSceneReads) {
  TempDir t("strict");
  EXPECT_EQ(errorOf(writeFile(t.file("s.json"), kScene)), "");
}

// A wheel rig places and drives its wheel: the body's pose is used (orientation_deg turns the
// mesh into the rig's frame, position gives the start), its radius and width come from a
// generated wheel mesh, and what the rig would ignore (a twist, a motion, a y offset) is refused.
TEST(RigScene, TheWheelsPoseIsUsedOrRefusedNeverIgnored) {
  TempDir t("rig_scene");
  const std::string rig = R"({"scenario": "wheel_rig",
    "soil": {"n": 0.63, "kc": 2370, "kphi": 63000, "c": 880, "phi": 24.8},
    "terrain": {"spacing": 0.01, "size": [1, 0.4], "origin": [-0.3, -0.2]}, "dt": 0.01, "duration": 0.05,
    "rig": {"mass": 10, "speed": 0.1, "slip": 0.2},
    "bodies": [{"name": "wheel", "mesh": {"type": "wheel", "radius": 0.15, "width": 0.1}, "position": [-0.1, 0, 0.16]}]})";
  const scm::io::SceneSpec plain = scm::io::readScene(writeFile(t.file("plain.json"), rig));
  EXPECT_DOUBLE_EQ(plain.wheelRig().rig.radius, 0.15);  // from the mesh
  EXPECT_DOUBLE_EQ(plain.wheelRig().wheelWidth, 0.1);
  EXPECT_DOUBLE_EQ(plain.wheelRig().rig.startX, -0.1);
  EXPECT_DOUBLE_EQ(plain.wheelRig().rig.startZ, 0.16);  // from the position
  // Yawed 90 degrees, the axle runs along x: the mesh is turned, so its extent along x is the width.
  const scm::io::SceneSpec yawed = scm::io::readScene(
      writeFile(t.file("yawed.json"), replaced(rig, R"("position": [-0.1, 0, 0.16])",
                                               R"("position": [-0.1, 0, 0.16], "orientation_deg": [0, 0, 90])")));
  EXPECT_NEAR(plain.wheelRig().wheel.mesh.upper().y() - plain.wheelRig().wheel.mesh.lower().y(), 0.1, 1e-9);
  EXPECT_NEAR(yawed.wheelRig().wheel.mesh.upper().x() - yawed.wheelRig().wheel.mesh.lower().x(), 0.1, 1e-9);
  EXPECT_NEAR(yawed.wheelRig().wheel.mesh.upper().y() - yawed.wheelRig().wheel.mesh.lower().y(), 0.3, 1e-3);
  const struct {
    const char* add;
    const char* field;
  } refused[] = {{R"(, "velocity": [0.1, 0, 0])", "bodies[0].velocity"},
                 {R"(, "angular_velocity": [0, 1, 0])", "bodies[0].angular_velocity"},
                 {R"(, "motion": {"type": "constant"})", "bodies[0].motion"}};
  for (const auto& c : refused) {
    const std::string msg = errorOf(writeFile(
        t.file("refused.json"), replaced(rig, R"("position": [-0.1, 0, 0.16])", std::string(R"("position": [-0.1, 0, 0.16])") + c.add)));
    EXPECT_NE(msg.find(c.field), std::string::npos) << msg;
    EXPECT_NE(msg.find("drives its wheel"), std::string::npos) << msg;
  }
  const std::string off = errorOf(
      writeFile(t.file("off.json"), replaced(rig, R"("position": [-0.1, 0, 0.16])", R"("position": [-0.1, 0.05, 0.16])")));
  EXPECT_NE(off.find("bodies[0].position[1]"), std::string::npos) << off;
}

TEST(StrictScene, UnknownKeysAreRefusedAtEveryLevelWithTheNearestName) {
  TempDir t("strict");
  struct Case {
    const char *from, *to, *field, *near;
  } cases[] = {
      {"\"dt\": 0.01", "\"dt\": 0.01, \"optoins\": {}", "'optoins'", "'options'"},
      {"\"spacing\": 0.01", "\"spacing\": 0.01, \"spaceing\": 1", "'terrain.spaceing'", "'spacing'"},
      {"\"diameter\": 0.15", "\"diameter\": 0.15, \"diametre\": 1", "'bodies[0].mesh.diametre'", "'diameter'"},
      {"\"kphi\": 63000", "\"kphi\": 63000, \"kpih\": 1", "'soil.kpih'", "'kphi'"},
  };
  for (const Case& c : cases) {
    const std::string msg = errorOf(writeFile(t.file("s.json"), replaced(kScene, c.from, c.to)));
    EXPECT_NE(msg.find(c.field), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::string("did you mean ") + c.near), std::string::npos) << msg;
  }
  // Free text is allowed where documented, and nothing below it is checked.
  EXPECT_EQ(errorOf(writeFile(t.file("s.json"), replaced(kScene, "\"dt\": 0.01",
                                                         "\"dt\": 0.01, \"description\": {\"any\": [1, {\"x\": 2}]}"))),
            "");
}

TEST(StrictScene, AKeyGivenTwiceIsRefused) {
  TempDir t("strict");
  const std::string msg =
      errorOf(writeFile(t.file("s.json"), replaced(kScene, "\"diameter\": 0.15", "\"diameter\": 0.15, \"diameter\": 0.3")));
  EXPECT_NE(msg.find("'bodies[0].mesh.diameter'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("twice"), std::string::npos) << msg;
}

TEST(StrictScene, NearestKeyCountsATranspositionAsOneEditAndIgnoresFarNames) {
  const std::vector<std::string> known = {"options", "steps", "kphi", "png", "diameter"};
  EXPECT_EQ(scm::io::nearestKey("optoins", known), "options");
  EXPECT_EQ(scm::io::nearestKey("kpih", known), "kphi");
  EXPECT_EQ(scm::io::nearestKey("pgn", known), "png");
  EXPECT_EQ(scm::io::nearestKey("bananas", known), "");
  EXPECT_EQ(scm::io::nearestKey("x", known), "");
}

TEST(PlyCheck, AFaceLineMustHoldTheIndicesItDeclares) {
  TempDir t("ply");
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_NO_THROW(scm::io::checkPly(writeFile(t.file("ok.ply"), head + "3 0 1 2\n")));
  EXPECT_THROW(scm::io::checkPly(writeFile(t.file("a.ply"), head + "255 0 1 2\n")), scm::InputError);
  EXPECT_THROW(scm::io::checkPly(writeFile(t.file("b.ply"), head + "3 0 1\n")), scm::InputError);
  EXPECT_THROW(scm::io::checkPly(writeFile(t.file("c.ply"), head)), scm::InputError);  // the face is missing
  // Binary PLY is left to assimp.
  EXPECT_NO_THROW(scm::io::checkPly(writeFile(t.file("d.ply"), "ply\nformat binary_little_endian 1.0\nend_header\n")));
}

TEST(OutputFolder, AFinishedRunReplacesTheOldFolderAndAFailedOneLeavesIt) {
  TempDir t("outdir");
  const std::string out = t.file("out");
  {
    scm::io::OutputFolder f(out);
    writeFile((fs::path(f.path()) / "summary.json").string(), "{\"run\": 1}");
    f.commit();
  }
  ASSERT_TRUE(fs::exists(fs::path(out) / "summary.json"));
  {
    scm::io::OutputFolder f(out);  // an earlier run's folder may be replaced
    writeFile((fs::path(f.path()) / "summary.json").string(), "{\"run\": 2}");
    writeFile((fs::path(f.path()) / "half.vdb").string(), "x");
    // not committed: the run failed
  }
  std::ifstream in(fs::path(out) / "summary.json");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text, "{\"run\": 1}");
  EXPECT_FALSE(fs::exists(fs::path(out) / "half.vdb"));
  std::size_t hidden = 0;
  for (const auto& e : fs::directory_iterator(t.path())) hidden += e.path().filename().string()[0] == '.';
  EXPECT_EQ(hidden, 0u);  // no temporary folder left
}

TEST(OutputFolder, RefusesAFileAForeignFolderAndTheCurrentFolder) {
  TempDir t("outdir");
  writeFile(t.file("file"), "x");
  EXPECT_THROW(scm::io::OutputFolder f(t.file("file")), scm::InputError);
  fs::create_directories(t.file("mine"));
  writeFile(t.file("mine/notes.txt"), "keep");
  EXPECT_THROW(scm::io::OutputFolder f(t.file("mine")), scm::InputError);
  EXPECT_TRUE(fs::exists(t.file("mine/notes.txt")));
  EXPECT_THROW(scm::io::OutputFolder f("."), scm::InputError);
  EXPECT_THROW(scm::io::OutputFolder f(""), scm::InputError);
}

}  // namespace
