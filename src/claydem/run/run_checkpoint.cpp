#include "claydem/run/run_checkpoint.h"

#include <filesystem>

#include "claydem/io/checkpoint.h"

namespace claydem::run {

// Field by field (no padding bytes in the file).
void save_progress(core::ByteWriter& w, const Progress& p) {
  w.pod(p.stage);
  w.pod(p.in_stage);
  w.pod(p.step0);
  w.pod(p.t0);
  w.pod(p.bonds);
  w.pod(p.stage_wall);
  w.pod(p.total_steps);
  w.pod(p.wall_before);
  w.pod(p.parts);
  const Balance& b = p.balance;
  for (double d : {p.region.x0, p.region.y0, p.region.x1, p.region.y1, b.e0, b.p0}) w.pod(d);
  w.pod(b.have_e0);
  w.pod(b.last_error);
  w.pod(b.last_scale);
}

void load_progress(core::ByteReader& r, Progress& p) {
  r.pod(p.stage);
  r.pod(p.in_stage);
  r.pod(p.step0);
  r.pod(p.t0);
  r.pod(p.bonds);
  r.pod(p.stage_wall);
  r.pod(p.total_steps);
  r.pod(p.wall_before);
  r.pod(p.parts);
  Balance& b = p.balance;
  for (double* d : {&p.region.x0, &p.region.y0, &p.region.x1, &p.region.y1, &b.e0, &b.p0})
    r.pod(*d);
  r.pod(b.have_e0);
  r.pod(b.last_error);
  r.pod(b.last_scale);
}

void save_scenario(core::ByteWriter& w, const scenario::Scenario& sc) {
  w.str(sc.source_text);
  w.str(sc.file);
  w.str(std::filesystem::absolute(sc.base_dir).string());  // resumable from any folder
  w.pod<uint8_t>(sc.seed_override.has_value());
  w.pod<uint64_t>(sc.seed_override.value_or(0));
  w.pod<uint64_t>(sc.overrides.size());  // (format version 2)
  for (const auto& o : sc.overrides) w.str(o);
}

SavedScenario load_scenario(core::ByteReader& r, uint32_t version) {
  SavedScenario s;
  s.text = r.str();
  s.file = r.str();
  s.base_dir = r.str();
  const bool has_seed = r.pod<uint8_t>();
  const uint64_t seed = r.pod<uint64_t>();
  if (has_seed) s.seed = seed;
  if (version >= 2) {  // the --set overrides after the seed
    const uint64_t n = r.pod<uint64_t>();
    if (n > 100000) throw core::TruncatedError("inconsistent state: --set override count");
    for (uint64_t k = 0; k < n; ++k) s.overrides.push_back(r.str());
  }
  return s;
}

step::Simulation checkpoint_model(const std::string& checkpoint) {
  uint32_t version = 0;
  const std::string payload = io::read_checkpoint(checkpoint, &version);
  try {
    core::ByteReader r(payload);
    r.tag("claydem-run");
    load_scenario(r, version);
    r.str();  // target folder
    Progress p;
    load_progress(r, p);
    r.str();  // stages
    r.str();  // history
    step::Simulation sim;
    sim.load_state(r);
    return sim;
  } catch (const core::TruncatedError& e) {
    throw io::CheckpointError(checkpoint + ": damaged checkpoint: " + e.what());
  }
}

}  // namespace claydem::run
