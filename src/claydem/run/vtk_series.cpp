#include "claydem/run/vtk_series.h"

#include <filesystem>

#include "claydem/io/vtk.h"

namespace claydem::run {

void VtkSeries::frame(const step::Simulation& sim) {
  if (every_ <= 0 || last_step_ == sim.step_count) return;
  const core::Box b = core::bounding_box(sim.particles);
  const auto files = io::write_vtk_frame(sim, dir_.path("vtk"), index_++, {b.x0, b.y0, b.x1, b.y1});
  frames_.push_back({sim.time, {files[0], files[1], files[2]}});
  last_step_ = sim.step_count;
}

void VtkSeries::write_pvds() const {
  if (frames_.empty()) return;
  const char* names[3] = {"particles.pvd", "contacts.pvd", "walls.pvd"};
  for (int k = 0; k < 3; ++k) {
    std::vector<std::pair<double, std::string>> series;
    for (const auto& [t, files] : frames_) series.push_back({t, "vtk/" + files[k]});
    io::write_pvd(dir_.path(names[k]), series);
  }
}

void VtkSeries::save_state(core::ByteWriter& w) const {
  w.tag("vtk");
  w.pod<int64_t>(every_);  // the run's output settings carry over to a resume
  w.pod<int32_t>(index_);
  w.pod<int64_t>(last_step_);
  w.pod<uint64_t>(frames_.size());
  for (const auto& [t, files] : frames_) {
    w.pod(t);
    for (const auto& f : files) w.str(f);
  }
}

void VtkSeries::load_state(core::ByteReader& r, const std::string& from_dir, std::string& missing) {
  r.tag("vtk");
  const int64_t every = r.pod<int64_t>();
  if (every_ == 0) every_ = every;
  index_ = r.pod<int32_t>();
  last_step_ = r.pod<int64_t>();
  const uint64_t nv = r.pod<uint64_t>();
  if (nv > (uint64_t{1} << 32)) throw core::TruncatedError("inconsistent state: VTK frame count");
  for (uint64_t k = 0; k < nv; ++k) {
    const double t = r.pod<double>();
    std::array<std::string, 3> files;
    for (auto& f : files) {
      f = r.str();
      if (f.find('/') != std::string::npos || f.find("..") != std::string::npos)
        throw core::TruncatedError("inconsistent state: a VTK file name with a path");
      std::error_code ec;
      std::filesystem::create_directories(dir_.path("vtk"), ec);
      std::filesystem::copy_file(std::filesystem::path(from_dir) / "vtk" / f, dir_.path("vtk/" + f),
                                 std::filesystem::copy_options::overwrite_existing, ec);
      if (ec) missing += (missing.empty() ? "" : ", ") + std::string("vtk/") + f;
    }
    frames_.push_back({t, files});
  }
}

}  // namespace claydem::run
