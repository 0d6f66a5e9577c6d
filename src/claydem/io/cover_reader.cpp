#include "claydem/io/cover_reader.h"

#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

namespace claydem::io {

using namespace claydem::spec;
using namespace toml_read;

double trough_shape(const std::string& profile, double w, double x, double ramp) {
  if (std::abs(x) > 0.5 * w) return 0.0;
  if (profile == "plateau") {
    const double flat = 0.5 * w - ramp;
    if (std::abs(x) <= flat) return 1.0;
    return 0.5 * (1.0 + std::cos(std::numbers::pi * (std::abs(x) - flat) / ramp));
  }
  if (profile == "gaussian") {
    const double i = w / 6.0;
    return std::exp(-x * x / (2.0 * i * i));
  }
  return 0.5 * (1.0 + std::cos(2.0 * std::numbers::pi * x / w));
}

namespace {

// A number for a title: three significant digits.
std::string three_digits(double m) {
  std::ostringstream o;
  o.precision(3);
  o << m;
  return o.str();
}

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
  const std::string mode = s.string("mode", "plate");
  if (mode == "plate")
    c.movement = BaseMovement::kPlate;
  else if (mode == "trapdoor")
    c.movement = BaseMovement::kTrapdoor;
  else if (mode == "trough")
    c.movement = BaseMovement::kTrough;
  else if (mode == "heave")
    c.movement = BaseMovement::kHeave;
  else
    s.fail("mode", "allowed values: \"plate\", \"trapdoor\", \"trough\", \"heave\"");
  const bool profiled = c.movement == BaseMovement::kTrough || c.movement == BaseMovement::kHeave;
  const int32_t base = material_index(sc, s, "base_material", s.string("base_material"));
  const int32_t side = s.has("side_material")
                           ? material_index(sc, s, "side_material", s.string("side_material"))
                           : base;
  c.movement_width = s.number("movement_width_m");
  if (!(c.movement_width < c.width))
    s.fail("movement_width_m", "must be narrower than the profile; allowed (0, " + fmt(c.width) +
                                   ") (width_m = " + fmt(c.width) + ")");
  c.movement_end = s.number("movement_m");
  c.speed = s.number("speed_m_per_s");
  const double ramp = s.number("ramp_s");
  const double skirt = s.has("skirt_m") ? s.number("skirt_m") : c.movement_end + 0.05;
  if (!profiled && !(skirt > c.movement_end))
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
  const double damping = s.number("local_damping");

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
  // the surcharge: a ballast of loose grains on the top face, three of the top layer's
  // mean diameters thick, its grains dense enough to weigh surcharge_kPa
  if (c.surcharge_Pa > 0.0) {
    const ErdfLayerSpec& topl = sc.erdf.back();
    const double a = (topl.spec.hi.x - topl.spec.lo.x) * (topl.spec.hi.y - topl.spec.lo.y);
    const double d =
        std::sqrt((1.0 - topl.spec.porosity) * a / static_cast<double>(topl.spec.count) /
                  generate::mean_particle_area(topl.spec, 1.0));
    ErdfLayerSpec e = topl;
    e.where = s.file() + ":" + std::to_string(s.table_line()) + ": cover (surcharge ballast)";
    e.spec.clusters = false;
    e.spec.diameter_ratio = 2.0;
    e.spec.porosity = 0.25;
    e.spec.porosity_tolerance = 0.0;
    const double tb = 3.0 * d;
    e.spec.lo = {-0.5 * c.width, y};
    e.spec.hi = {0.5 * c.width, y + tb};
    e.spec.count = std::max<int64_t>(1, std::llround((1.0 - e.spec.porosity) * c.width * tb /
                                                     generate::mean_particle_area(e.spec, d)));
    e.spec.seed = erdf_seed(sc.seed, sc.erdf.size());
    core::Material m = sc.materials[topl.material];
    m.name = "ballast";
    m.density = c.surcharge_Pa / (-sc.gravity.y * tb * (1.0 - e.spec.porosity));  // estimate
    e.weight_N_per_m = c.surcharge_Pa * c.width;  // exact: set on the generated grains
    e.material = static_cast<int32_t>(sc.materials.size());
    sc.materials.push_back(m);
    sc.erdf.push_back(e);
  }

