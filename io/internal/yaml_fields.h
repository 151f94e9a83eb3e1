#pragma once
// Reading typed fields out of a YAML config (the dataset recipe, the experiment config) with one-line
// errors "<source>:<line>: <key>: expected ..., got ...". Internal to io/.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

namespace uwb::io::internal {

// 1-based line of a node, 0 when unknown.
int LineOf(const YAML::Node& node);

// "'text'", "an empty list", "a list of N", "a mapping" or "nothing", for messages.
std::string Describe(const YAML::Node& node);

// Where a config's messages point.
struct YamlContext {
  std::string source;  // the path as given
  // "<source>:<line>" (just the source for line 0).
  std::string Where(int line) const;
  // Throws core::InputError "<source>:<line>: <key>: <what>".
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key, const std::string& what) const;
};

// Parses YAML text; throws "<source>:<line>: invalid YAML: ..." on a syntax error, as
// core::RefuseOutsideConfigYaml does (a second document, an anchor, alias or tag), and
// "<source>:<line>: duplicate key 'k' (first at line N)" for a key given twice in any mapping.
YAML::Node LoadYaml(const YamlContext& c, const std::string& text);

// A non-empty scalar, else "expected <expected>".
std::string Scalar(const YamlContext& c, const YAML::Node& node, const std::string& key, const std::string& expected);
// A scalar equal to one of `names`, else "expected a, b or c, got ...".
std::string OneOf(const YamlContext& c, const YAML::Node& node, const std::string& key,
                  const std::vector<std::string>& names);
// The file format of generated runs, for a recipe's `format:` and an experiment's `runs_format:`: csv or mcap.
std::string RunFormat(const YamlContext& c, const YAML::Node& node, const std::string& key);
// A finite number.
double Number(const YamlContext& c, const YAML::Node& node, const std::string& key);
// An integer in [min, max].
long Integer(const YamlContext& c, const YAML::Node& node, const std::string& key, long min, long max);
// A non-negative integer seed.
uint64_t Seed(const YamlContext& c, const YAML::Node& node, const std::string& key);
// true or false.
bool Bool(const YamlContext& c, const YAML::Node& node, const std::string& key);
// A scalar that is a plain name (core::IsPlainName: it may name files), else "expected <expected>" or
// core::PlainNameProblem's message. For a mapping's key, pass the key's node (its line is the key's).
std::string PlainName(const YamlContext& c, const YAML::Node& node, const std::string& key, const std::string& expected);
// A plain name, or a non-empty list of them, each given once.
std::vector<std::string> Names(const YamlContext& c, const YAML::Node& node, const std::string& key);

}  // namespace uwb::io::internal
