#include "claydem/io/cover_reader.h"

#include "claydem/scenario/cover_build.h"

#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

namespace claydem::io {

using namespace claydem::scenario;
using namespace toml_read;

namespace {

// One [[cover.layer]] as an [[erdf]] box from `bottom`, `width` wide.
ErdfLayerSpec read_layer(Scenario& sc, Section& s, double bottom, double width, size_t k,
                         CoverLayerSpec& rec) {
  s.borrow("erdf", erdf_generation_keys());
  ErdfLayerSpec e;
  e.where = s.file() + ":" + std::to_string(s.table_line()) + ": " + s.where();
  rec.name = s.string("name");
  rec.material = e.material = material_index(sc, s, "material", s.string("material"));
  rec.thickness = s.number("thickness_m");
  rec.bottom = bottom;
  rec.bonded = s.boolean("bonded");
  rec.barrier = s.boolean("barrier");
  auto& g = e.spec;
  g.lo = {-0.5 * width, bottom};
  g.hi = {0.5 * width, bottom + rec.thickness};
  g.porosity = s.number("porosity");
  read_erdf_generation(s, g);
  const auto count = s.has("count") ? std::optional<int64_t>(s.integer("count")) : std::nullopt;
  const auto mean_d = s.opt_number("mean_diameter_m");
  if (count.has_value() == mean_d.has_value())
    s.fail_at(s.table_line(), s.where() + " (layer '" + rec.name +
                                  "'): give exactly one of count and mean_diameter_m");
  const double solid = (1.0 - g.porosity) * width * rec.thickness;
  double d = 0.0;
  if (count) {
    g.count = *count;
    d = std::sqrt(solid / static_cast<double>(g.count) / generate::mean_particle_area(g, 1.0));
  } else {
    d = *mean_d;
    const double n = std::round(solid / generate::mean_particle_area(g, d));
    if (n < 1.0 || n > 1e7)
      s.fail("mean_diameter_m", "gives " + fmt(n) + " particles in the layer; allowed [1, 1e7]");
    g.count = static_cast<int64_t>(n);
  }
  rec.count = g.count;
  if (rec.thickness < 3.0 * d)
    s.fail("thickness_m", "thinner than three particles (mean diameter " + fmt(d) +
                              " m); allowed [" + fmt(3.0 * d) + ", 100]");
  g.seed = erdf_seed(sc.seed, k);
  return e;
}

}  // namespace

void read_cover(Scenario& sc, Section& s, const toml::table& t) {
  CoverSpec& c = sc.cover;
  c.enabled = true;
  c.width = s.number("width_m");
  const MovementMode* mode = find_movement_mode(s.string("mode", "plate"));
  if (!mode) s.fail("mode", "allowed values: " + movement_mode_list());
  c.movement = mode->movement;
  const bool profiled = mode->profiled;
  c.where = s.file() + ":" + std::to_string(s.table_line());
  c.base_material = material_index(sc, s, "base_material", s.string("base_material"));
  c.side_material = s.has("side_material")
                        ? material_index(sc, s, "side_material", s.string("side_material"))
                        : c.base_material;
  c.movement_width = s.number("movement_width_m");
  if (!(c.movement_width < c.width))
    s.fail("movement_width_m", "must be narrower than the profile; allowed (0, " + fmt(c.width) +
                                   ") (width_m = " + fmt(c.width) + ")");
  c.movement_end = s.number("movement_m");
  c.speed = s.number("speed_m_per_s");
  c.ramp = s.number("ramp_s");
  c.skirt = s.has("skirt_m") ? s.number("skirt_m") : c.movement_end + 0.05;
  if (!profiled && !(c.skirt > c.movement_end))
    s.fail("skirt_m", "must be longer than movement_m = " + fmt(c.movement_end) +
                          " (nothing may pass under it); allowed (" + fmt(c.movement_end) +
                          ", 100]");
  c.profile = s.string("profile", "cosine");
  if (c.profile != "cosine" && c.profile != "gaussian" && c.profile != "plateau")
    s.fail("profile", "allowed values: \"cosine\", \"gaussian\", \"plateau\"");
  c.edge_ramp = s.number("edge_ramp_m");
  if (c.profile == "plateau" && !(c.edge_ramp > 0.0 && c.edge_ramp <= 0.5 * c.movement_width))
    s.fail("edge_ramp_m", "a plateau needs its edge ramp; allowed (0, " +
                              fmt(0.5 * c.movement_width) + "] (half of movement_width_m)");
  if (c.profile != "plateau" && s.has("edge_ramp_m"))
    s.fail("edge_ramp_m", "applies to profile = \"plateau\" only");
  c.segments = s.integer("segments");
  if (c.segments % 2 == 0)
    s.fail("segments", "must be odd (one segment centred on the axis); allowed 3, 5, ..., 2001");
  if (profiled && s.has("skirt_m"))
    s.fail("skirt_m", "applies to mode = \"plate\" or \"trapdoor\" only");
  if (!profiled)
    for (const char* k : {"profile", "segments"})
      if (s.has(k)) s.fail(k, "applies to mode = \"trough\" or \"heave\" only");
  c.surcharge_Pa = 1e3 * s.number("surcharge_kPa");
  if (c.surcharge_Pa > 0.0 && !(sc.gravity.y < 0.0))
    s.fail("surcharge_kPa",
           "a surcharge is carried by the weight of a ballast layer: it needs "
           "gravity pointing down (simulation.gravity_m_per_s2)");
  c.local_damping = s.number("local_damping");
  c.settle_max_steps = s.integer("settle_max_steps");
  c.settle_min_steps = s.integer("settle_min_steps");
  c.settle_unbalanced_ratio = s.number("settle_unbalanced_ratio");
  c.history_every = s.integer("history_every");

  // the layers, bottom-up, each in its own ERDF box
  double y = 0.0;
  int32_t barrier = -1, bonded_layers = 0, last_bonded = -1;
  each_table(s, t, "layer", "cover.layer", [&](Section& l, const toml::table&, size_t k) {
    CoverLayerSpec rec;
    sc.erdf.push_back(read_layer(sc, l, y, c.width, k, rec));
    for (const auto& o : c.layers)
      if (o.name == rec.name) l.fail("name", "duplicate layer name");
    y += rec.thickness;
    if (rec.barrier) {
      if (barrier >= 0) l.fail("barrier", "a second barrier layer (one layer is the barrier)");
      barrier = static_cast<int32_t>(c.layers.size());
    }
    if (rec.bonded) {
      ++bonded_layers;
      last_bonded = static_cast<int32_t>(c.layers.size());
    }
    c.layers.push_back(rec);
  });
  if (c.layers.empty()) s.fail_at(s.table_line(), "[cover] needs at least one [[cover.layer]]");
  if (barrier < 0 && bonded_layers == 1) barrier = last_bonded;
  if (barrier < 0)
    s.fail_at(s.table_line(), "[cover]: mark the barrier layer with barrier = true (" +
                                  std::to_string(bonded_layers) + " bonded layers)");
  c.layers[barrier].barrier = true;
  c.barrier = barrier;
  scenario::build_cover(sc);
}

}  // namespace claydem::io
