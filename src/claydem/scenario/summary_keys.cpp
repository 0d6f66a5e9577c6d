#include "claydem/scenario/summary_keys.h"

#include <set>

namespace claydem::scenario {

namespace {
std::vector<std::string> names_of(const Scenario& sc) {
  std::vector<std::string> k = {"claydem_version",
                                "scenario",
                                "title",
                                "seed",
                                "overrides",
                                "threads",
                                "vector_path",
                                "particles",
                                "clusters",
                                "steps",
                                "simulated_time_s",
                                "wall_time_s",
                                "run_parts",
                                "resumed_from",
                                "particle_steps_per_s",
                                "neighbour_rebuilds",
                                "contacts_touching",
                                "bonds_intact",
                                "broken_bonds_tensile",
                                "broken_bonds_shear",
                                "bonds_yielded_in_shear",
                                "energies_J",
                                "generation",
                                "stages",
                                "walls",
                                "state_hash",
                                "files",
                                "vtk_frames"};  // (with --vtk-every)
  if (!sc.cap_cover.enabled) return k;
  for (const char* c :
       {"first_crack_displacement_m", "first_crack_confirmed_at_m", "first_crack_mode",
        "first_crack_x_m", "first_crack_place", "first_crack_offset_ratio", "first_crack_y_m",
        "first_crack_face", "first_crack_depth_ratio", "first_crack_picture_displacement_m",
        "cracks_axial", "cracks_at_plate_edges", "cracks_beyond_plate",
        "first_failure_displacement_m", "weight_load_kPa", "final_load_kPa", "final_load_sd_kPa",
        "final_displacement_m", "max_load_kPa", "max_load_sd_kPa", "displacement_at_max_load_m",
        "load_window_half_width_m", "broken_bonds_in_sand", "cracks", "crack_depth_ratio",
        "through_crack_displacement_m", "clay_layer_m", "clay_mean_diameter_m",
        "crack_link_distance_m", "reference", "shear_damage", "movement", "movement_width_m",
        "reference_curves", "lift_stage",
        // the barrier (field/barrier_outputs)
        "clay_conductivity_m_per_s", "tightness_threshold_m_per_s", "below_conductivity_m_per_s",
        "below_thickness_m", "clay_layer_box_m", "flow_grid_cells", "hydraulic_aperture_law",
        "equivalent_conductivity_final_m_per_s", "leakage_final_m3_per_s_per_m",
        "leakage_over_plate_final_m3_per_s_per_m", "open_crack_segments", "opened_unbonded_faces",
        "broken_clay_bonds_as_segments", "crack_segments", "interface_channels",
        "largest_aperture_m", "largest_aperture_top_face_m", "largest_aperture_bottom_face_m",
        "largest_hydraulic_aperture_m", "largest_interface_gap_m", "seal_ligament_m",
        "seal_ligament_grains", "seal_ligament_stretches_m", "k_eq_without_ligament_m_per_s",
        "verdict", "tightness_margin", "tightness_lost_displacement_m", "aperture_law_sensitivity",
        "crack_list", "barrier_at_frames",
        // the quasi-static watch (field/quasi_static)
        "quasi_static_error_max", "quasi_static_error_mean", "quasi_static_error_max_at_m",
        "quasi_static_kinetic_ratio_max", "quasi_static_tolerance", "quasi_static_margin",
        "quasi_static_error_peak", "quasi_static_window_m", "quasi_static_rows", "warnings"})
    k.emplace_back(c);
  // (a list, not a push_back of each literal: GCC 12 warns falsely on those)
  const std::vector<std::string> rising = {"load_at_19_cm_kPa", "load_at_19_cm_sd_kPa"};
  const std::vector<std::string> settling = {
      "settlement_at_first_crack_m", "distortion_at_first_crack", "distortion_at_through_crack",
      "distortion_at_loss_of_tightness", "final_distortion"};
  const std::vector<std::string>& more = base_rises(sc.cap_cover.movement) ? rising : settling;
  k.insert(k.end(), more.begin(), more.end());
  if (sc.cover.enabled) k.emplace_back(std::string("cover"));
  if (sc.water.enabled)
    for (const char* c :
         {"water_head_m", "water_loads_cracks", "water_pressure", "water_updates",
          "water_wet_faces_max", "water_wet_length_max_m", "water_wet_depth_ratio_min",
          "water_wet_depth_ratio_max", "water_force_max_N_per_m", "water_work_J"})
      k.emplace_back(c);
  return k;
}
}  // namespace

std::vector<std::string> summary_key_names(const Scenario& sc) {
  return names_of(sc);
}

std::vector<SummaryKey> summary_keys(const Scenario& sc) {
  static const std::set<std::string> text = {
      "claydem_version",   "scenario",         "title",        "first_crack_mode",
      "first_crack_place", "first_crack_face", "movement",     "lift_stage",
      "verdict",           "state_hash",       "resumed_from", "water_loads_cracks",
      "vector_path",       "water_pressure"};
  static const std::set<std::string> containers = {"overrides",
                                                   "energies_J",
                                                   "generation",
                                                   "stages",
                                                   "walls",
                                                   "files",
                                                   "reference",
                                                   "shear_damage",
                                                   "reference_curves",
                                                   "clay_layer_m",
                                                   "clay_layer_box_m",
                                                   "hydraulic_aperture_law",
                                                   "seal_ligament_stretches_m",
                                                   "aperture_law_sensitivity",
                                                   "crack_list",
                                                   "barrier_at_frames",
                                                   "warnings",
                                                   "cover"};
  std::vector<SummaryKey> out;
  for (const auto& n : names_of(sc))
    out.push_back({n, text.count(n)         ? SummaryValue::kText
                      : containers.count(n) ? SummaryValue::kContainer
                                            : SummaryValue::kNumber});
  return out;
}

}  // namespace claydem::scenario
