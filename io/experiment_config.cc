#include "io/experiment_config.h"

#include <cmath>
#include <set>

#include "core/config_keys.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/measurement.h"
#include "io/internal/yaml_fields.h"

namespace uwb::io {
namespace {

using internal::Describe;
using internal::LineOf;
using internal::Number;
using internal::Scalar;
using internal::YamlContext;

// Calls on_key(name, value) for each entry of a mapping, failing on a key not in `allowed`.
template <typename Fn>
void ForEachKey(const YamlContext& c, const YAML::Node& node, const std::string& where,
                const std::vector<std::string>& allowed, Fn on_key) {
  if (!node.IsMap()) c.Fail(node, where, "expected a mapping, got " + Describe(node));
  for (const auto& kv : node) {
    const std::string name = kv.first.Scalar();
    core::RefuseUnknownKey(c.source, core::KeyOf(kv.first), where, allowed);
    on_key(name, kv.second, (where.empty() ? "" : where + ".") + name);
  }
}

void Require(const YamlContext& c, const YAML::Node& node, const std::string& where, const std::string& key,
             bool present) {
  if (!present) c.Fail(node, where + "." + key, "missing required key");
}

std::vector<std::string> NameList(const YamlContext& c, const YAML::Node& node, const std::string& key) {
  return internal::Names(c, node, key);
}

ExperimentProfile ParseProfile(const YamlContext& c, const std::string& name, const YAML::Node& node,
                               const std::string& where) {
  ExperimentProfile p;
  p.name = name;
  ForEachKey(c, node, where, {"train_duration_s", "test_duration_s", "hidden", "epochs", "max_rows", "hyperparameters"},
             [&](const std::string& k, const YAML::Node& v, const std::string& key) {
               if (k == "train_duration_s") {
                 p.train_duration_s = Number(c, v, key);
                 if (!(p.train_duration_s > 0.0 && p.train_duration_s <= core::kMaxRunDurationS)) {
                   c.Fail(v, key, "expected seconds in (0, 86400], got " + Describe(v));
                 }
               } else if (k == "test_duration_s") {
                 p.test_duration_s = Number(c, v, key);
                 if (!(p.test_duration_s >= 0.0 && p.test_duration_s <= core::kMaxRunDurationS)) {
                   c.Fail(v, key, "expected seconds in [0, 86400] (0 = one lap), got " + Describe(v));
                 }
               } else if (k == "hidden") {
                 p.hidden = Scalar(c, v, key, "LAYERSxNEURONS, e.g. 3x100");
                 p.hidden_where = c.Where(internal::LineOf(v)) + ": " + key;
               } else if (k == "epochs") {
                 p.epochs = static_cast<int>(internal::Integer(c, v, key, 1, 100000));
               } else if (k == "max_rows") {
                 p.max_rows = internal::Integer(c, v, key, 0, 2000000000L);
               } else {
                 p.hyperparameters = internal::Bool(c, v, key);
               }
             });
  return p;
}

std::vector<PaperRow> ParsePaperRows(const YamlContext& c, const YAML::Node& node, const std::string& key) {
  if (!node.IsSequence()) c.Fail(node, key, "expected a list of [row, mean_m, median_m, sd_m, improvement_pct]");
  std::vector<PaperRow> rows;
  for (size_t i = 0; i < node.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    const YAML::Node& r = node[i];
    if (!r.IsSequence() || r.size() != 5) {
      c.Fail(r, k, "expected [row, mean_m, median_m, sd_m, improvement_pct], got " + Describe(r));
    }
    PaperRow row;
    row.label = Scalar(c, r[0], k + "[0]", "a row label");
    row.mean_m = Number(c, r[1], k + "[1]");
    row.median_m = Number(c, r[2], k + "[2]");
    row.sd_m = Number(c, r[3], k + "[3]");
    row.improvement_pct = (r[4].IsNull() || (r[4].IsScalar() && r[4].Scalar() == "null")) ? std::nan("")
                                                                                           : Number(c, r[4], k + "[4]");
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

const ExperimentProfile* ExperimentConfig::Profile(const std::string& name) const {
  for (const ExperimentProfile& p : profiles) if (p.name == name) return &p;
  return nullptr;
}
const ExperimentTraining* ExperimentConfig::Training(const std::string& name) const {
  for (const ExperimentTraining& t : trainings) if (t.name == name) return &t;
  return nullptr;
}
const ExperimentFeatureSet* ExperimentConfig::FeatureSet(const std::string& name) const {
  for (const ExperimentFeatureSet& f : feature_sets) if (f.name == name) return &f;
  return nullptr;
}
const ExperimentTest* ExperimentConfig::Test(const std::string& name) const {
  for (const ExperimentTest& t : tests) if (t.name == name) return &t;
  return nullptr;
}

ExperimentConfig ParseExperimentConfig(const std::string& yaml_text, const std::string& source) {
  ExperimentConfig config;
  config.source = source;
  const YamlContext c{source};
  const YAML::Node root = internal::LoadYaml(c, yaml_text);
  if (!root.IsMap()) core::ThrowInputError(source, "expected an experiment mapping (profiles, training, tests, tables)");
  YAML::Node hyper;
  ForEachKey(c, root, "",
             {"version", "seed", "rate_hz", "runs_format", "profiles", "training", "feature_sets", "tests", "tables", "hyperparameters"},
             [&](const std::string& k, const YAML::Node& v, const std::string& key) {
               if (k == "version") {
                 if (!v.IsScalar() || v.Scalar() != "1") c.Fail(v, key, "expected 1, got " + Describe(v));
               } else if (k == "seed") {
                 config.seed = internal::Seed(c, v, key);
               } else if (k == "rate_hz") {
                 config.rate_hz = Number(c, v, key);
                 if (!(config.rate_hz > 0.0 && config.rate_hz <= 1000.0)) {
                   c.Fail(v, key, "expected a rate in (0, 1000] Hz, got " + Describe(v));
                 }
               } else if (k == "runs_format") {
                 config.runs_format = internal::RunFormat(c, v, key);
               } else if (k == "profiles") {
                 if (!v.IsMap() || v.size() == 0) c.Fail(v, key, "expected a mapping of profiles, got " + Describe(v));
                 for (const auto& p : v) {
                   const std::string name = Scalar(c, p.first, key, "a profile name");
                   config.profiles.push_back(ParseProfile(c, name, p.second, key + "." + name));
                 }
               } else if (k == "training") {
                 if (!v.IsMap() || v.size() == 0) c.Fail(v, key, "expected a mapping of training sets, got " + Describe(v));
                 for (const auto& t : v) {
                   ExperimentTraining tr;
                   tr.name = internal::PlainName(c, t.first, key, "a training set name");
                   tr.line = LineOf(t.second);
                   const std::string where = key + "." + tr.name;
                   ForEachKey(c, t.second, where, {"scene", "layout", "los", "nlos"},
                              [&](const std::string& f, const YAML::Node& fv, const std::string& fk) {
                                const std::string s = Scalar(c, fv, fk, "a name");
                                if (f == "scene") tr.scene = s;
                                else if (f == "layout") tr.layout = s;
                                else if (f == "los") tr.los_trajectory = s;
                                else tr.nlos_trajectory = s;
                              });
                   Require(c, t.second, where, "scene", !tr.scene.empty());
                   Require(c, t.second, where, "los", !tr.los_trajectory.empty());
                   Require(c, t.second, where, "nlos", !tr.nlos_trajectory.empty());
                   config.trainings.push_back(tr);
                 }
               } else if (k == "feature_sets") {
                 if (!v.IsMap() || v.size() == 0) c.Fail(v, key, "expected a mapping of feature sets, got " + Describe(v));
                 for (const auto& f : v) {
                   ExperimentFeatureSet fs;
                   fs.name = internal::PlainName(c, f.first, key, "a feature set name");
                   fs.line = LineOf(f.second);
                   const std::string where = key + "." + fs.name;
                   ForEachKey(c, f.second, where, {"label", "features"},
                              [&](const std::string& g, const YAML::Node& gv, const std::string& gk) {
                                if (g == "label") fs.label = Scalar(c, gv, gk, "a label");
                                else fs.features = NameList(c, gv, gk);
                              });
                   Require(c, f.second, where, "features", !fs.features.empty());
                   if (fs.label.empty()) fs.label = fs.name;
                   config.feature_sets.push_back(fs);
                 }
               } else if (k == "tests") {
                 if (!v.IsMap() || v.size() == 0) c.Fail(v, key, "expected a mapping of test runs, got " + Describe(v));
                 for (const auto& t : v) {
                   ExperimentTest te;
                   te.name = internal::PlainName(c, t.first, key, "a test name");
                   te.line = LineOf(t.second);
                   const std::string where = key + "." + te.name;
                   ForEachKey(c, t.second, where, {"scene", "layout", "trajectory", "label"},
                              [&](const std::string& f, const YAML::Node& fv, const std::string& fk) {
                                const std::string s = Scalar(c, fv, fk, "a name");
                                if (f == "scene") te.scene = s;
                                else if (f == "layout") te.layout = s;
                                else if (f == "trajectory") te.trajectory = s;
                                else te.label = s;
                              });
                   Require(c, t.second, where, "scene", !te.scene.empty());
                   if (te.label.empty()) te.label = te.name;
                   config.tests.push_back(te);
                 }
               } else if (k == "tables") {
                 if (!v.IsSequence() || v.size() == 0) c.Fail(v, key, "expected a non-empty list of tables, got " + Describe(v));
                 for (size_t i = 0; i < v.size(); ++i) {
                   ExperimentTable t;
                   t.line = LineOf(v[i]);
                   const std::string where = key + "[" + std::to_string(i) + "]";
                   ForEachKey(c, v[i], where, {"id", "caption", "training", "feature_sets", "tests", "paper"},
                              [&](const std::string& f, const YAML::Node& fv, const std::string& fk) {
                                if (f == "id") t.id = internal::PlainName(c, fv, fk, "a table id");
                                else if (f == "caption") t.caption = Scalar(c, fv, fk, "a caption");
                                else if (f == "training") t.training = internal::PlainName(c, fv, fk, "a training set name");
                                else if (f == "feature_sets") t.feature_sets = NameList(c, fv, fk);
                                else if (f == "tests") t.tests = NameList(c, fv, fk);
                                else t.paper = ParsePaperRows(c, fv, fk);
                              });
                   Require(c, v[i], where, "id", !t.id.empty());
                   Require(c, v[i], where, "training", !t.training.empty());
                   Require(c, v[i], where, "feature_sets", !t.feature_sets.empty());
                   Require(c, v[i], where, "tests", !t.tests.empty());
                   config.tables.push_back(t);
                 }
               } else {
                 hyper = v;
                 config.has_hyperparameters = true;
                 ExperimentHyperparameters& h = config.hyperparameters;
                 h.line = LineOf(v);
                 ForEachKey(c, v, key, {"training", "feature_set", "grid", "paper"},
                            [&](const std::string& f, const YAML::Node& fv, const std::string& fk) {
                              if (f == "training") h.training = Scalar(c, fv, fk, "a training set name");
                              else if (f == "feature_set") h.feature_set = Scalar(c, fv, fk, "a feature set name");
                              else if (f == "grid") {
                                std::string grid;
                                for (const std::string& item : NameList(c, fv, fk)) grid += (grid.empty() ? "" : ",") + item;
                                h.grid = grid;
                              } else {
                                if (!fv.IsSequence()) c.Fail(fv, fk, "expected a list of [layers, neurons, epochs, accuracy_pct, precision]");
                                for (size_t i = 0; i < fv.size(); ++i) {
                                  const std::string rk = fk + "[" + std::to_string(i) + "]";
                                  if (!fv[i].IsSequence() || fv[i].size() != 5) {
                                    c.Fail(fv[i], rk, "expected [layers, neurons, epochs, accuracy_pct, precision]");
                                  }
                                  PaperSweepRow r;
                                  r.layers = static_cast<int>(internal::Integer(c, fv[i][0], rk + "[0]", 0, 1000));
                                  r.neurons = static_cast<int>(internal::Integer(c, fv[i][1], rk + "[1]", 1, 100000));
                                  r.epochs = static_cast<int>(internal::Integer(c, fv[i][2], rk + "[2]", 1, 100000));
                                  r.accuracy_pct = Number(c, fv[i][3], rk + "[3]");
                                  r.precision = Number(c, fv[i][4], rk + "[4]");
                                  h.paper.push_back(r);
                                }
                              }
                            });
                 Require(c, v, key, "training", !h.training.empty());
                 Require(c, v, key, "feature_set", !h.feature_set.empty());
                 Require(c, v, key, "grid", !h.grid.empty());
               }
             });
  for (const char* required : {"profiles", "training", "feature_sets", "tests", "tables"}) {
    if (!root[required]) core::ThrowInputError(source, std::string(required) + ": missing required key");
  }
  // Cross references, with the line of the table that names them.
  const YAML::Node tables = root["tables"];
  for (size_t i = 0; i < config.tables.size(); ++i) {
    const ExperimentTable& t = config.tables[i];
    const std::string where = "tables[" + std::to_string(i) + "]";
    if (!config.Training(t.training)) c.Fail(tables[i]["training"], where + ".training", "no training set '" + t.training + "' under training:");
    for (const std::string& f : t.feature_sets) {
      if (!config.FeatureSet(f)) c.Fail(tables[i]["feature_sets"], where + ".feature_sets", "no feature set '" + f + "' under feature_sets:");
    }
    for (const std::string& te : t.tests) {
      if (!config.Test(te)) c.Fail(tables[i]["tests"], where + ".tests", "no test '" + te + "' under tests:");
    }
  }
  std::set<std::string> ids;
  for (size_t i = 0; i < config.tables.size(); ++i) {
    if (!ids.insert(config.tables[i].id).second) c.Fail(tables[i]["id"], "tables[" + std::to_string(i) + "].id", "table id '" + config.tables[i].id + "' is used twice");
  }
  if (config.has_hyperparameters) {
    if (!config.Training(config.hyperparameters.training)) c.Fail(hyper["training"], "hyperparameters.training", "no training set '" + config.hyperparameters.training + "' under training:");
    if (!config.FeatureSet(config.hyperparameters.feature_set)) c.Fail(hyper["feature_set"], "hyperparameters.feature_set", "no feature set '" + config.hyperparameters.feature_set + "' under feature_sets:");
  }
  return config;
}

ExperimentConfig ReadExperimentConfig(const std::string& path) {
  const std::string text = core::ReadConfigFile(path, "cannot open the experiment config");
  return ParseExperimentConfig(text, path);
}

}  // namespace uwb::io
