#include "io/prescribed_series_writer.hpp"

#include <algorithm>
#include <filesystem>

#include "engine/errors.hpp"
#include "io/csv_row.hpp"
#include "io/temporary_path.hpp"

namespace scm::io {
namespace {

namespace fs = std::filesystem;
constexpr const char* kName = "series.csv";

}  // namespace

PrescribedSeriesWriter::PrescribedSeriesWriter(const std::string& dir, const SceneSpec& scene, std::vector<std::string> bodyNames)
    : dir_(dir), names_(std::move(bodyNames)), stats_(names_.size()), steadyX_(scene.prescribed().steadyX) {
  const PrescribedScene& ps = scene.prescribed();
  t0_ = ps.steadyFrom >= 0 ? ps.steadyFrom : 0.5 * ps.dt * ps.steps;
  part_ = temporarySibling(fs::path(dir) / (std::string(kName) + ".part")).string();
  file_ = std::fopen(part_.c_str(), "wb");
  if (!file_) throwInput(part_, "output", kName, "cannot write file");
  std::fputs("body,time_s,fx_N,fy_N,fz_N,mx_Nm,my_Nm,mz_Nm,sinkage_m,area_m2,bstar_m,displaced_volume_m3,"
             "deposited_volume_m3,nodes,patches,bmin_clamped,erosion_passes\n",
             file_);
}

PrescribedSeriesWriter::~PrescribedSeriesWriter() {
  if (file_) std::fclose(file_);
  std::error_code ec;
  fs::remove(part_, ec);
}

void PrescribedSeriesWriter::add(const std::vector<PrescribedSample>& samples, int erosionPasses) {
  maxPasses_ = std::max(maxPasses_, erosionPasses);
  for (std::size_t b = 0; b < samples.size() && b < stats_.size(); ++b) {
    const PrescribedSample& s = samples[b];
    const auto& F = s.wrench.force;
    const auto& M = s.wrench.moment;
    // 10 significant digits, what the other CSV writers' setprecision(10) gives.
    CsvRow row;
    row.text(names_[b]).number(s.time).number(F.x()).number(F.y()).number(F.z()).number(M.x()).number(M.y());
    row.number(M.z()).number(s.sinkage).number(s.area).number(s.bstar).number(s.displaced).number(s.deposited);
    row.integer(std::int64_t(s.nodes)).integer(std::int64_t(s.patches)).integer(std::int64_t(s.clamped));
    row.integer(erosionPasses).write(file_);
    BodyStats& st = stats_[b];
    st.last = s;
    st.displaced += s.displaced;
    st.maxSinkage = std::max(st.maxSinkage, s.sinkage);
    st.nonFinite += s.nonFinite;
    const bool steady = steadyX_.empty() ? s.time >= t0_ : s.position.x() >= steadyX_[0] && s.position.x() <= steadyX_[1];
    if (!steady) continue;
    ++st.steadySteps;
    st.steadyDisplaced += s.displaced;
    st.steadyRefill += b > 0 ? samples[b - 1].refillOnto : 0.0;
    st.steadyRolling += s.rolling;
    st.steadySinkage += s.sinkage;
    st.steadyFromRuts += s.removedFromRuts;
  }
}

std::string PrescribedSeriesWriter::finish() {
  const fs::path final = fs::path(dir_) / kName;
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok) throwInput(part_, "output", kName, "cannot write file");
  std::error_code ec;
  fs::rename(part_, final, ec);
  if (ec) throwInput(final.string(), "output", kName, "cannot move file into place: " + ec.message());
  return final.string();
}

}  // namespace scm::io
