// uwbsim: UWB NLOS simulation, classification and localization testbench.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "apps/commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text.h"

namespace uwb::apps {

namespace {
std::vector<std::string> command_line_values;  // argv[1..], which may be paths (SetCommandLine)
}  // namespace

void SetCommandLine(int argc, char** argv) {
  command_line_values.assign(argv + std::min(argc, 1), argv + argc);
}

std::string WithFlagNames(const std::string& message) {
  // Distinctive field names, replaced wherever they stand as a word.
  static const std::vector<std::pair<std::string, std::string>> kFields = {
      {"rate_hz", "--rate"},          {"duration_s", "--duration"},      {"tag_link", "--tag-link"},
      {"epoch_window_s", "--epoch-window"}, {"tag_z_m", "--tag-z"},      {"sweep_configs", "--sweep-configs"},
      {"weight_floor", "--weight-floor"},   {"robust_scale_m", "--robust-scale"},
      {"max_condition_number", "--max-cond"}, {"max_iterations", "--max-iterations"},
      {"test_fraction", "--test-fraction"}, {"epoch_scale", "--sweep-epoch-scale"},
      {"learning rate (lr)", "--lr"},       {"snapshot_s", "--snapshot"},
      {"max_invalid_fraction", "--max-invalid-fraction"}};
  // The struct a message names first goes: the flag says it.
  static const std::vector<std::string> kStructs = {"localize options: ", "generator options: ", "sweep options: ",
                                                    "train options: ",    "generate options: ",  "render options: ",
                                                    "plot options: ",     "solver options: ",  "dataset options: ",
                                                    "stress options: "};
  // Common words, replaced only where a message starts with them (the field a message is about).
  static const std::vector<std::pair<std::string, std::string>> kLeading = {
      {"set ", "--set "},         {"set", "--set"},         {"channel options", "--set"}, {"methods", "--methods"},
      {"features", "--features"}, {"hidden", "--hidden"},   {"out", "--out"},             {"data", "--data"},
      {"start", "--start"},       {"scene", "--scene"},   {"results", "--results"},
      {"epochs", "--epochs"},     {"batch", "--batch"},     {"lr", "--lr"},               {"val_fraction", "--val-fraction"},
      {"patience", "--patience"}, {"threads", "--threads"}, {"dims", "--dims"},           {"std_window_s", "--std-window"},
      {"max_rows", "--max-rows"}, {"size", "--size"},       {"fps", "--fps"},             {"speed", "--speed"},
      {"shard", "--shard"},       {"recipe", "--recipe"},   {"people", "--people"},
      {"anchor_position_error_m", "--anchor-error"},
      {"vary", "--vary"},         {"cells", "--cells"},         {"seeds", "--seeds"},     {"model", "--model"}};
  // A path's characters count as a word's, so that no part of a path ("data/x", "out/duration_s.csv") is
  // ever taken for a field.
  auto is_word = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '/' || c == '\\' ||
           c == '~';
  };
  // A message located in a file ("recipe.yaml:5: runs[0].duration_s: ...") names that file's keys, and
  // its lists of known keys are keys, not flags: it is left as it is.
  const size_t first_colon_space = message.find(": ");
  if (first_colon_space != std::string::npos) {
    const std::string where = message.substr(0, first_colon_space);
    const size_t colon = where.find_last_of(':');
    // "file:line" is one word ("vary people=0:1:0: ..." is a flag's value, not a place).
    if (colon != std::string::npos && colon + 1 < where.size() && where.find_first_of(" =") == std::string::npos &&
        where.find_first_not_of("0123456789", colon + 1) == std::string::npos) {
      return message;
    }
  }
  std::string s = message;
  for (const std::string& prefix : kStructs) {
    if (s.rfind(prefix, 0) == 0) s = s.substr(prefix.size());
  }
  // A message that starts with a path the command line gave ("data: no such file" for `--data data`) is
  // about that file: its leading word is the path, not a field.
  std::string leading_word = s.substr(0, s.find_first_of(": "));
  bool starts_with_path = false;
  for (const std::string& arg : command_line_values) starts_with_path = starts_with_path || arg == leading_word;
  for (const auto& [prefix, flag] : kLeading) {
    if (starts_with_path) break;
    // A field ends where the word ends ("vary people=...", "out: ..."); "data/x" and "out.csv" are longer words.
    if (s.rfind(prefix, 0) == 0 && (prefix.back() == ' ' || s.size() == prefix.size() || !is_word(s[prefix.size()]))) {
      s = flag + s.substr(prefix.size());
      break;
    }
  }
  for (const auto& [field, flag] : kFields) {
    size_t at = s.find(field);
    while (at != std::string::npos) {
      // A name in quotes is a file's own field (a sidecar's 'tag_z_m'), not an option: left as it is.
      const bool starts = at == 0 || (!is_word(s[at - 1]) && s[at - 1] != '\'');
      const bool ends = at + field.size() == s.size() ||
                        (!is_word(s[at + field.size()]) && s[at + field.size()] != '\'');
      const bool is_path = (at == 0 && starts_with_path) ||
                           std::find(command_line_values.begin(), command_line_values.end(), field) !=
                               command_line_values.end();
      if (starts && ends && !is_path) {
        s.replace(at, field.size(), flag);
        at = s.find(field, at + flag.size());
      } else {
        at = s.find(field, at + 1);
      }
    }
  }
  return s;
}

