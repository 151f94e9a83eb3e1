// Dumps synthetic (fp, rx, rssd) samples from the channel model as CSV, for the eWINE cross-check
// (bench/calibration/run.sh). Pure: the channel model only, with the calibration geometry of
// sim/ewine_calibration.h.
//
//   channel_dump --ewine ../shared/data/ewine_features.csv --out syn.csv [--seed N] [--reps K]
//                [--distance ewine|uniform] [--set key=value]...
//
// --distance ewine (default): one sample per eWINE row and repetition, with that row's class and range
// as the path length (the eWINE distance distribution per class).
// --distance uniform: the same number of samples per class, distances uniform in [0.3, 10] m for both
// classes (no distance information from eWINE at all).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <random>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "sim/channel_model.h"
#include "core/measurement_csv.h"
#include "sim/ewine_calibration.h"

namespace {

int Usage(const std::string& message) {
  std::fprintf(stderr, "channel_dump: %s\nusage: channel_dump --ewine FILE --out FILE [--seed N] [--reps K] "
               "[--distance ewine|uniform] [--set key=value]...\n", message.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string ewine_path, out_path, distance = "ewine";
  uint64_t seed = 1;
  int reps = 1;
  uwb::sim::ChannelOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) return Usage("missing value after " + arg);
    const std::string value = argv[++i];
    if (arg == "--ewine") {
      ewine_path = value;
    } else if (arg == "--out") {
      out_path = value;
    } else if (arg == "--seed") {
      seed = std::strtoull(value.c_str(), nullptr, 10);
    } else if (arg == "--reps") {
      reps = std::atoi(value.c_str());
      if (reps < 1) return Usage("--reps: expected an integer >= 1, got '" + value + "'");
    } else if (arg == "--distance") {
      if (value != "ewine" && value != "uniform") return Usage("--distance: expected ewine or uniform");
      distance = value;
    } else if (arg == "--set") {
      const size_t eq = value.find('=');
      std::string why;
      if (eq == std::string::npos) return Usage("--set: expected key=value, got '" + value + "'");
      if (!options.Set(value.substr(0, eq), value.substr(eq + 1), &why)) return Usage("--set: " + why);
    } else {
      return Usage("unknown argument " + arg);
    }
  }
  if (ewine_path.empty() || out_path.empty()) return Usage("--ewine and --out are required");
  std::string why;
  if (!options.IsValid(&why)) return Usage(why);
  try {
    const auto rows = uwb::sim::ewine::EwineRows(uwb::core::ReadMeasurementCsv(ewine_path));
    uwb::sim::ChannelModel model(options, uwb::sim::ewine::EwineMaterials(), seed);
    std::mt19937_64 distance_rng(seed ^ 0x9e3779b97f4a7c15ULL);
    std::uniform_real_distribution<double> uniform(0.3, 10.0);
    std::string csv = "nlos,distance_m,range_m,fp_rssi_dbm,rx_rssi_dbm,rssd_db\n";
    size_t tick = 0, lost = 0;
    char line[160];
    for (int r = 0; r < reps; ++r) {
      for (const auto& row : rows) {
        const double d = distance == "ewine" ? row.range_m : uniform(distance_rng);
        const auto out = model.Measure(0.02 * static_cast<double>(tick / 8), static_cast<int>(tick % 8),
                                       uwb::sim::ewine::EwinePath(row.nlos, d), nullptr);
        ++tick;
        if (!out) {
          ++lost;
          continue;
        }
        std::snprintf(line, sizeof(line), "%d,%.3f,%.3f,%.1f,%.1f,%.1f\n", row.nlos ? 1 : 0, d, out->range_m,
                      out->fp_rssi_dbm, out->rx_rssi_dbm, out->rx_rssi_dbm - out->fp_rssi_dbm);
        csv += line;
      }
    }
    uwb::core::WriteFileAtomically(out_path, csv);
    std::fprintf(stderr, "channel_dump: %zu samples, %zu lost under the floor -> %s\n", tick - lost, lost,
                 out_path.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "channel_dump: %s\n", e.what());
    return 2;
  }
  return 0;
}
