#include "model/onnx_export.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <onnx/onnx_pb.h>

#include <algorithm>
#include <cstring>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/sha256.h"

namespace uwb::model {
namespace {

using HeaderFieldList = std::vector<std::pair<std::string, std::string>>;

// The value of the first header field `key` ("" when the model file has none).
std::string FieldValue(const HeaderFieldList& fields, const std::string& key) {
  for (const auto& [k, v] : fields) {
    if (k == key) return v;
  }
  return "";
}

bool Has(const std::vector<std::string>& names, const char* name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// What a runtime needs besides the weights to compute the input: the names in order, then the settings
// the features named use ("rx,fp_rel,rssd,std_dt; std_window_s=0.5; fp_law=-41.2,1.93").
std::string FeatureSpecText(const FeatureSpec& spec, const HeaderFieldList& fields) {
  std::string text = JoinNames(spec.names);
  const bool std_feature = Has(spec.names, "std");
  if (std_feature || Has(spec.names, "std_dt")) text += "; std_window_s=" + FieldValue(fields, "std_window_s");
  if (std_feature) text += "; recompute_std=" + FieldValue(fields, "recompute_std");
  if (Has(spec.names, "fp_rel")) text += "; fp_law=" + FieldValue(fields, "fp_law");
  if (Has(spec.names, "rx_rel")) text += "; rx_law=" + FieldValue(fields, "rx_law");
  return text;
}

void AddMetadata(onnx::ModelProto* model, const std::string& key, const std::string& value) {
  onnx::StringStringEntryProto* entry = model->add_metadata_props();
  entry->set_key(key);
  entry->set_value(value);
}

// A float32 initializer from `values`, little-endian raw_data (x86-64 and aarch64 are little-endian).
void AddInitializer(onnx::GraphProto* graph, const std::string& name, const std::vector<int64_t>& dims,
                    const float* values, size_t count) {
  onnx::TensorProto* t = graph->add_initializer();
  t->set_name(name);
  t->set_data_type(onnx::TensorProto::FLOAT);
  for (int64_t d : dims) t->add_dims(d);
  std::string raw(count * sizeof(float), '\0');
  std::memcpy(raw.data(), values, raw.size());
  t->set_raw_data(std::move(raw));
}

onnx::NodeProto* AddNode(onnx::GraphProto* graph, const std::string& op, const std::string& name,
                         const std::vector<std::string>& inputs, const std::string& output) {
  onnx::NodeProto* node = graph->add_node();
  node->set_op_type(op);
  node->set_name(name);
  for (const std::string& in : inputs) node->add_input(in);
  node->add_output(output);
  return node;
}

// A float32 [N, width] graph input or output, N symbolic.
void SetBatchOfRows(onnx::ValueInfoProto* value, const std::string& name, int width, const std::string& doc) {
  value->set_name(name);
  value->set_doc_string(doc);
  onnx::TypeProto_Tensor* tensor = value->mutable_type()->mutable_tensor_type();
  tensor->set_elem_type(onnx::TensorProto::FLOAT);
  tensor->mutable_shape()->add_dim()->set_dim_param("N");
  tensor->mutable_shape()->add_dim()->set_dim_value(width);
}

}  // namespace

std::string ExportOnnx(const Classifier& classifier, const OnnxExportOptions& options) {
  const Mlp& mlp = classifier.mlp();
  const Standardizer& norm = classifier.standardizer();
  const std::vector<std::string>& names = classifier.feature_names();
  const int width = static_cast<int>(names.size());
  UWB_CHECK(width == mlp.inputs() && norm.mean.size() == names.size() && norm.stddev.size() == names.size());
  const HeaderFieldList fields = classifier.HeaderFields();

  onnx::ModelProto model;
  model.set_ir_version(kOnnxIrVersion);
  onnx::OperatorSetIdProto* opset = model.add_opset_import();
  opset->set_domain("");
  opset->set_version(kOnnxOpsetVersion);
  model.set_producer_name("uwbsim");
  model.set_producer_version(options.producer_version);
  model.set_doc_string("uwbsim NLOS classifier: P(LOS) of one UWB range from its features " + JoinNames(names) +
                       " (an MLP with ReLU hidden layers and a sigmoid output; exported by `uwbsim export`)");

  onnx::GraphProto* graph = model.mutable_graph();
  graph->set_name("uwbsim_nlos_mlp");
  SetBatchOfRows(graph->add_input(), kOnnxInputName, width,
                 "raw features, one range per row, columns in metadata feature_names order: " + JoinNames(names));
  SetBatchOfRows(graph->add_output(), kOnnxOutputName, 1, "P(LOS) in [0, 1]");

  // The C++ model computes (x - mean) / std in float32; Sub then Div rounds the same way.
  AddInitializer(graph, "norm_mean", {width}, norm.mean.data(), norm.mean.size());
  AddInitializer(graph, "norm_std", {width}, norm.stddev.data(), norm.stddev.size());
  AddNode(graph, "Sub", "standardize_sub", {kOnnxInputName, "norm_mean"}, "centered");
  std::string h = "standardized";
  AddNode(graph, "Div", "standardize_div", {"centered", "norm_std"}, h);

  const int layers = mlp.num_layers();
  for (int l = 0; l < layers; ++l) {
    const std::string layer = "layer" + std::to_string(l);
    const int64_t in = mlp.sizes()[l], out = mlp.sizes()[l + 1];
    AddInitializer(graph, layer + ".weight", {out, in}, mlp.params().data() + mlp.weight_offset(l),
                   static_cast<size_t>(out * in));
    AddInitializer(graph, layer + ".bias", {out}, mlp.params().data() + mlp.bias_offset(l), static_cast<size_t>(out));
    const bool last = l == layers - 1;
    const std::string z = last ? "logit" : layer + ".z";
    // Y = X W^T + b with W stored (out x in), row-major: the model file's layout as it is.
    onnx::AttributeProto* trans_b = AddNode(graph, "Gemm", layer + "_gemm", {h, layer + ".weight", layer + ".bias"}, z)
                                        ->add_attribute();
    trans_b->set_name("transB");
    trans_b->set_type(onnx::AttributeProto::INT);
    trans_b->set_i(1);
    if (last) {
      AddNode(graph, "Sigmoid", "output_sigmoid", {z}, kOnnxOutputName);
    } else {
      h = layer + ".relu";
      AddNode(graph, "Relu", layer + "_relu", {z}, h);
    }
  }

  AddMetadata(&model, kOnnxFeatureNamesKey, JoinNames(names));
  AddMetadata(&model, "feature_spec", FeatureSpecText(classifier.features(), fields));
  if (Has(names, "std") || Has(names, "std_dt")) AddMetadata(&model, "std_window_s", FieldValue(fields, "std_window_s"));
  AddMetadata(&model, "uwbsim_version", options.producer_version);
  AddMetadata(&model, "train_options", FieldValue(fields, "train_options"));
  core::Sha256 sha;
  sha.Update(classifier.Serialize());
  AddMetadata(&model, "source_model_sha256", sha.HexDigest());
  // Every header field of the source model file, under "uwbsim_model.<key>"; the payload's own fields
  // (weights, weights_layout) describe bytes that are not here. A repeated key (training_data, one per
  // training file) becomes one entry, its values one per line: ONNX metadata keys are unique.
  HeaderFieldList copied;
  for (const auto& field : fields) {
    if (field.first == "weights" || field.first == "weights_layout") continue;
    auto same = std::find_if(copied.begin(), copied.end(), [&](const auto& kv) { return kv.first == field.first; });
    if (same == copied.end()) {
      copied.push_back(field);
    } else {
      same->second += "\n" + field.second;
    }
  }
  for (const auto& [key, value] : copied) AddMetadata(&model, "uwbsim_model." + key, value);

  // ModelProto has no map field, so its bytes follow from its content; deterministic mode says so anyway.
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream stream(&bytes);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    UWB_CHECK(model.SerializeToCodedStream(&coded));
  }
  return bytes;
}

}  // namespace uwb::model
