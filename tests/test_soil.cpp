// Soil files: every dataset parses and carries its source; bad values are rejected with
// an error naming the file, the field and the value.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>

#include "engine/errors.hpp"
#include "io/soil_json.hpp"

namespace fs = std::filesystem;

namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("scm_test_soil_" + name + ".json");
  std::ofstream(p) << text;
  return p.string();
}

std::string errorOf(const std::string& path) {
  try {
    scm::io::readSoilFile(path);
  } catch (const scm::InputError& e) {
    return e.what();
  }
  return "";
}

const char* kGood = R"({"name": "t", "n": 0.63, "kc": 2370, "kphi": 63000, "c": 880, "phi": 24.8})";

}  // namespace

TEST(Soil, EveryDatasetParsesWithSourceAndConfidence) {
  int count = 0;
  for (const auto& e : fs::directory_iterator(fs::path(SCM_SOURCE_DIR) / "datasets/soils")) {
    if (e.path().extension() != ".json") continue;
    const auto rec = scm::io::readSoilFile(e.path().string());
    EXPECT_FALSE(rec.source.empty()) << e.path();
    EXPECT_FALSE(rec.confidence.empty()) << e.path();
    EXPECT_FALSE(rec.soil.name.empty()) << e.path();
    ++count;
  }
  EXPECT_GE(count, 8);
}

TEST(Soil, DegreesInFilesRadiansInCode) {
  const auto rec = scm::io::readSoilFile(writeTemp("good", kGood));
  EXPECT_NEAR(rec.soil.phi, 24.8 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(rec.soil.repose, rec.soil.phi);  // repose defaults to phi
}

TEST(Soil, OutOfRangeValuesNameFileFieldAndValue) {
  struct Bad {
    std::string text, field, value;
  };
  const std::vector<Bad> bad = {
      {R"({"n": 0, "kc": 1, "kphi": 1, "c": 1, "phi": 20})", "'n'", "0"},
      {R"({"n": 3.5, "kc": 1, "kphi": 1, "c": 1, "phi": 20})", "'n'", "3.5"},
      {R"({"n": 1, "kc": 1, "kphi": 1, "c": -2, "phi": 20})", "'c'", "-2"},
      {R"({"n": 1, "kc": 1, "kphi": 1, "c": 1, "phi": 90})", "'phi'", "90"},
      {R"({"n": 1, "kc": 1, "kphi": 1, "c": 1, "phi": -1})", "'phi'", "-1"},
      {R"({"n": 1, "kc": 1, "kphi": 1, "c": 1})", "'phi'", "missing"},
      {R"({"n": "x", "kc": 1, "kphi": 1, "c": 1, "phi": 20})", "'n'", "\"x\""},
      {R"({"n": NaN, "kc": 1, "kphi": 1, "c": 1, "phi": 20})", "json", "malformed"},
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const std::string path = writeTemp("bad" + std::to_string(i), bad[i].text);
    const std::string msg = errorOf(path);
    ASSERT_FALSE(msg.empty()) << bad[i].text;
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(bad[i].field), std::string::npos) << msg;
    EXPECT_NE(msg.find(bad[i].value), std::string::npos) << msg;
  }
}

TEST(Soil, MissingFileIsAnInputError) {
  EXPECT_THROW(scm::io::readSoilFile("/nonexistent/soil.json"), scm::InputError);
}

TEST(Soil, ValidateRejectsNaNDirectly) {
  scm::Soil s;
  s.kphi = 1;
  s.n = std::numeric_limits<double>::quiet_NaN();
  try {
    scm::validateSoil(s);
    FAIL();
  } catch (const scm::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos) << e.what();
  }
}
