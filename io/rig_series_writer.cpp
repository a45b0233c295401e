#include "io/rig_series_writer.hpp"

#include <filesystem>

#include "engine/errors.hpp"
#include "io/csv_row.hpp"
#include "io/temporary_path.hpp"

namespace scm::io {
namespace {

namespace fs = std::filesystem;

}  // namespace

CaseSeriesWriter::CaseSeriesWriter(const std::string& dir, const char* name, const char* header,
                                   const std::vector<double>& caseSlips, int every)
    : dir_(dir), name_(name), header_(header), every_(every < 1 ? 1 : every) {
  parts_.resize(caseSlips.size());
  for (std::size_t c = 0; c < parts_.size(); ++c) {
    Part& p = parts_[c];
    p.slip = caseSlips[c];
    p.path = temporarySibling(fs::path(dir) / (std::string(name_) + ".part" + std::to_string(c))).string();
    p.file = std::fopen(p.path.c_str(), "wb");
    if (!p.file) {
      close();
      throwInput(p.path, "output", name_, "cannot write file");
    }
  }
}

CaseSeriesWriter::~CaseSeriesWriter() {
  close();
  for (const Part& p : parts_) {
    std::error_code ec;
    fs::remove(p.path, ec);
  }
}

void CaseSeriesWriter::close() {
  for (Part& p : parts_)
    if (p.file) {
      std::fclose(p.file);
      p.file = nullptr;
    }
}

bool CaseSeriesWriter::due(std::size_t c) { return parts_[c].step++ % std::size_t(every_) == 0; }

RigSeriesWriter::RigSeriesWriter(const std::string& dir, const std::vector<double>& caseSlips, int every,
                                 std::vector<std::string> soilLabels)
    : CaseSeriesWriter(dir, "rig_series.csv",
                       "slip,time_s,x_m,z_m,drawbar_pull_N,torque_Nm,vertical_force_N,sinkage_m,wheel_slip,soil,"
                       "other_soil_force_share",
                       caseSlips, every),
      labels_(std::move(soilLabels)) {
  if (labels_.empty()) labels_.push_back("default");
}

void RigSeriesWriter::add(std::size_t c, const RigSample& s) {
  if (!due(c)) return;
  // 10 significant digits, what the other CSV writers' setprecision(10) gives.
  CsvRow row;
  row.number(slipOf(c)).number(s.time).number(s.x).number(s.z).number(s.drawbarPull).number(s.torque);
  row.number(s.verticalForce).number(s.sinkage).number(s.slip);
  row.text(std::size_t(s.soil) < labels_.size() ? labels_[std::size_t(s.soil)] : "default").number(s.otherSoilShare);
  row.write(fileOf(c));
}

namespace {
std::string roverHeader() {
  std::string h = "slip,time_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,speed_m_per_s,yaw_rate_rad_per_s,tether_force_N";
  for (int k = 0; k < 6; ++k) {
    const std::string n = std::to_string(k);
    h += ",fz" + n + "_N,sinkage" + n + "_m,fx" + n + "_N,fy" + n + "_N,steer" + n + "_rad,omega" + n + "_rad_per_s";
  }
  return h;
}
}  // namespace

RoverSeriesWriter::RoverSeriesWriter(const std::string& dir, const std::vector<double>& caseSlips, int every)
    : CaseSeriesWriter(dir, "rover_series.csv", [] {
        static const std::string h = roverHeader();
        return h.c_str();
      }(), caseSlips, every) {}

void RoverSeriesWriter::add(std::size_t c, const RoverState& s, const std::vector<RigWheelSample>& wheels) {
  if (!due(c)) return;
  CsvRow row;
  row.number(slipOf(c)).number(s.time).number(s.position.x()).number(s.position.y()).number(s.position.z());
  row.number(s.roll).number(s.pitch).number(s.yaw).number(s.speed).number(s.yawRate).number(s.tetherForce);
  for (std::size_t k = 0; k < 6; ++k) {
    const RigWheelSample w = k < wheels.size() ? wheels[k] : RigWheelSample{};
    row.number(w.verticalForce).number(w.sinkage).number(w.drawbarPull).number(w.lateralForce);
    row.number(k < s.steer.size() ? s.steer[k] : 0.0).number(k < s.omega.size() ? s.omega[k] : 0.0);
  }
  row.write(fileOf(c));
}

std::string CaseSeriesWriter::finish() {
  const fs::path final = fs::path(dir_) / name_;
  const fs::path tmp = temporarySibling(final);
  std::FILE* out = std::fopen(tmp.c_str(), "wb");
  if (!out) throwInput(tmp.string(), "output", name_, "cannot write file");
  std::fputs(header_, out);
  std::fputc('\n', out);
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
    throwInput(tmp.string(), "output", name_, "cannot write file");
  }
  std::error_code ec;
  fs::rename(tmp, final, ec);
  if (ec) throwInput(final.string(), "output", name_, "cannot move file into place: " + ec.message());
  return final.string();
}

}  // namespace scm::io
