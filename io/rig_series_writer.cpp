#include "io/rig_series_writer.hpp"

#include <filesystem>

#include "engine/errors.hpp"
#include "io/csv_row.hpp"
#include "io/temporary_path.hpp"

namespace scm::io {
namespace {

namespace fs = std::filesystem;
constexpr const char* kName = "rig_series.csv";

}  // namespace

RigSeriesWriter::RigSeriesWriter(const std::string& dir, const std::vector<double>& caseSlips, int every,
                                 std::vector<std::string> soilLabels)
    : dir_(dir), every_(every < 1 ? 1 : every), labels_(std::move(soilLabels)) {
  if (labels_.empty()) labels_.push_back("default");
  parts_.resize(caseSlips.size());
  for (std::size_t c = 0; c < parts_.size(); ++c) {
    Part& p = parts_[c];
    p.slip = caseSlips[c];
    p.path = temporarySibling(fs::path(dir) / (std::string(kName) + ".part" + std::to_string(c))).string();
    p.file = std::fopen(p.path.c_str(), "wb");
    if (!p.file) {
      close();
      throwInput(p.path, "output", kName, "cannot write file");
    }
  }
}

RigSeriesWriter::~RigSeriesWriter() {
  close();
  for (const Part& p : parts_) {
    std::error_code ec;
    fs::remove(p.path, ec);
  }
}

void RigSeriesWriter::close() {
  for (Part& p : parts_)
    if (p.file) {
      std::fclose(p.file);
      p.file = nullptr;
    }
}

void RigSeriesWriter::add(std::size_t c, const RigSample& s) {
  Part& p = parts_[c];
  if (p.step++ % std::size_t(every_) != 0) return;
  // 10 significant digits, what the other CSV writers' setprecision(10) gives.
  CsvRow row;
  row.number(p.slip).number(s.time).number(s.x).number(s.z).number(s.drawbarPull).number(s.torque);
  row.number(s.verticalForce).number(s.sinkage).number(s.slip);
  row.text(std::size_t(s.soil) < labels_.size() ? labels_[std::size_t(s.soil)] : "default").number(s.otherSoilShare);
  row.write(p.file);
}

std::string RigSeriesWriter::finish() {
  const fs::path final = fs::path(dir_) / kName;
  const fs::path tmp = temporarySibling(final);
  std::FILE* out = std::fopen(tmp.c_str(), "wb");
  if (!out) throwInput(tmp.string(), "output", kName, "cannot write file");
  std::fputs("slip,time_s,x_m,z_m,drawbar_pull_N,torque_Nm,vertical_force_N,sinkage_m,wheel_slip,soil,other_soil_force_share\n", out);
  bool ok = true;
  std::vector<char> buffer(1 << 16);
  for (Part& p : parts_) {
    ok = std::fclose(p.file) == 0 && ok;
    p.file = std::fopen(p.path.c_str(), "rb");
    ok = ok && p.file;
    for (std::size_t n; ok && (n = std::fread(buffer.data(), 1, buffer.size(), p.file)) > 0;)
      ok = std::fwrite(buffer.data(), 1, n, out) == n;
  }
  ok = std::fclose(out) == 0 && ok;
  if (!ok) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throwInput(tmp.string(), "output", kName, "cannot write file");
  }
  std::error_code ec;
  fs::rename(tmp, final, ec);
  if (ec) throwInput(final.string(), "output", kName, "cannot move file into place: " + ec.message());
  return final.string();
}

}  // namespace scm::io
