#pragma once
// The classifier as a standard ONNX graph, for runtimes other than uwbsim (ONNX Runtime on a robot, in a
// ROS 2 node, ...). Graph layout and metadata keys in model/README.md ("ONNX export"). No ONNX or protobuf
// type appears here: libonnx_proto and libprotobuf stay PRIVATE to uwb_model.
#include <string>

#include "model/classifier.h"

namespace uwb::model {

// The graph's input: float32 [N, F], the raw (unstandardized) features in feature_names() order, the
// units of model/features.h. The order is also in the metadata key kOnnxFeatureNamesKey.
inline constexpr const char* kOnnxInputName = "features";
// The graph's output: float32 [N, 1], P(LOS) in [0, 1].
inline constexpr const char* kOnnxOutputName = "p_los";
// metadata_props key of the comma-separated feature names, in input column order ("rx,fp_rel,rssd,std_dt").
inline constexpr const char* kOnnxFeatureNamesKey = "feature_names";
// The ONNX versions the graph is written for (pinned, so the bytes do not change with libonnx): default
// domain opset 13, IR version 7 (ONNX 1.8). Every op used (Sub, Div, Gemm, Relu, Sigmoid) exists there.
inline constexpr int kOnnxOpsetVersion = 13;
inline constexpr int kOnnxIrVersion = 7;

struct OnnxExportOptions {
  // The uwbsim version ("0.1.0"), written as the model's producer_version and metadata uwbsim_version.
  std::string producer_version;
};

// The serialized onnx.ModelProto of `classifier`: Sub norm_mean, Div norm_std, then per layer a Gemm
// (transB = 1, W as stored: out x in) with Relu between layers and Sigmoid after the last; metadata_props
// with the feature names and order, the feature spec and the source model's provenance (every header field
// of its model file). Deterministic: the same classifier and options give the same bytes.
// Precondition: the classifier is valid (as Classifier::Load or training returns it).
std::string ExportOnnx(const Classifier& classifier, const OnnxExportOptions& options);

}  // namespace uwb::model
