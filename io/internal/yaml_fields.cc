#include "io/internal/yaml_fields.h"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>

#include "core/config_keys.h"
#include "core/error.h"
#include "core/plain_name.h"
#include "core/text.h"

namespace uwb::io::internal {

int LineOf(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

std::string Describe(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return node.size() == 0 ? "an empty list" : "a list of " + std::to_string(node.size());
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

std::string YamlContext::Where(int line) const { return line > 0 ? source + ":" + std::to_string(line) : source; }

void YamlContext::Fail(const YAML::Node& node, const std::string& key, const std::string& what) const {
  core::ThrowInputError(Where(LineOf(node)), key + ": " + what);
}

YAML::Node LoadYaml(const YamlContext& c, const std::string& text) {
  YAML::Node root;
  try {
    core::RefuseOutsideConfigYaml<YAML::Parser, YAML::EventHandler, YAML::Mark, YAML::EmitterStyle::value>(c.source, text);
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    core::ThrowInputError(c.Where(e.mark.line >= 0 ? e.mark.line + 1 : 0), "invalid YAML: " + e.msg);
  }
  core::RefuseDuplicateKeysIn(c.source, root);
  return root;
}

std::string Scalar(const YamlContext& c, const YAML::Node& node, const std::string& key, const std::string& expected) {
  if (!node.IsScalar() || node.Scalar().empty()) c.Fail(node, key, "expected " + expected + ", got " + Describe(node));
  return node.Scalar();
}

std::string PlainName(const YamlContext& c, const YAML::Node& node, const std::string& key, const std::string& expected) {
  const std::string name = Scalar(c, node, key, expected);
  const std::string problem = core::PlainNameProblem(name);
  if (!problem.empty()) c.Fail(node, key, problem);
  return name;
}

std::string OneOf(const YamlContext& c, const YAML::Node& node, const std::string& key,
                  const std::vector<std::string>& names) {
  if (!node.IsScalar() || std::find(names.begin(), names.end(), node.Scalar()) == names.end()) {
    c.Fail(node, key, "expected " + core::JoinAlternatives(names) + ", got " + Describe(node));
  }
  return node.Scalar();
}

std::string RunFormat(const YamlContext& c, const YAML::Node& node, const std::string& key) {
  return OneOf(c, node, key, {"csv", "mcap"});
}

double Number(const YamlContext& c, const YAML::Node& node, const std::string& key) {
  double v = 0.0;
  if (!node.IsScalar() || !core::ParseFiniteDouble(node.Scalar(), &v)) {
    c.Fail(node, key, "expected a finite number, got " + Describe(node));
  }
  return v;
}

long Integer(const YamlContext& c, const YAML::Node& node, const std::string& key, long min, long max) {
  long v = 0;
  if (!node.IsScalar() || !core::ParseInteger(node.Scalar(), &v) || v < min || v > max) {
    c.Fail(node, key,
           "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " + Describe(node));
  }
  return v;
}

uint64_t Seed(const YamlContext& c, const YAML::Node& node, const std::string& key) {
  long v = 0;
  if (!node.IsScalar() || !core::ParseInteger(node.Scalar(), &v) || v < 0) {
    c.Fail(node, key, "expected a non-negative integer seed, got " + Describe(node));
  }
  return static_cast<uint64_t>(v);
}

bool Bool(const YamlContext& c, const YAML::Node& node, const std::string& key) {
  const std::string s = Scalar(c, node, key, "true or false");
  if (s != "true" && s != "false") c.Fail(node, key, "expected true or false, got '" + s + "'");
  return s == "true";
}

std::vector<std::string> Names(const YamlContext& c, const YAML::Node& node, const std::string& key) {
  std::vector<std::string> names;
  if (node.IsScalar()) {
    names.push_back(PlainName(c, node, key, "a name or a list of names"));
  } else if (node.IsSequence() && node.size() > 0) {
    for (size_t i = 0; i < node.size(); ++i) {
      const std::string field = key + "[" + std::to_string(i) + "]";
      names.push_back(PlainName(c, node[i], field, "a name"));
      const auto first = std::find(names.begin(), names.end() - 1, names.back());
      if (first != names.end() - 1) {
        c.Fail(node[i], field, "duplicate name '" + names.back() + "' (first at " + key + "[" +
                                   std::to_string(first - names.begin()) + "]), expected each name once");
      }
    }
  } else {
    c.Fail(node, key, "expected a name or a non-empty list of names, got " + Describe(node));
  }
  return names;
}

}  // namespace uwb::io::internal
