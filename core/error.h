#pragma once
// Errors for uwbsim: InputError for bad user input, UWB_CHECK for internal invariants.
#include <stdexcept>
#include <string>

namespace uwb::core {

// Bad user input: a scene file, URDF, CSV, model file or CLI flag that is not what was expected.
// what() is one line: "<where>: <field>: expected <...>, got <...>" (the pieces that apply).
// The CLI prints it on stderr and exits with code 2.
// A NUL byte in the message (a file's bytes quoted in it) is stored as the text \x00, so that what(), a C
// string, carries the whole message.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(WithoutNul(what)) {}
  explicit InputError(const char* what) : std::runtime_error(what) {}

 private:
  static std::string WithoutNul(const std::string& text);
};

// Throws InputError("<where>: <message>"). `where` is usually "file:line" or "file: field".
[[noreturn]] void ThrowInputError(const std::string& where, const std::string& message);

// Aborts the process with file:line and the message. For invariants only, never for user input.
[[noreturn]] void CheckFailed(const char* file, int line, const char* condition, const std::string& message);

}  // namespace uwb::core

#define UWB_CHECK(cond)                                                     \
  do {                                                                      \
    if (!(cond)) ::uwb::core::CheckFailed(__FILE__, __LINE__, #cond, ""); \
  } while (false)

#define UWB_CHECK_MSG(cond, msg)                                             \
  do {                                                                       \
    if (!(cond)) ::uwb::core::CheckFailed(__FILE__, __LINE__, #cond, (msg)); \
  } while (false)
