#pragma once
// Each uwbsim subcommand registers itself on the top-level CLI11 app, with its flags bound to the
// options structs of pipeline/ and the libraries (each default has one home: the struct). Callbacks
// throw core::InputError for bad input; main() turns it into one line on stderr and exit code 2.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/estimate.h"
#include "core/text.h"
#include "sim/generator.h"
#include "pipeline/messages.h"

namespace uwb::pipeline {
enum class DataFormat;  // pipeline/generate.h
}  // namespace uwb::pipeline

namespace uwb::apps {

void AddGenerateCommand(CLI::App& app);  // generate_command.cc
void AddFramesCommand(CLI::App& app);    // linktrack_command.cc
void AddBagInfoCommand(CLI::App& app);   // bag_info_command.cc
void AddLocalizeCommand(CLI::App& app);  // localize_commands.cc
void AddEvaluateCommand(CLI::App& app);  // localize_commands.cc
void AddRenderCommand(CLI::App& app);    // render_commands.cc
void AddPlotCommand(CLI::App& app);      // render_commands.cc
void AddFeaturesCommand(CLI::App& app);  // model_commands.cc
void AddTrainCommand(CLI::App& app);     // model_commands.cc
void AddClassifyCommand(CLI::App& app);  // model_commands.cc
void AddExportCommand(CLI::App& app);    // export_command.cc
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
// which flag sets each. Returns `message` with those names replaced by their flags; a path is never
// rewritten (a word with '/' in it, or a value the command line gave: SetCommandLine).
std::string WithFlagNames(const std::string& message);
// Records argv for WithFlagNames (main() calls it first).
void SetCommandLine(int argc, char** argv);

// The flag checks of every command, one family: each takes the flag's text before CLI11 converts it, so
// that a bad value is refused by its flag with a readable range ("--rate: expected a number in (0, 10000],
// got '0'"), and each shows its range in --help. NaN and infinities are never a number here ("expected a
// finite number, got 'nan'"); integers and seeds are decimal only ("0x10" and "-1" are refused).
enum class Lower { kClosed, kOpen };  // whether the lower bound itself is allowed
CLI::Validator FiniteNumber();                                                       // any finite number
CLI::Validator NumberIn(double lo, double hi, Lower lower = Lower::kClosed);         // [lo, hi] or (lo, hi]
CLI::Validator IntegerIn(long lo, long hi);                                          // [lo, hi]
CLI::Validator Seed();                                                               // [0, 2^64 - 1]

// The same checks for flags read as text (an empty text leaves *value as it is): throw core::InputError
// "<flag>: <the message above>". Without a range, any finite number (any int): the options' IsValid holds it.
void SetNumberFlag(const std::string& text, const char* flag, double* value,
                   double lo = -std::numeric_limits<double>::max(), double hi = std::numeric_limits<double>::max(),
                   Lower lower = Lower::kClosed);
void SetIntegerFlag(const std::string& text, const char* flag, int* value,
                    long lo = std::numeric_limits<int>::min(), long hi = std::numeric_limits<int>::max());
void SetSeedFlag(const std::string& text, const char* flag, uint64_t* value);

// The largest duration (s) of one simulated run and the largest tick rate (Hz) of every command.
constexpr double kMaxDurationS = sim::kMaxDurationS;
constexpr double kMaxRateHz = sim::kMaxRateHz;

// The help of a --scene flag: "Built-in scene (office, lobby, corridor, apartment, bedroom, kitchen, workshop, boiler_room) or a
// scene YAML file", the names from sim::BuiltInSceneNames.
std::string SceneFlagHelp();

// --duration in [0, kMaxDurationS] and --rate in (0, kMaxRateHz], bound to a struct's fields (defaults shown).
void AddDurationAndRateFlags(CLI::App* cmd, double* duration_s, double* rate_hz, const std::string& duration_help,
                             const std::string& rate_help);

// An options struct's IsValid reason ("grid: expected ...") with its leading field replaced by the flag that
// sets it, from `fields` (field, flag) pairs.
inline std::string FieldAsFlag(std::string why, const std::vector<std::pair<std::string, std::string>>& fields) {
  for (const auto& [field, flag] : fields) {
    if (why.rfind(field + ":", 0) == 0) return flag + why.substr(field.size());
  }
  return why;
}

// The run file formats of dataset and experiment by their flag names: csv, mcap (dataset_command.cc).
const std::vector<std::pair<std::string, pipeline::DataFormat>>& RunFormatNames();

// The localization methods by their flag names: nwls, wls-paper, wls, robust, oracle (localize_commands.cc).
const std::vector<std::pair<std::string, core::Method>>& MethodNames();

// A CLI11 transform for an enum flag: maps each name to its value, and refuses anything else with
// "expected a, b or c, got 'x'" (CheckedTransformer's own message lists the enum's integers).
template <typename Enum>
CLI::Validator EnumNames(const std::vector<std::pair<std::string, Enum>>& names) {
  std::vector<std::string> choices;
  for (const auto& name : names) choices.push_back(name.first);
  const std::string list = core::JoinAlternatives(choices);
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

// Runs `work` (a resumable command writing into the folder `out`); when it throws core::InputError after
// writing into `out`, rethrows it with "; the <steps> completed so far are kept in '<out>' (--resume
// continues)" appended, so the one error line says what is left behind and why.
void RunResumable(const std::string& out, const char* steps, const std::function<void()>& work);

// The line a --shard K/N run prints on stdout: the partial written, the jobs run and kept of those planned,
// the seconds taken, and that `uwbsim merge` finishes it.
void PrintPartialWritten(const std::string& partial, const std::string& shard, int run, int kept, int planned,
                         double seconds);

// `text` with every byte that is not printable (control bytes, DEL, malformed UTF-8) written as \xNN, so that
// a message quoting a file's bytes stays one line of text.
std::string EscapeNonPrintable(const std::string& text);

// Erases the progress status line, when one is shown on a terminal.
void ClearStatusLine();

// A note or warning line for stderr. During the command's first NoteHoldSeconds() it is held (and meanwhile
// shown on the status line of a terminal): FlushNotes prints the held lines when the command has succeeded,
// and a command that fails within that time drops them, so its stderr holds exactly one line, the error (bad
// input is found in that time: every option and output path is checked before work starts). A longer run
// then prints the held notes and streams the rest live, so a log shows its progress; its error, if it fails
// later, is still the last line.
void PrintNote(const std::string& text);
// 10 s, or $UWBSIM_NOTE_HOLD_S (a number of seconds >= 0, main() refuses anything else; tests set 0 to see
// notes stream).
double NoteHoldSeconds();
void FlushNotes();

// Messages that print notes and warnings through PrintNote (notes dropped when `quiet`) and progress on a
// terminal's status line.
pipeline::Messages StderrMessages(bool quiet = false);

}  // namespace uwb::apps
