// uwbsim._uwbsim: the Python bindings, a thin shell over pipeline/ and the libraries (python/README.md).
// Tables go out as numpy arrays that own the C++ column buffers (no copy, no Python loop), and come back
// in as any mapping of column name to array-like (a dict, a uwbsim.Table, a pandas DataFrame). Bad input
// raises ValueError with the library's one-line message (a CLI flag it names given as the keyword that
// sets it); long calls release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cctype>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/estimate.h"
#include "core/measurement.h"
#include "core/measurement_csv.h"
#include "core/measurement_table.h"
#include "io/measurement_log.h"
#include "io/ros2_bag.h"
#include "io/run_metadata.h"
#include "localization/error_statistics.h"
#include "model/classifier.h"
#include "model/features.h"
#include "model/trainer.h"
#include "pipeline/generate.h"
#include "pipeline/jobs.h"
#include "pipeline/localize.h"
#include "pipeline/messages.h"
#include "pipeline/models.h"
#include "sim/generator.h"
#include "sim/scene.h"

namespace py = pybind11;

namespace uwb::python {
namespace {

// The library's messages name a few CLI flags (where a LinkTrack stream's anchors go, which bag topic to
// read) and a few options by their field; from Python each is the keyword that sets it. Flags and fields
// are replaced where they stand as a word, as apps/ WithFlagNames replaces fields by flags.
std::string WithPythonNames(std::string s) {
  static const std::pair<const char*, const char*> kNames[] = {
      {"--anchors FILE.yaml", "anchors='FILE.yaml' (read_linktrack, read_mcap)"},
      {"--anchors", "anchors="},
      {"--topic", "topic="},
      {"tag_z_m", "tag_z"},
      {"anchor_position_error_m", "anchor_error_m"},
      {"file_labels", "labels"}};
  auto is_word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; };
  for (const auto& [from, to] : kNames) {
    const std::string name = from, keyword = to;
    for (size_t at = s.find(name); at != std::string::npos; at = s.find(name, at)) {
      const bool starts = at == 0 || (!is_word(s[at - 1]) && s[at - 1] != '\'');
      const size_t end = at + name.size();
      const bool ends = end == s.size() || (!is_word(s[end]) && s[end] != '\'');
      if (starts && ends) {
        s.replace(at, name.size(), keyword);
        at += keyword.size();
      } else {
        at = end;
      }
    }
  }
  return s;
}

// A numpy masked array would reach the library as its data with the mask dropped: refused, naming `where`.
void RefuseMasked(const py::handle& values, const std::string& where) {
  static const py::handle masked = py::object(py::module_::import("numpy.ma").attr("MaskedArray")).release();
  if (py::isinstance(values, masked)) {
    throw py::type_error(where + ": expected plain values, got a numpy masked array (its mask would be ignored); "
                                 "fill it first, e.g. .filled(numpy.nan), or drop the masked rows");
  }
}

// A numpy array owning `values` (moved to the heap; freed when the array is).
template <typename Vector>
py::array Own(Vector&& values) {
  using T = typename Vector::value_type;
  auto* heap = new Vector(std::move(values));
  py::capsule owner(heap, [](void* p) { delete static_cast<Vector*>(p); });
  return py::array_t<T>({static_cast<py::ssize_t>(heap->size())}, {static_cast<py::ssize_t>(sizeof(T))},
                        heap->data(), owner);
}

// Condition codes as the CSV's words (a numpy object array, as pandas reads the column; NaN for unknown).
py::array ConditionWords(const core::ColumnVector<uint8_t>& codes) {
  py::object words[4] = {py::float_(core::kNaN), py::str(core::ConditionName(core::Condition::kLos)),
                         py::str(core::ConditionName(core::Condition::kNlosSoft)),
                         py::str(core::ConditionName(core::Condition::kNlosHard))};
  py::array out(py::dtype("O"), std::vector<py::ssize_t>{static_cast<py::ssize_t>(codes.size())});
  auto* cells = static_cast<PyObject**>(out.mutable_data());
  for (size_t i = 0; i < codes.size(); ++i) {
    PyObject* w = words[codes[i] < 4 ? codes[i] : 0].ptr();
    Py_INCREF(w);
    Py_XDECREF(cells[i]);
    cells[i] = w;
  }
  return out;
}

// (columns dict, source, run metadata JSON or None): what uwbsim.Table wraps.
py::tuple TableTuple(core::MeasurementTable&& table, const std::optional<io::RunMetadata>& meta) {
  py::dict columns;
  for (core::TableColumn& c : table.columns) {
    switch (c.type) {
      case core::TableColumn::Type::kReal: columns[py::str(c.name)] = Own(std::move(c.real)); break;
      case core::TableColumn::Type::kInteger: columns[py::str(c.name)] = Own(std::move(c.integer)); break;
      case core::TableColumn::Type::kCondition: columns[py::str(c.name)] = ConditionWords(c.condition); break;
    }
  }
  py::object meta_json = meta ? py::object(py::str(io::FormatRunMetadata(*meta))) : py::none();
  return py::make_tuple(columns, table.source, meta_json);
}

py::tuple LogTuple(const core::MeasurementLog& log, const std::optional<io::RunMetadata>& meta) {
  return TableTuple(core::ToMeasurementTable(log), meta);
}

// A mapping of column name -> array-like (a dict, a uwbsim.Table, a pandas DataFrame) as a MeasurementTable:
// the columns FromMeasurementTable reads as float64, `condition` from its words; any other column is left
// out, as the CSV reader ignores unknown columns.
core::MeasurementTable TableFrom(const py::handle& mapping, const std::string& source) {
  if (!py::hasattr(mapping, "items")) {
    core::ThrowInputError(source, "expected a table: a mapping of column name to values (a dict, a uwbsim.Table or a "
                                  "pandas DataFrame)");
  }
  core::MeasurementTable table;
  table.source = source;
  table.rows = -1;
  py::object numpy = py::module_::import("numpy");
  for (const py::handle& item : mapping.attr("items")()) {
    const auto pair = item.cast<py::tuple>();
    core::TableColumn c;
    c.name = py::str(pair[0]);
    if (!core::IsMeasurementTableColumn(c.name)) continue;
    const std::string where = source + ": column '" + c.name + "'";
    RefuseMasked(pair[1], where);
    py::object values;
    try {
      values = numpy.attr("asarray")(pair[1], py::arg("dtype") = c.name == "condition" ? "O" : "f8");
    } catch (const py::error_already_set& e) {
      core::ThrowInputError(where, std::string("expected numbers: ") + e.what());
    }
    if (py::cast<int>(values.attr("ndim")) != 1) core::ThrowInputError(where, "expected a 1-D column of values");
    if (c.name == "condition") {
      c.type = core::TableColumn::Type::kCondition;
      long row = 0;
      for (const py::handle& v : values) {
        core::Condition condition = core::Condition::kUnknown;
        const bool empty = v.is_none() || (py::isinstance<py::float_>(v) && std::isnan(v.cast<double>()));
        const std::string word = empty ? "" : std::string(py::str(v));
        if (!empty && (!py::isinstance<py::str>(v) || !core::ParseCondition(word, &condition))) {
          core::ThrowInputError(source + ": row " + std::to_string(row + 1),
                                "column 'condition': expected los, nlos_soft or nlos_hard, got '" + word + "'");
        }
        c.condition.push_back(static_cast<uint8_t>(condition));
        ++row;
      }
    } else {
      auto real = py::array_t<double, py::array::c_style>::ensure(values);
      if (!real) core::ThrowInputError(where, "expected numbers");
      c.real.assign(real.data(), real.data() + real.size());
    }
    if (table.rows < 0) table.rows = c.size();
    table.columns.push_back(std::move(c));
  }
  if (table.rows < 0) table.rows = 0;
  return table;
}

// A table's `source` attribute (a uwbsim.Table's), else `fallback`.
std::string SourceOf(const py::handle& table, const std::string& fallback) {
  return py::hasattr(table, "source") && !table.attr("source").is_none() ? table.attr("source").cast<std::string>()
                                                                          : fallback;
}

core::MeasurementLog LogFrom(const py::handle& table, const std::string& source) {
  return core::FromMeasurementTable(TableFrom(table, source));
}

std::optional<io::RunMetadata> MetadataFrom(const py::object& json, const std::string& source) {
  if (json.is_none()) return std::nullopt;
  return io::ParseRunMetadata(json.cast<std::string>(), source + " metadata");
}

// The library's warnings as Python warnings (UserWarning; a filter that turns them into errors is not honoured
// there: the call goes on). Notes and progress are dropped. Safe to call with the GIL released.
pipeline::Messages PythonWarnings() {
  pipeline::Messages messages;
  messages.warning = [](const std::string& text) {
    py::gil_scoped_acquire gil;
    if (PyErr_WarnEx(PyExc_UserWarning, WithPythonNames(text).c_str(), 1) != 0) PyErr_Clear();
  };
  return messages;
}

// ---- scenes -------------------------------------------------------------------------------------

py::dict AnchorDict(const core::Anchor& a) {
  return py::dict(py::arg("id") = a.id, py::arg("x") = a.p_WA.x(), py::arg("y") = a.p_WA.y(),
                  py::arg("z") = a.p_WA.z());
}

py::dict TrajectoryDict(const sim::Trajectory& t) {
  std::vector<double> xy;
  for (const Eigen::Vector2d& w : t.waypoints_W) xy.insert(xy.end(), {w.x(), w.y()});
  py::array waypoints = Own(std::move(xy)).attr("reshape")(-1, 2);
  return py::dict(py::arg("waypoints") = waypoints, py::arg("speed_mps") = t.speed_mps, py::arg("loop") = t.loop);
}

py::dict MaterialDict(const sim::Material& m) {
  return py::dict(py::arg("relative_permittivity") = m.relative_permittivity,
                  py::arg("attenuation_db_per_m") = m.attenuation_db_per_m,
                  py::arg("reflection_loss_db") = m.reflection_loss_db);
}

// A uwbsim.Scene: the scene parsed from `yaml_text`, which it pickles as (with `given` and its source).
struct PyScene {
  std::string given;  // the name or path, as GenerateOptions::scene takes it (for the run metadata)
  std::shared_ptr<const sim::Scene> scene;
  std::string yaml_text;  // the scene file's text, as read
};

PyScene SceneFromText(const std::string& given, const std::string& source, const std::string& yaml_text) {
  return {given, std::make_shared<const sim::Scene>(sim::ParseScene(yaml_text, source)), yaml_text};
}

PyScene LoadScene(const std::string& name_or_path) {
  auto scene = std::make_shared<const sim::Scene>(sim::LoadScene(name_or_path));
  return {name_or_path, scene, core::ReadWholeFile(sim::ScenePath(name_or_path))};
}

py::tuple Generate(const PyScene& s, const std::optional<std::string>& trajectory, double duration_s, uint64_t seed,
                   const std::vector<std::pair<std::string, std::string>>& sets, bool randomize,
                   const std::optional<std::string>& layout, double rate_hz, int people, bool escort,
                   double anchor_error_m, int jobs) {
  pipeline::GenerateOptions options;
  options.scene = s.given;
  options.loaded_scene = s.scene;  // the Scene's own text, even when the file has changed (or is elsewhere)
  options.trajectory = trajectory.value_or("");
  options.layout = layout.value_or("");
  options.duration_s = duration_s;
  options.seed = seed;
  options.sets = sets;
  options.randomize = randomize;
  options.rate_hz = rate_hz;
  options.people = people;
  options.escort = escort;
  options.anchor_position_error_m = anchor_error_m;
  options.jobs = jobs;
  pipeline::GeneratedTable run;
  {
    py::gil_scoped_release release;
    run = pipeline::GenerateTable(options, PythonWarnings());
  }
  return TableTuple(std::move(run.table), run.report.metadata);
}

// ---- data in --------------------------------------------------------------------------------------

// The log, then its run metadata (in that order, so a bad log is reported first, as the CLI does).
py::tuple WithMetadata(core::MeasurementLog&& log, const std::string& path) {
  const std::optional<io::RunMetadata> meta = io::ReadRunMetadataFor(path);
  return LogTuple(log, meta);
}

py::tuple ReadCsv(const std::string& path) { return WithMetadata(core::ReadMeasurementCsv(path), path); }

py::tuple ReadLinkTrack(const std::string& path, const std::optional<std::string>& anchors) {
  core::ThrowIfNotRegularFile(path);
  if (!io::IsLinkTrackFile(path)) {
    core::ThrowInputError(path, "expected a LinkTrack NodeFrame2 stream (a .bin file, or one starting 0x55 0x04)");
  }
  io::BagReadOptions source;
  source.anchors_path = anchors.value_or("");
  return WithMetadata(io::LoadMeasurementLog(path, nullptr, {}, nullptr, source), path);
}

py::tuple ReadMcap(const std::string& path, const std::optional<std::string>& topic,
                   const std::optional<std::string>& anchors) {
  io::BagReadOptions source;
  source.topic = topic.value_or("");
  source.anchors_path = anchors.value_or("");
  return WithMetadata(io::ReadRos2BagLog(path, source), path);
}

// ---- classifier -----------------------------------------------------------------------------------

py::array_t<double> ProbaColumns(const std::vector<double>& p_los) {
  py::array_t<double> out({static_cast<py::ssize_t>(p_los.size()), static_cast<py::ssize_t>(2)});
  auto o = out.mutable_unchecked<2>();
  for (size_t i = 0; i < p_los.size(); ++i) {
    o(i, 0) = 1.0 - p_los[i];
    o(i, 1) = p_los[i];
  }
  return out;
}

// [P(NLOS), P(LOS)] per row, as scikit-learn's predict_proba with classes_ [0, 1] (1 = LOS): from a table,
// features computed as `classify` computes them; from an (N, F) array, the model's raw features in order.
py::array_t<double> PredictProba(const model::Classifier& clf, const py::object& data) {
  std::vector<double> p_los;
  RefuseMasked(data, "features");
  if (py::isinstance<py::array>(data) && data.cast<py::array>().ndim() == 2) {
    auto x = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(data);
    if (!x) core::ThrowInputError("features", "expected an (N, F) array of numbers");
    if (x.shape(0) > std::numeric_limits<int>::max()) core::ThrowInputError("features", "expected at most 2^31 - 1 rows");
    const auto cols = static_cast<size_t>(x.shape(1));
    if (cols != clf.feature_names().size()) {
      core::ThrowInputError("features", "expected " + std::to_string(clf.feature_names().size()) +
                                            " columns (" + model::JoinNames(clf.feature_names()) + "), got " +
                                            std::to_string(cols));
    }
    model::FeatureMatrix m;
    m.rows = static_cast<int>(x.shape(0));
    m.cols = static_cast<int>(cols);
    m.data.assign(x.data(), x.data() + x.size());
    std::vector<float> p;
    {
      py::gil_scoped_release release;
      p = clf.PredictFeatures(m);
    }
    p_los.assign(p.begin(), p.end());
  } else {
    const core::MeasurementLog log = LogFrom(data, "table");
    py::gil_scoped_release release;
    p_los = clf.PredictLos(log);
  }
  return ProbaColumns(p_los);
}

py::dict ProvenanceDict(const model::Classifier& clf) {
  const model::ModelProvenance& p = clf.provenance();
  return py::dict(py::arg("training_data") = p.training_data, py::arg("training_rows") = p.training_rows,
                  py::arg("train_options") = p.train_options, py::arg("val_accuracy") = p.val_accuracy,
                  py::arg("feature_lo") = p.feature_lo, py::arg("feature_hi") = p.feature_hi);
}

model::Classifier Train(const py::list& tables, const std::vector<std::string>& features,
                        const std::optional<std::string>& hidden, std::optional<int> epochs, std::optional<int> batch,
                        std::optional<double> lr, std::optional<uint64_t> seed, std::optional<int> threads,
                        std::optional<double> val_fraction, std::optional<int> patience,
                        const std::optional<std::string>& balance, std::optional<double> std_window_s,
                        bool recompute_std, long max_rows, const std::vector<int>& labels,
                        const std::optional<std::string>& out) {
  pipeline::TrainJobOptions job;
  job.features.names = model::ResolveFeatureNames(features, "features");
  if (hidden) job.train.hidden = model::ParseHidden(*hidden, "hidden");
  if (epochs) job.train.epochs = *epochs;
  if (batch) job.train.batch = *batch;
  if (lr) job.train.lr = *lr;
  if (seed) job.train.seed = *seed;
  if (threads) job.train.threads = *threads;
  if (val_fraction) job.train.val_fraction = *val_fraction;
  if (patience) job.train.early_stop_patience = *patience;
  if (balance) job.train.balance = model::ParseClassBalance(*balance, "balance");
  if (std_window_s) job.features.std_window_s = *std_window_s;
  job.features.recompute_std = recompute_std;
  job.max_rows = max_rows;
  job.file_labels = labels;
  job.out = out.value_or("");
  std::vector<core::MeasurementLog> logs;
  for (size_t i = 0; i < tables.size(); ++i) {
    const py::handle t = tables[i];
    logs.push_back(LogFrom(t, SourceOf(t, "tables[" + std::to_string(i) + "]")));
  }
  py::gil_scoped_release release;
  return pipeline::TrainOnLogs(std::move(logs), job, nullptr, PythonWarnings()).model;
}

// ---- localization ---------------------------------------------------------------------------------

// The results CSV's columns in its order (core/estimate_csv.h: t_s,method,x,y,z,status,n_anchors,error_m, and
// with `condition_column` condition_number, as --cond-column), one row per epoch and method, each value
// rounded as the CSV writes it (core::RoundFixed), so that they equal the CSV read back.
py::dict EstimatesDict(const std::vector<core::EpochEstimate>& estimates, bool condition_column) {
  const size_t n = estimates.size();
  std::vector<double> t(n), x(n), y(n), z(n), err(n), cond(n);
  std::vector<int64_t> anchors(n);
  constexpr int kMethods = static_cast<int>(core::Method::kOracle) + 1;
  py::str method_names[kMethods], status_names[core::kNumSolveStatuses];
  for (int k = 0; k < kMethods; ++k) method_names[k] = core::MethodName(static_cast<core::Method>(k));
  for (int k = 0; k < core::kNumSolveStatuses; ++k) {
    status_names[k] = core::SolveStatusName(static_cast<core::SolveStatus>(k));
  }
  py::array methods(py::dtype("O"), std::vector<py::ssize_t>{static_cast<py::ssize_t>(n)});
  py::array statuses(py::dtype("O"), std::vector<py::ssize_t>{static_cast<py::ssize_t>(n)});
  auto* mc = static_cast<PyObject**>(methods.mutable_data());
  auto* sc = static_cast<PyObject**>(statuses.mutable_data());
  for (size_t i = 0; i < n; ++i) {
    const core::EpochEstimate& e = estimates[i];
    t[i] = core::RoundFixed(e.t_s, 6);
    x[i] = core::RoundFixed(e.p_WT.x(), 6);
    y[i] = core::RoundFixed(e.p_WT.y(), 6);
    z[i] = core::RoundFixed(e.p_WT.z(), 6);
    anchors[i] = e.n_anchors;
    err[i] = core::RoundFixed(e.error_m, 6);
    cond[i] = core::RoundFixed(std::isfinite(e.condition_number) ? e.condition_number : core::kNaN, 3);
    for (auto [cells, word] : {std::pair{mc, method_names[static_cast<int>(e.method)].ptr()},
                               std::pair{sc, status_names[static_cast<int>(e.status)].ptr()}}) {
      Py_INCREF(word);
      Py_XDECREF(cells[i]);
      cells[i] = word;
    }
  }
  py::dict d;
  d["t_s"] = Own(std::move(t));
  d["method"] = methods;
  d["x"] = Own(std::move(x));
  d["y"] = Own(std::move(y));
  d["z"] = Own(std::move(z));
  d["status"] = statuses;
  d["n_anchors"] = Own(std::move(anchors));
  d["error_m"] = Own(std::move(err));
  if (condition_column) d["condition_number"] = Own(std::move(cond));
  return d;
}

// A localize() result's estimates, kept as the library made them for evaluate().
struct Estimates {
  std::vector<core::EpochEstimate> rows;
};

py::dict SummaryDict(const std::vector<localization::MethodSummary>& summaries) {
  py::dict out;
  for (const localization::MethodSummary& s : summaries) {
    py::dict counts;
    for (int k = 0; k < core::kNumSolveStatuses; ++k) {
      counts[core::SolveStatusName(static_cast<core::SolveStatus>(k))] = s.status_counts[k];
    }
    out[core::MethodName(s.method)] = py::dict(
        py::arg("epochs") = s.n_epochs, py::arg("status_counts") = counts, py::arg("availability") = s.availability,
        py::arg("errors") = s.error.n, py::arg("mean_m") = s.error.mean_m, py::arg("median_m") = s.error.median_m,
        py::arg("sd_m") = s.error.sd_m, py::arg("rmse_m") = s.error.rmse_m, py::arg("p90_m") = s.error.p90_m,
        py::arg("p95_m") = s.error.p95_m, py::arg("improvement_vs_nwls_pct") = s.improvement_pct,
        py::arg("condition_number_median") = s.condition_median,
        py::arg("condition_number_p95") = s.condition_p95);
  }
  return out;
}

py::dict Localize(const py::object& table, const py::object& metadata_json, const std::vector<std::string>& methods,
                  const model::Classifier* classifier, std::optional<double> tag_z, int dims, double epoch_window_s,
                  bool condition_column) {
  pipeline::LocalizeJobOptions options;
  for (const std::string& name : methods) {
    core::Method m;
    if (!core::ParseMethodName(name, &m)) {
      core::ThrowInputError("methods", "expected " + std::string(core::AllMethodNames()) + ", got '" + name + "'");
    }
    options.methods.push_back(m);
  }
  options.localize.solver.dims = dims;
  options.localize.epoch_window_s = epoch_window_s;
  if (tag_z) options.localize.tag_z_m = *tag_z;
  const std::string source = SourceOf(table, "table");
  const core::MeasurementLog log = LogFrom(table, source);
  const std::optional<io::RunMetadata> meta = MetadataFrom(metadata_json, source);
  pipeline::LocalizeReport report;
  {
    py::gil_scoped_release release;
    report = pipeline::LocalizeLog(log, meta, classifier, options, PythonWarnings());
  }
  py::dict out = EstimatesDict(report.estimates, condition_column);
  return py::dict(py::arg("columns") = out, py::arg("summary") = SummaryDict(report.summaries),
                  py::arg("table") = localization::FormatSummaryTable(report.summaries),
                  py::arg("estimates") = Estimates{std::move(report.estimates)});
}

// The paper's table of a localize() result, or of a results CSV (`uwbsim localize --out`) as `uwbsim
// evaluate` reads it.
py::dict Evaluate(const py::object& results) {
  std::vector<localization::MethodSummary> summaries;
  if (py::isinstance<Estimates>(results)) {
    summaries = localization::Summarize(results.cast<const Estimates&>().rows);
  } else if (py::isinstance<py::str>(results)) {
    pipeline::EvaluateJobOptions options;
    options.results = results.cast<std::string>();
    summaries = pipeline::EvaluateResults(options).summaries;
  } else {
    core::ThrowInputError("results", "expected what uwbsim.localize returned, or a results CSV file");
  }
  return py::dict(py::arg("summary") = SummaryDict(summaries),
                  py::arg("table") = localization::FormatSummaryTable(summaries));
}

}  // namespace
}  // namespace uwb::python

