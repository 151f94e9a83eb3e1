// The ONNX export read back with ONNX's own protobuf messages (Debian's libonnx_proto): graph layout,
// initializers, metadata, a forward pass from the graph's own initializers, and determinism.
#include <gtest/gtest.h>
#include <onnx/onnx_pb.h>

#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "model/classifier.h"
#include "model/onnx_export.h"

namespace uwb::model {
namespace {

// A 3-feature model with a derived feature (fp_rel, and so an fp_law) and a windowed one (std_dt), He
// weights and biases that are not zero (so a bias left out of the graph is seen).
Classifier DerivedFeatureModel(std::vector<int> hidden = {6, 5}, uint64_t seed = 3) {
  FeatureSpec spec;
  spec.names = {"rx", "fp_rel", "std_dt"};
  spec.std_window_s = 0.75;
  spec.fp_law = {-41.5, 1.875, true};
  spec.rx_law = {-38.0, 1.5, true};
  Standardizer norm;
  norm.mean = {-85.5f, -2.25f, 0.031f};
  norm.stddev = {6.5f, 4.75f, 0.02f};
  Mlp mlp(3, std::move(hidden));
  mlp.InitHe(seed);
  for (int l = 0; l < mlp.num_layers(); ++l) {
    for (int k = 0; k < mlp.sizes()[l + 1]; ++k) mlp.params()[mlp.bias_offset(l) + k] = 0.05f * (k + 1) - 0.1f;
  }
  ModelProvenance provenance;
  provenance.training_data = {"rows=100 columns=range_m,los sha256=aa", "rows=50 columns=range_m,los sha256=bb"};
  provenance.training_rows = 120;
  provenance.train_options = "hidden=6,5 epochs=2 batch=64 lr=0.001 seed=1 val=0.2 patience=0 threads=2";
  provenance.val_accuracy = 0.875;
  return Classifier(spec, norm, std::move(mlp), provenance);
}

onnx::ModelProto Parse(const std::string& bytes) {
  onnx::ModelProto model;
  EXPECT_TRUE(model.ParseFromString(bytes));
  return model;
}

std::map<std::string, std::string> Metadata(const onnx::ModelProto& model) {
  std::map<std::string, std::string> m;
  for (const auto& entry : model.metadata_props()) {
    EXPECT_TRUE(m.emplace(entry.key(), entry.value()).second) << "duplicate metadata key " << entry.key();
  }
  return m;
}

const onnx::TensorProto* Initializer(const onnx::GraphProto& graph, const std::string& name) {
  for (const auto& t : graph.initializer()) {
    if (t.name() == name) return &t;
  }
  return nullptr;
}

std::vector<float> Floats(const onnx::TensorProto& t) {
  EXPECT_EQ(t.data_type(), onnx::TensorProto::FLOAT) << t.name();
  std::vector<float> v(t.raw_data().size() / sizeof(float));
  std::memcpy(v.data(), t.raw_data().data(), v.size() * sizeof(float));
  return v;
}

// The graph run by hand, node by node, from its own initializers (ops Sub, Div, Gemm transB=1, Relu,
// Sigmoid only; anything else fails the test).
std::vector<float> Evaluate(const onnx::GraphProto& graph, const std::vector<float>& x, int rows) {
  std::map<std::string, std::vector<float>> values;
  std::map<std::string, int> widths;
  for (const auto& t : graph.initializer()) values[t.name()] = Floats(t);
  values[graph.input(0).name()] = x;
  widths[graph.input(0).name()] = static_cast<int>(x.size()) / rows;
  for (const auto& node : graph.node()) {
    const std::vector<float>& a = values.at(node.input(0));
    const int w = widths.at(node.input(0));
    std::vector<float> y;
    int out_w = w;
    if (node.op_type() == "Sub" || node.op_type() == "Div") {
      const std::vector<float>& b = values.at(node.input(1));
      y = a;
      for (size_t k = 0; k < y.size(); ++k) y[k] = node.op_type() == "Sub" ? y[k] - b[k % w] : y[k] / b[k % w];
    } else if (node.op_type() == "Gemm") {
      EXPECT_EQ(node.attribute_size(), 1);
      EXPECT_EQ(node.attribute(0).name(), "transB");
      EXPECT_EQ(node.attribute(0).i(), 1);
      const onnx::TensorProto* wt = Initializer(graph, node.input(1));
      EXPECT_EQ(wt->dims(1), w);
      out_w = static_cast<int>(wt->dims(0));
      const std::vector<float>& W = values.at(node.input(1));
      const std::vector<float>& bias = values.at(node.input(2));
      y.assign(static_cast<size_t>(rows) * out_w, 0.0f);
      for (int i = 0; i < rows; ++i) {
        for (int o = 0; o < out_w; ++o) {
          double s = bias[o];
          for (int k = 0; k < w; ++k) s += static_cast<double>(a[i * w + k]) * W[o * w + k];
          y[i * out_w + o] = static_cast<float>(s);
        }
      }
    } else if (node.op_type() == "Relu") {
      y = a;
      for (float& v : y) v = std::max(v, 0.0f);
    } else if (node.op_type() == "Sigmoid") {
      y = a;
      for (float& v : y) v = 1.0f / (1.0f + std::exp(-v));
    } else {
      ADD_FAILURE() << "unexpected op " << node.op_type();
      return {};
    }
    values[node.output(0)] = y;
    widths[node.output(0)] = out_w;
  }
  return values.at(graph.output(0).name());
}

TEST(OnnxExport, GraphIsStandardizeThenGemmReluPerLayerThenSigmoid) {
  const Classifier clf = DerivedFeatureModel();
  const onnx::ModelProto model = Parse(ExportOnnx(clf, {"9.8.7"}));
  EXPECT_EQ(model.ir_version(), kOnnxIrVersion);
  ASSERT_EQ(model.opset_import_size(), 1);
  EXPECT_EQ(model.opset_import(0).domain(), "");
  EXPECT_EQ(model.opset_import(0).version(), 13);
  EXPECT_EQ(model.producer_name(), "uwbsim");
  EXPECT_EQ(model.producer_version(), "9.8.7");

  const onnx::GraphProto& g = model.graph();
  ASSERT_EQ(g.input_size(), 1);
  EXPECT_EQ(g.input(0).name(), "features");
  const auto& in = g.input(0).type().tensor_type();
  EXPECT_EQ(in.elem_type(), onnx::TensorProto::FLOAT);
  ASSERT_EQ(in.shape().dim_size(), 2);
  EXPECT_EQ(in.shape().dim(0).dim_param(), "N");
  EXPECT_EQ(in.shape().dim(1).dim_value(), 3);
  ASSERT_EQ(g.output_size(), 1);
  EXPECT_EQ(g.output(0).name(), "p_los");
  EXPECT_EQ(g.output(0).type().tensor_type().shape().dim(1).dim_value(), 1);

  std::vector<std::string> ops;
  for (const auto& node : g.node()) ops.push_back(node.op_type());
  EXPECT_EQ(ops, (std::vector<std::string>{"Sub", "Div", "Gemm", "Relu", "Gemm", "Relu", "Gemm", "Sigmoid"}));
  EXPECT_EQ(g.node(0).input(0), "features");
  EXPECT_EQ(g.node(g.node_size() - 1).output(0), "p_los");

  // Initializers: the standardizer as stored, then each layer's W (out x in, the model file's row-major
  // layout) and b, bit for bit.
  ASSERT_EQ(g.initializer_size(), 2 + 2 * 3);
  ASSERT_NE(Initializer(g, "norm_mean"), nullptr);
  EXPECT_EQ(Floats(*Initializer(g, "norm_mean")), clf.standardizer().mean);
  EXPECT_EQ(Floats(*Initializer(g, "norm_std")), clf.standardizer().stddev);
  const Mlp& mlp = clf.mlp();
  for (int l = 0; l < 3; ++l) {
    const std::string name = "layer" + std::to_string(l);
    const onnx::TensorProto* w = Initializer(g, name + ".weight");
    const onnx::TensorProto* b = Initializer(g, name + ".bias");
    ASSERT_NE(w, nullptr) << name;
    ASSERT_NE(b, nullptr) << name;
    ASSERT_EQ(w->dims_size(), 2);
    EXPECT_EQ(w->dims(0), mlp.sizes()[l + 1]);
    EXPECT_EQ(w->dims(1), mlp.sizes()[l]);
    const float* p = mlp.params().data();
    EXPECT_EQ(Floats(*w), std::vector<float>(p + mlp.weight_offset(l), p + mlp.bias_offset(l)));
    EXPECT_EQ(Floats(*b), std::vector<float>(p + mlp.bias_offset(l), p + mlp.bias_offset(l) + mlp.sizes()[l + 1]));
  }
}

TEST(OnnxExport, MetadataHoldsFeatureOrderSpecAndProvenance) {
  const Classifier clf = DerivedFeatureModel();
  const std::map<std::string, std::string> m = Metadata(Parse(ExportOnnx(clf, {"9.8.7"})));
  EXPECT_EQ(m.at("feature_names"), "rx,fp_rel,std_dt");
  EXPECT_EQ(m.at("feature_spec"), "rx,fp_rel,std_dt; std_window_s=0.75; fp_law=-41.5,1.875");
  EXPECT_EQ(m.at("std_window_s"), "0.75");
  EXPECT_EQ(m.at("uwbsim_version"), "9.8.7");
  EXPECT_EQ(m.at("train_options"), clf.provenance().train_options);
  EXPECT_EQ(m.at("source_model_sha256").size(), 64u);
  // Every header field of the model file, the two training files on one entry.
  EXPECT_EQ(m.at("uwbsim_model.training_data"),
            "rows=100 columns=range_m,los sha256=aa\nrows=50 columns=range_m,los sha256=bb");
  EXPECT_EQ(m.at("uwbsim_model.layers"), "3,6,5,1");
  EXPECT_EQ(m.at("uwbsim_model.rx_law"), "-38,1.5");
  EXPECT_EQ(m.at("uwbsim_model.norm_std"), "6.5,4.75,0.02");
  EXPECT_EQ(m.at("uwbsim_model.val_accuracy"), "0.875");
  EXPECT_EQ(m.count("uwbsim_model.weights"), 0u);

  // A model of the paper's power features only: no window, no law in its spec.
  FeatureSpec power;
  power.names = {"rx", "fp", "rssd"};
  Classifier plain(power, Standardizer{{0, 0, 0}, {1, 1, 1}}, Mlp(3, {2}), {});
  const std::map<std::string, std::string> p = Metadata(Parse(ExportOnnx(plain, {"1"})));
  EXPECT_EQ(p.at("feature_spec"), "rx,fp,rssd");
  EXPECT_EQ(p.count("std_window_s"), 0u);
}

// The graph evaluated from its own initializers gives the C++ model's P(LOS) on raw features.
TEST(OnnxExport, GraphFromItsInitializersMatchesTheClassifier) {
  for (const std::vector<int>& hidden : {std::vector<int>{6, 5}, std::vector<int>{}}) {
    const Classifier clf = DerivedFeatureModel(hidden);
    const onnx::ModelProto model = Parse(ExportOnnx(clf, {"1"}));
    FeatureMatrix x;
    x.rows = 200;
    x.cols = 3;
    std::mt19937 rng(5);
    std::normal_distribution<float> z(0.0f, 1.5f);
    for (int i = 0; i < x.rows; ++i) {
      for (int j = 0; j < x.cols; ++j) x.data.push_back(clf.standardizer().mean[j] + z(rng) * clf.standardizer().stddev[j]);
    }
    const std::vector<float> expected = clf.PredictFeatures(x);
    const std::vector<float> got = Evaluate(model.graph(), x.data, x.rows);
    ASSERT_EQ(got.size(), expected.size());
    double max_diff = 0.0;
    for (size_t i = 0; i < got.size(); ++i) max_diff = std::max(max_diff, std::abs(double{got[i]} - expected[i]));
    EXPECT_LT(max_diff, 1e-6) << "hidden " << hidden.size();
  }
}

TEST(OnnxExport, SameModelGivesSameBytesAndAnotherModelOthers) {
  const std::string a = ExportOnnx(DerivedFeatureModel(), {"0.1.0"});
  EXPECT_EQ(ExportOnnx(DerivedFeatureModel(), {"0.1.0"}), a);
  EXPECT_EQ(ExportOnnx(Classifier::Deserialize(DerivedFeatureModel().Serialize(), "m.uwbmodel"), {"0.1.0"}), a);
  EXPECT_NE(ExportOnnx(DerivedFeatureModel({6, 5}, 4), {"0.1.0"}), a);
}

}  // namespace
}  // namespace uwb::model