void PrintPartialWritten(const std::string& partial, const std::string& shard, int run, int kept, int planned,
                         double seconds) {
  std::printf(
      "wrote %s: shard %s, %d job(s) run, %d kept, of %d planned (%.1f s); merge the shards with "
      "`uwbsim merge`\n",
      EscapeNonPrintable(partial).c_str(), shard.c_str(), run, kept, planned, seconds);
}

namespace {

// On a terminal, progress redraws one status line in place ("\r", then erase to the end of the line); a
// note, warning or error first erases it, so lines never mix.
bool status_shown = false;

}  // namespace

void ClearStatusLine() {
  if (status_shown) std::fputs("\r\033[K", stderr);
  status_shown = false;
}

namespace {

std::vector<std::string> held_lines;  // notes and warnings of the running command, in order
const auto kProgramStart = std::chrono::steady_clock::now();

void ShowStatus(const std::string& text) {
  if (::isatty(STDERR_FILENO) != 1) return;
  std::fprintf(stderr, "\r\033[K%s", text.c_str());
  std::fflush(stderr);
  status_shown = true;
}

}  // namespace

double NoteHoldSeconds() {
  static const double seconds = [] {
    const char* env = std::getenv("UWBSIM_NOTE_HOLD_S");
    double v = 10.0;
    if (env != nullptr && (!core::ParseFiniteDouble(env, &v) || v < 0.0)) v = 10.0;
    return v;
  }();
  return seconds;
}

void PrintNote(const std::string& text) {
  const std::string line = EscapeNonPrintable(text);
  if (std::chrono::duration<double>(std::chrono::steady_clock::now() - kProgramStart).count() >= NoteHoldSeconds()) {
    FlushNotes();
    std::fprintf(stderr, "%s\n", line.c_str());
    return;
  }
  ShowStatus(line);
  held_lines.push_back(line);
}

void FlushNotes() {
  ClearStatusLine();
  for (const std::string& line : held_lines) std::fprintf(stderr, "%s\n", line.c_str());
  held_lines.clear();
}

std::string EscapeNonPrintable(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += text[i++];
      continue;
    }
    const size_t n = c >= 0x80 ? core::Utf8SequenceLength(text, i) : 0;
    if (n > 0) {
      out.append(text, i, n);
      i += n;
      continue;
    }
    char hex[8];
    std::snprintf(hex, sizeof hex, "\\x%02x", c);
    out += hex;
    ++i;
  }
  return out;
}

pipeline::Messages StderrMessages(bool quiet) {
  pipeline::Messages m;
  if (!quiet) {
    m.note = [](const std::string& text) { PrintNote(text); };
    m.progress = [](const std::string& text) { ShowStatus(EscapeNonPrintable(text)); };
  }
  m.warning = [](const std::string& text) { PrintNote(WithFlagNames(text)); };
  return m;
}

}  // namespace uwb::apps

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 3;

// Every failure ends in exactly one line on stderr (after the status line, if any, is erased).
int Fail(int code, const std::string& message) {
  uwb::apps::ClearStatusLine();
  std::fflush(stdout);
  std::fprintf(stderr, "uwbsim: %s\n", uwb::apps::EscapeNonPrintable(message).c_str());
  return code;
}

int InternalError(const std::string& what) {
  return Fail(kExitInternal, "internal error: " + what +
                                 "; please report this with the command line and uwbsim --version");
}

// The exit code and line for the exception being handled (bad input 2, out of memory and anything else 3).
int FailForCurrentException() {
  try {
    throw;
  } catch (const uwb::core::InputError& e) {
    return Fail(kExitBadInput, "error: " + uwb::apps::WithFlagNames(e.what()));
  } catch (const std::bad_alloc&) {
    return Fail(kExitInternal, "error: out of memory");
  } catch (const std::exception& e) {
    return InternalError(e.what());
  } catch (...) {
    return InternalError("an exception of unknown type");
  }
}

// An exception that escapes a worker thread (or a noexcept function) ends here instead of in
// "terminate called ...": the same one line and exit code as on the main thread.
[[noreturn]] void OnTerminate() {
  const int code = std::current_exception() ? FailForCurrentException() : InternalError("std::terminate called");
  std::fflush(stderr);
  std::_Exit(code);
}