PYBIND11_MODULE(_uwbsim, m) {
  using namespace uwb::python;
  namespace model = uwb::model;
  namespace pipeline = uwb::pipeline;
  m.doc() = "uwbsim's C++ library: scenes, generation, the NLOS classifier and localization";
  // uwbsim.InputError (a ValueError) for the library's bad-input errors, its message in Python's names.
  static py::exception<uwb::core::InputError> input_error(m, "InputError", PyExc_ValueError);
  input_error.attr("__doc__") = "Bad input (a file, a table, an option), as the CLI refuses it: a ValueError whose "
                                "message names the file, row, column or keyword and what was expected.";
  py::register_exception_translator([](std::exception_ptr e) {
    try {
      if (e) std::rethrow_exception(e);
    } catch (const uwb::core::InputError& error) {
      PyErr_SetString(input_error.ptr(), WithPythonNames(error.what()).c_str());
    }
  });
  m.attr("__version__") = pipeline::Version();
  // The library's limits the CLI's flags check against (uwbsim/__init__.py checks the keywords with them).
  m.attr("_limits") = py::dict(py::arg("max_duration_s") = uwb::sim::kMaxDurationS,
                               py::arg("max_rate_hz") = uwb::sim::kMaxRateHz, py::arg("max_jobs") = pipeline::kMaxJobs,
                               py::arg("max_epochs") = model::kMaxEpochs, py::arg("max_batch") = model::kMaxBatch);

  py::class_<PyScene>(m, "SceneData")
      .def_readonly("given", &PyScene::given)
      .def_property_readonly("yaml_text", [](const PyScene& s) { return py::bytes(s.yaml_text); })
      .def_property_readonly("name", [](const PyScene& s) { return s.scene->name; })
      .def_property_readonly("source", [](const PyScene& s) { return s.scene->source; })
      .def_property_readonly("default_layout", [](const PyScene& s) { return s.scene->default_layout; })
      .def_property_readonly("default_trajectory", [](const PyScene& s) { return s.scene->default_trajectory; })
      .def_property_readonly("layouts",
                             [](const PyScene& s) {
                               py::dict d;
                               for (const uwb::sim::AnchorLayout& l : s.scene->layouts) {
                                 py::list anchors;
                                 for (const uwb::core::Anchor& a : l.anchors) anchors.append(AnchorDict(a));
                                 d[py::str(l.name)] = anchors;
                               }
                               return d;
                             })
      .def_property_readonly("trajectories",
                             [](const PyScene& s) {
                               py::dict d;
                               for (const uwb::sim::Trajectory& t : s.scene->trajectories) d[py::str(t.name)] = TrajectoryDict(t);
                               return d;
                             })
      .def_property_readonly("materials",
                             [](const PyScene& s) {
                               py::dict d;
                               for (const uwb::sim::Material& mat : s.scene->materials) d[py::str(mat.name)] = MaterialDict(mat);
                               return d;
                             })
      .def_property_readonly("people", [](const PyScene& s) {
        py::list names;
        for (const uwb::sim::Person& p : s.scene->people) names.append(p.name);
        return names;
      });
  m.def("load_scene", &LoadScene, py::arg("name_or_path"), py::call_guard<py::gil_scoped_release>());
  m.def("scene_from_text", &SceneFromText, py::arg("given"), py::arg("source"), py::arg("yaml_text"),
        py::call_guard<py::gil_scoped_release>());
  m.def("builtin_scenes", &uwb::sim::BuiltInSceneNames);
  m.def("generate", &Generate, py::arg("scene"), py::arg("trajectory"), py::arg("duration_s"), py::arg("seed"),
        py::arg("sets"), py::arg("randomize"), py::arg("layout"), py::arg("rate_hz"), py::arg("people"),
        py::arg("escort"), py::arg("anchor_error_m"), py::arg("jobs"));
  m.def("refuse_masked", &RefuseMasked, py::arg("values"), py::arg("where"));
  m.def("read_csv", &ReadCsv, py::arg("path"));
  m.def("read_linktrack", &ReadLinkTrack, py::arg("path"), py::arg("anchors") = py::none());
  m.def("read_mcap", &ReadMcap, py::arg("path"), py::arg("topic") = py::none(), py::arg("anchors") = py::none());

  py::class_<model::Classifier>(m, "ClassifierData")
      .def_property_readonly("feature_names", &model::Classifier::feature_names)
      .def_property_readonly("hidden", [](const model::Classifier& c) { return model::FormatHidden(c.mlp().hidden()); })
      .def_property_readonly("source", &model::Classifier::source)
      .def_property_readonly("provenance", &ProvenanceDict)
      .def("to_bytes", [](const model::Classifier& c) { return py::bytes(c.Serialize()); })
      .def("save", &model::Classifier::Save, py::arg("path"))
      .def("to_onnx",
           [](const model::Classifier& c) { return py::bytes(pipeline::ExportBytes(c, pipeline::ExportFormat::kOnnx)); })
      .def("predict_proba", &PredictProba, py::arg("data"));
  m.def("load_model", &model::Classifier::Load, py::arg("path"));
  m.def("model_from_bytes",
        [](const py::bytes& b, const std::string& where) { return model::Classifier::Deserialize(b, where); },
        py::arg("data"), py::arg("where") = "bytes");
  m.def("train", &Train, py::arg("tables"), py::arg("features"), py::arg("hidden"), py::arg("epochs"),
        py::arg("batch"), py::arg("lr"), py::arg("seed"), py::arg("threads"), py::arg("val_fraction"),
        py::arg("patience"), py::arg("balance"), py::arg("std_window_s"), py::arg("recompute_std"),
        py::arg("max_rows"), py::arg("labels"), py::arg("out"));
  m.def("localize", &Localize, py::arg("table"), py::arg("metadata"), py::arg("methods"), py::arg("model"),
        py::arg("tag_z"), py::arg("dims"), py::arg("epoch_window_s"), py::arg("condition_column"));
  py::class_<Estimates>(m, "Estimates");
  m.def("evaluate", &Evaluate, py::arg("results"));
}
