#pragma once
// Each uwbsim subcommand registers itself on the top-level CLI11 app. Callbacks throw
// uwb::core::InputError for bad input; main() turns it into one line on stderr and exit code 2.
#include <CLI/CLI.hpp>

namespace uwb::apps {

void AddGenerateCommand(CLI::App& app);  // generate_command.cc
void AddFramesCommand(CLI::App& app);    // linktrack_command.cc
void AddLocalizeCommand(CLI::App& app);  // localize_commands.cc
void AddEvaluateCommand(CLI::App& app);  // localize_commands.cc
void AddRenderCommand(CLI::App& app);    // render_commands.cc
void AddPlotCommand(CLI::App& app);      // render_commands.cc
void AddFeaturesCommand(CLI::App& app);  // model_commands.cc
void AddTrainCommand(CLI::App& app);     // model_commands.cc
void AddClassifyCommand(CLI::App& app);  // model_commands.cc

}  // namespace uwb::apps
