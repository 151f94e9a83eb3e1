// nlos_features.h: the input row of a uwbsim model exported to ONNX, computed from what one LinkTrack
// NodeFrame2 node reports, exactly as `uwbsim classify --with-features` computes it. Standalone: the C++17
// standard library only (no uwbsim, ROS 2 or ONNX Runtime), for the ROS 2 node of README.md.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace uwb_nlos {

// A LOS law of the metadata `uwbsim_model.fp_law` / `uwbsim_model.rx_law` (model/README.md): the line
// l(d) = ref - slope * 10 log10(max(d, 0.1 m)), and for "ref,slope,ceiling,knee" that line bent under the
// module's ceiling, p(d) = ceiling - knee * softplus((ceiling - l(d)) / knee). dBm.
struct LosLaw {
  double ref_dbm = 0.0, slope = 0.0;
  double ceiling_dbm = std::numeric_limits<double>::infinity(), knee_db = 0.0;  // infinite: the line alone

  double At(double d_m) const {
    const double line = ref_dbm - slope * 10.0 * std::log10(std::max(d_m, 0.1));
    if (!std::isfinite(ceiling_dbm)) return line;
    const double u = (ceiling_dbm - line) / knee_db;
    const double softplus = u > 0.0 ? u + std::log1p(std::exp(-u)) : std::log1p(std::exp(u));
    return ceiling_dbm - knee_db * softplus;
  }
};

// The comma-separated fields of a metadata value ("rx,fp_rel,rssd" or "-41.2,1.93").
inline std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, ',');) parts.push_back(part);
  return parts;
}

// Parses "ref,slope" or "ref,slope,ceiling,knee" (knee > 0). Throws std::invalid_argument naming `key`.
inline LosLaw ParseLosLaw(const std::string& key, const std::string& text) {
  const std::vector<std::string> parts = SplitCommas(text);
  std::vector<double> v;
  for (const std::string& p : parts) {
    char* end = nullptr;
    v.push_back(std::strtod(p.c_str(), &end));
    if (p.empty() || *end != '\0' || !std::isfinite(v.back())) v.back() = std::nan("");
  }
  const bool finite = std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  if (!finite || (v.size() != 2 && v.size() != 4) || (v.size() == 4 && !(v[3] > 0.0))) {
    throw std::invalid_argument(key + ": expected ref,slope or ref,slope,ceiling,knee (knee > 0), got '" + text + "'");
  }
  LosLaw law;
  law.ref_dbm = v[0];
  law.slope = v[1];
  if (v.size() == 4) {
    law.ceiling_dbm = v[2];
    law.knee_db = v[3];
  }
  return law;
}

// What one node of a NodeFrame2 message reports. The driver's fields are float32; uwbsim's features are
// computed from the decimals the module reports (range at 1 mm, powers at 0.5 dB), so `dis` is read back
// as its millimetre (the powers' halves are exact in float32).
struct Node {
  double range_m, fp_rssi_dbm, rx_rssi_dbm;
  static Node FromDriver(float dis, float fp_rssi, float rx_rssi) {
    return {std::round(static_cast<double>(dis) * 1000.0) / 1000.0, fp_rssi, rx_rssi};
  }
};

// The per-message features of a model, by the metadata `feature_names` (with `fp_rel`, `uwbsim_model.fp_law`;
// with `rx_rel`, `uwbsim_model.rx_law`). std and std_dt also need the anchor's ranges of the last
// std_window_s seconds (core::RangeStdTracker is the reference): Row throws for them.
class Features {
 public:
  // `law_of(key)` returns a metadata value, "" when absent. Throws std::invalid_argument for a missing or
  // malformed law, or a feature one message cannot give.
  template <typename LawOf>
  Features(const std::string& feature_names, LawOf law_of) : names_(SplitCommas(feature_names)) {
    for (const std::string& f : names_) {
      if (f == "std" || f == "std_dt") {
        throw std::invalid_argument("feature " + f + " needs the anchor's recent ranges (std_window_s)");
      }
      if (f != "rx" && f != "fp" && f != "rssd" && f != "range" && f != "fp_rel" && f != "rx_rel") {
        throw std::invalid_argument("unknown feature '" + f + "'");
      }
    }
    if (Has("fp_rel")) fp_law_ = ParseLosLaw("uwbsim_model.fp_law", law_of("uwbsim_model.fp_law"));
    if (Has("rx_rel")) rx_law_ = ParseLosLaw("uwbsim_model.rx_law", law_of("uwbsim_model.rx_law"));
  }

  size_t size() const { return names_.size(); }

  // Appends the node's row, in feature_names order, as the float32 the network is fed.
  void Row(const Node& n, std::vector<float>* x) const {
    for (const std::string& f : names_) {
      double v = 0.0;
      if (f == "rx") v = n.rx_rssi_dbm;
      else if (f == "fp") v = n.fp_rssi_dbm;
      else if (f == "rssd") v = n.rx_rssi_dbm - n.fp_rssi_dbm;
      else if (f == "range") v = n.range_m;
      else if (f == "fp_rel") v = n.fp_rssi_dbm - fp_law_.At(n.range_m);
      else v = n.rx_rssi_dbm - rx_law_.At(n.range_m);  // rx_rel
      x->push_back(static_cast<float>(v));
    }
  }

 private:
  bool Has(const char* name) const { return std::find(names_.begin(), names_.end(), name) != names_.end(); }

  std::vector<std::string> names_;
  LosLaw fp_law_, rx_law_;
};

}  // namespace uwb_nlos
