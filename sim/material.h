#pragma once
// A material in a scene's material table: what a wall or obstacle does to a UWB path.
#include <Eigen/Core>
#include <string>

namespace uwb::sim {

// Units in the names. Values come from the scene YAML (scenes/README.md documents each one and its source).
struct Material {
  std::string name;
  // Relative permittivity eps_r. A path crossing thickness t is delayed by t * (sqrt(eps_r) - 1)
  // metres of equivalent free-space length (the range grows by that much).
  double relative_permittivity = 1.0;
  // First-path power lost per metre of material crossed, dB/m.
  double attenuation_db_per_m = 0.0;
  // Power lost by a specular reflection off this material, dB.
  double reflection_loss_db = 10.0;
  // Display colour for renders (RGBA, 0..1).
  Eigen::Vector4f rgba = Eigen::Vector4f(0.7f, 0.7f, 0.7f, 0.5f);
};

// The ranges of a material's numbers, checked for a scene file and a --set material.<name>.<field>
// alike (sim/README.md, "Parameters"): eps_r in [1, 100] (vacuum 1; water, the highest of common
// materials, ~80, ITU-R P.2040 Table 3 gives 1..6.3 for building materials), attenuation in [0, 10000] dB/m
// (our metal: 2000), a reflection loss in [0, 150] dB (the whole reported power range).
inline constexpr double kMaxRelativePermittivity = 100.0;
inline constexpr double kMaxAttenuationDbPerM = 10000.0;
inline constexpr double kMaxReflectionLossDb = 150.0;

}  // namespace uwb::sim