  // walls: ground, the moving part with its skirts or pit walls, ground, the two sides
  const double W = 0.5 * c.width, w = 0.5 * c.movement_width;
  auto& walls = sc.walls;
  walls.push_back(core::segment_wall("ground_left", {-W, 0.0}, {-w, 0.0}, base));
  std::vector<std::pair<int32_t, double>> moving;  // wall, speed factor (vertical)
  if (profiled) {
    const double up = c.movement == BaseMovement::kHeave ? 1.0 : -1.0;
    const double h = c.movement_width / static_cast<double>(c.segments);
    for (int64_t k = 0; k < c.segments; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, up > 0.0 ? "heave_%03lld" : "trough_%03lld",
                    static_cast<long long>(k));
      const double x0 = -w + h * static_cast<double>(k), x1 = k + 1 == c.segments ? w : x0 + h;
      moving.push_back(
          {static_cast<int32_t>(walls.size()),
           up * trough_shape(c.profile, c.movement_width, 0.5 * (x0 + x1), c.edge_ramp)});
      walls.push_back(core::segment_wall(name, {x0, 0.0}, {x1, 0.0}, base));
    }
    sc.cap_cover.plate_wall = moving[c.segments / 2].first;
  } else {
    const bool plate = c.movement == BaseMovement::kPlate;
    const char* centre = plate ? "plate" : "trapdoor";
    sc.cap_cover.plate_wall = static_cast<int32_t>(walls.size());
    moving.push_back({static_cast<int32_t>(walls.size()), plate ? 1.0 : -1.0});
    walls.push_back(core::segment_wall(centre, {-w, 0.0}, {w, 0.0}, base));
    const std::string edge = plate ? "skirt" : "pit";
    const size_t left = walls.size();
    walls.push_back(core::segment_wall(edge + "_left", {-w, 0.0}, {-w, -skirt}, base));
    walls.push_back(core::segment_wall(edge + "_right", {w, -skirt}, {w, 0.0}, base));
    if (plate) {  // the skirts rise with the plate
      moving.push_back({static_cast<int32_t>(left), 1.0});
      moving.push_back({static_cast<int32_t>(left + 1), 1.0});
    }
  }
  walls.push_back(core::segment_wall("ground_right", {w, 0.0}, {W, 0.0}, base));
  walls.push_back(core::line_wall("side_left", {-W, 0.0}, {1.0, 0.0}, side));
  walls.push_back(core::line_wall("side_right", {W, 0.0}, {-1.0, 0.0}, side));

  // stages: settle under gravity with the base fixed, then bond and move the base
  StageSpec settle;
  settle.name = "settle";
  settle.local_damping = damping;
  settle.max_steps = s.integer("settle_max_steps");
  settle.min_steps = s.integer("settle_min_steps");
  settle.stop_unbalanced_ratio = s.number("settle_unbalanced_ratio");
  settle.history_every = s.integer("history_every");
  StageSpec move;
  move.name = base_rises(c.movement) ? "lift" : "settlement";
  move.local_damping = damping;
  move.max_time = 0.5 * ramp + c.movement_end / c.speed;
  move.history_every = settle.history_every;
  std::set<int32_t> bonded;
  for (const auto& l : c.layers)
    if (l.bonded && bonded.insert(l.material).second)
      move.bonds.push_back({l.material, l.material, 0.0});
  for (const auto& [wall, factor] : moving) {
    WallControlSpec wc;
    wc.wall = wall;
    wc.velocity = {0.0, c.speed * factor};
    wc.ramp = ramp;
    move.walls.push_back(wc);
  }
  sc.stages = {settle, move};

  // the analysis' geometry
  auto& a = sc.cap_cover;
  a.movement = c.movement;
  a.plate_width = c.movement_width;
  a.clay = c.layers[barrier].material;
  a.sand = barrier > 0 ? c.layers[barrier - 1].material : -1;
  a.lift_stage = move.name;
  a.moving_walls.clear();
  if (profiled)
    for (const auto& [wall, factor] : moving) a.moving_walls.push_back(wall);
  if (sc.title.empty()) {
    std::string t = "cover, ";
    t += c.movement == BaseMovement::kPlate      ? "plate lifted "
         : c.movement == BaseMovement::kTrapdoor ? "trapdoor lowered "
         : c.movement == BaseMovement::kHeave    ? c.profile + " heave rising "
                                                 : c.profile + " trough settling ";
    t += three_digits(c.movement_end) + " m over " + three_digits(c.movement_width) + " m (" +
         three_digits(c.width) + " m profile): ";
    for (size_t k = 0; k < c.layers.size(); ++k)
      t += (k ? ", " : "") + three_digits(c.layers[k].thickness) + " m " + c.layers[k].name;
    if (c.surcharge_Pa > 0.0) t += ", surcharge " + three_digits(1e-3 * c.surcharge_Pa) + " kPa";
    sc.title = t;
  }
}

}  // namespace claydem::io
