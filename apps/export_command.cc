// `uwbsim export`: a trained model in a standard format for other runtimes. Flags into
// pipeline::ExportOptions, then pipeline::Export (pipeline/models.h).
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "apps/commands.h"
#include "model/onnx_export.h"
#include "pipeline/models.h"
#include "pipeline/preflight.h"

namespace uwb::apps {

void AddExportCommand(CLI::App& app) {
  auto options = std::make_shared<pipeline::ExportOptions>();
  CLI::App* cmd = app.add_subcommand("export", "Write a trained model as an ONNX graph for other runtimes");
  cmd->footer(
      "Write the classifier of a model file from `uwbsim train` as a standard ONNX graph (opset " +
      std::to_string(model::kOnnxOpsetVersion) + ", IR version " + std::to_string(model::kOnnxIrVersion) +
      "), to run\n"
      "it without uwbsim: ONNX Runtime (C++, Python, Node.js) on a robot, in a ROS 2 node.\n"
      "The graph: input '" + model::kOnnxInputName + "' float32 [N, F], the raw features in the model's order;\n"
      "Sub norm_mean, Div norm_std, one Gemm per layer with Relu between, Sigmoid; output '" +
      model::kOnnxOutputName + "' float32 [N, 1] = P(LOS).\n"
      "Its metadata_props hold " + model::kOnnxFeatureNamesKey +
      " (the input's column order, e.g. rx,fp_rel,rssd,std_dt), feature_spec (the\n"
      "names plus the std_window_s and LOS laws of fp_rel/rx_rel they need), std_window_s, uwbsim_version,\n"
      "train_options, source_model_sha256 and every header field of the model file as uwbsim_model.<key>.\n"
      "`uwbsim classify --with-features` writes the rows a runtime must be fed. Same model, same bytes.\n"
      "Written atomically; a model file that is truncated or fails its checksum is refused (exit 2) and nothing\n"
      "is written. model/README.md (\"ONNX export\") has the layout.\n"
      "Example: uwbsim export --model office.uwbmodel --format onnx --out office.onnx");
  cmd->add_option("--model", options->model, "model file from `uwbsim train`")->required();
  static const std::vector<std::pair<std::string, pipeline::ExportFormat>> kFormats = {
      {"onnx", pipeline::ExportFormat::kOnnx}};
  cmd->add_option("--format", options->format, "output format: onnx (the only one)")
      ->transform(EnumNames(kFormats))
      ->default_str(NameOf(kFormats, options->format));
  cmd->add_option("--out", options->out, "file to write (atomically), e.g. model.onnx")->required();
  cmd->callback([options] {
    pipeline::CheckOutputFile(options->out, "--out");
    pipeline::CheckOutputsDistinct({{options->model, "--model"}}, {{options->out, "--out"}});
    const pipeline::ExportReport r = pipeline::Export(*options);
    std::printf("wrote %s (%s, %ld bytes)\n", EscapeNonPrintable(options->out).c_str(),
                EscapeNonPrintable(r.model_description).c_str(), r.bytes);
  });
}

}  // namespace uwb::apps
