#pragma once
// Each uwbsim subcommand registers itself on the top-level CLI11 app, with its flags bound to the
// options structs of pipeline/ and the libraries (each default has one home: the struct). Callbacks
// throw core::InputError for bad input; main() turns it into one line on stderr and exit code 2.
#include <CLI/CLI.hpp>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/estimate.h"
#include "core/text.h"
#include "pipeline/messages.h"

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
void AddDatasetCommand(CLI::App& app);   // dataset_command.cc (dataset and merge)
void AddExperimentCommand(CLI::App& app);  // experiment_command.cc
void AddLayoutCheckCommand(CLI::App& app);  // layout_check_command.cc
void AddStressCommand(CLI::App& app);      // stress_command.cc
void AddCoverageCommand(CLI::App& app);    // coverage_command.cc
void AddLayoutOptimizeCommand(CLI::App& app);  // layout_optimize_command.cc

// Thrown by a callback whose command ran to completion with an outcome scripts test for (layout-check: a
// limit failed): main() returns `code` and prints nothing more.
struct CommandExit {
  int code = 1;
};

// Library messages name options by their field (tag_z_m, epoch_window_s, set <key>, ...); the CLI says
// which flag sets each. Returns `message` with those names replaced by their flags.
std::string WithFlagNames(const std::string& message);

// Flags read as text and parsed here, so that a bad value is named by its flag: sets *value from `text`
// when it is not empty; throws core::InputError "<flag>: expected a number (an integer, a non-negative
// integer), got '<text>'".
inline void SetNumberFlag(const std::string& text, const char* flag, double* value) {
  if (text.empty()) return;
  if (!core::ParseFiniteDouble(text, value)) core::ThrowInputError(flag, "expected a number, got '" + text + "'");
}
template <typename Int>
void SetIntegerFlag(const std::string& text, const char* flag, Int* value) {
  if (text.empty()) return;
  long v = 0;
  if (!core::ParseInteger(text, &v)) core::ThrowInputError(flag, "expected an integer, got '" + text + "'");
  if (std::is_unsigned_v<Int> && v < 0) core::ThrowInputError(flag, "expected a non-negative integer, got '" + text + "'");
  *value = static_cast<Int>(v);
}

// An options struct's IsValid reason ("grid: expected ...") with its leading field replaced by the flag that
// sets it, from `fields` (field, flag) pairs.
inline std::string FieldAsFlag(std::string why, const std::vector<std::pair<std::string, std::string>>& fields) {
  for (const auto& [field, flag] : fields) {
    if (why.rfind(field + ":", 0) == 0) return flag + why.substr(field.size());
  }
  return why;
}

// The localization methods by their flag names: nwls, wls-paper, wls, robust, oracle (localize_commands.cc).
const std::vector<std::pair<std::string, core::Method>>& MethodNames();

// A CLI11 transform for an enum flag: maps each name to its value, and refuses anything else with
// "expected a, b or c, got 'x'" (CheckedTransformer's own message lists the enum's integers).
template <typename Enum>
CLI::Validator EnumNames(const std::vector<std::pair<std::string, Enum>>& names) {
  std::string list;
  for (size_t i = 0; i < names.size(); ++i) {
    list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i].first;
  }
  return CLI::Validator(
      [names, list](std::string& value) -> std::string {
        for (const auto& [name, e] : names) {
          if (value == name) {
            value = std::to_string(static_cast<int>(e));
            return "";
          }
        }
        return "expected " + list + ", got '" + value + "'";
      },
      list);
}

// The name of `value` in `names` (for --help defaults shown from the options struct).
template <typename Enum>
std::string NameOf(const std::vector<std::pair<std::string, Enum>>& names, Enum value) {
  for (const auto& [name, e] : names) {
    if (e == value) return name;
  }
  return "";
}

// The line a --shard K/N run prints on stdout: the partial written, the jobs run and kept of those planned,
// the seconds taken, and that `uwbsim merge` finishes it.
void PrintPartialWritten(const std::string& partial, const std::string& shard, int run, int kept, int planned,
                         double seconds);

// Messages that print notes and warnings to stderr (notes dropped when `quiet`).
pipeline::Messages StderrMessages(bool quiet = false);

}  // namespace uwb::apps