// Edit distance, for "did you mean" (commands are short: the quadratic table is nothing).
size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// What is wrong with the command line before CLI11 sees it, or "": an unknown command (CLI11 would say "A
// subcommand is required", or show the top-level help for `nosuchcmd --help`), an empty value (CLI11 takes
// `--seed ''` as not given) or an unreadable UWBSIM_NOTE_HOLD_S.
std::string CheckCommandLine(const CLI::App& app, int argc, char** argv) {
  if (const char* hold = std::getenv("UWBSIM_NOTE_HOLD_S")) {
    double v = 0.0;
    if (!uwb::core::ParseFiniteDouble(hold, &v) || v < 0.0) {
      return std::string("UWBSIM_NOTE_HOLD_S: expected a number of seconds >= 0, got '") + hold + "'";
    }
  }
  if (argc > 1 && argv[1][0] != '-') {
    const std::string command = argv[1];
    std::string closest;
    size_t best = 3;  // suggest only a near miss: at most 2 edits, or a prefix ("gen")
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      const std::string& name = sub->get_name();
      known = known || name == command;
      const size_t d = name.rfind(command, 0) == 0 ? 1 : EditDistance(command, name);
      if (d < best) {
        best = d;
        closest = name;
      }
    }
    if (!known) {
      return "unknown command '" + command + "'" + (closest.empty() ? "" : " (did you mean '" + closest + "'?)") +
             "; see `uwbsim --help`";
    }
  }
  // CLI11 drops the empty items of a delimited list (`--features rx,` is rx): every list flag refuses them.
  if (argc > 1 && argv[1][0] != '-') {
    for (const CLI::Option* opt : app.get_subcommand(argv[1])->get_options()) {
      const char delimiter = opt->get_delimiter();
      if (delimiter == '\0') continue;
      std::vector<std::string> names;
      for (const std::string& n : opt->get_lnames()) names.push_back("--" + n);
      for (const std::string& n : opt->get_snames()) names.push_back("-" + n);
      for (int i = 2; i < argc; ++i) {
        const std::string arg = argv[i];
        for (const std::string& name : names) {
          std::string value;
          if (arg == name && i + 1 < argc) {
            value = argv[i + 1];
          } else if (arg.rfind(name + "=", 0) == 0) {
            value = arg.substr(name.size() + 1);
          } else {
            continue;
          }
          const std::vector<std::string> items = uwb::core::SplitList(value, delimiter);
          if (!value.empty() && std::find(items.begin(), items.end(), "") != items.end()) {
            return name + ": expected a list separated by '" + std::string(1, delimiter) +
                   "' without empty items, got '" + value + "'";
          }
        }
      }
    }
  }
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const size_t eq = arg.find('=');
    if (arg.rfind("--", 0) == 0 && eq != std::string::npos && eq + 1 == arg.size()) {
      return arg.substr(0, eq) + ": expected a value, got an empty one";
    }
    if (arg.empty()) {
      const std::string before = argv[i - 1];
      if (i > 1 && before.size() > 1 && before[0] == '-') return before + ": expected a value, got an empty one";
      return "argument " + std::to_string(i) + " is empty, expected a value";
    }
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  std::set_terminate(OnTerminate);
  uwb::apps::SetCommandLine(argc, argv);
  // Past `ulimit -f`, a write fails with EFBIG instead of killing the process, so the output's writer reports
  // it in one line (exit 2) and its temporary is removed. Children (ffmpeg) inherit the ignored signal.
  std::signal(SIGXFSZ, SIG_IGN);
  // The sweep's line names a folder: its control characters are escaped as in every other line. (Called from
  // any thread, under the sweep's lock: straight to stderr, not through the held notes.)
  uwb::core::SetStaleTemporaryReporter([](const std::string& line) {
    std::fprintf(stderr, "%s\n", uwb::apps::EscapeNonPrintable(line).c_str());
  });
  CLI::App app{
      "uwbsim: a UWB ranging testbench. Simulates LOS/NLOS-labelled ranges and RSSI in a Bullet world,\n"
      "trains the NLOS classifier (MLP) and localizes with weighted least squares.\n"
      "Run `uwbsim <command> --help` for each command."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("uwbsim ") + uwb::pipeline::Version());
  uwb::apps::AddGenerateCommand(app);
  uwb::apps::AddFramesCommand(app);
  uwb::apps::AddBagInfoCommand(app);
  uwb::apps::AddLocalizeCommand(app);
  uwb::apps::AddEvaluateCommand(app);
  uwb::apps::AddRenderCommand(app);
  uwb::apps::AddPlotCommand(app);
  uwb::apps::AddFeaturesCommand(app);
  uwb::apps::AddTrainCommand(app);
  uwb::apps::AddClassifyCommand(app);
  uwb::apps::AddExportCommand(app);
  uwb::apps::AddDatasetCommand(app);
  uwb::apps::AddExperimentCommand(app);
  uwb::apps::AddLayoutCheckCommand(app);
  uwb::apps::AddStressCommand(app);
  uwb::apps::AddCoverageCommand(app);
  uwb::apps::AddLayoutOptimizeCommand(app);
  if (const std::string why = CheckCommandLine(app, argc, argv); !why.empty()) return Fail(kExitBadInput, "error: " + why);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return Fail(kExitBadInput, std::string("error: ") + e.what() + " (see `uwbsim --help`)");
  } catch (const uwb::apps::CommandExit& e) {
    uwb::apps::FlushNotes();
    return e.code;
  } catch (...) {
    return FailForCurrentException();
  }
  uwb::apps::FlushNotes();
  return 0;
}
