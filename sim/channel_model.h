#pragma once
// The UWB channel model: path geometry in, what a DW1000 / LinkTrack module reports out. Pure: no Bullet.
// (Interface agreed between the world and the channel work; see sim/README.md for every parameter.)
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/measurement.h"
#include "sim/material.h"
#include "sim/path_geometry.h"

namespace uwb::sim {

// Every tunable number of the model, with its default, unit and source documented in sim/README.md.
struct ChannelOptions {
  // ... fields defined in channel_model.h by the channel work ...

  // Checks ranges (sigma >= 0, probabilities in [0, 1], ...). Returns false and sets *why.
  bool IsValid(std::string* why) const;
  // Sets one parameter from text, e.g. Set("nlos_bias_scale", "2.0"). Returns false and sets *why
  // for an unknown key or a value that is not a number.
  bool Set(const std::string& key, const std::string& value, std::string* why);
  // All keys Set accepts, for --help and error messages.
  static std::vector<std::string> Keys();
};

// What the channel produces for one anchor at one tick.
struct ChannelOutput {
  double range_m = 0.0;       // reported range, quantized to 1 mm
  double rx_rssi_dbm = 0.0;   // reported received power, clipped and quantized to 0.5 dB
  double fp_rssi_dbm = 0.0;   // reported first-path power, clipped and quantized to 0.5 dB
  core::Condition condition = core::Condition::kUnknown;  // kLos, kNlosSoft or kNlosHard
};

// Stateful per anchor (AR(1) range error), deterministic for a given seed and call sequence.
class ChannelModel {
 public:
  // `materials` is the scene's table (Crossing::material_index refers into it). Precondition:
  // options.IsValid().
  ChannelModel(ChannelOptions options, std::vector<Material> materials, uint64_t seed);

  // True when the first path along the direct ray is above the detection floor (mean power, no noise).
  // The world computes a reflection only when this is false.
  bool DirectPathDetectable(const DirectPath& direct) const;

  // The report for `anchor_id` at `t_s`, or nullopt when the packet is lost (first path under the floor,
  // out of range, or random loss). `reflection` is null when none was found or none is needed.
  std::optional<ChannelOutput> Measure(double t_s, int anchor_id, const DirectPath& direct,
                                       const ReflectedPath* reflection);
};

}  // namespace uwb::sim
