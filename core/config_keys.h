#pragma once
// The one key rule for every config mapping (scenes, materials.yaml, anchor layout and mounts files,
// dataset recipes, experiment configs, the LinkTrack anchor sidecar): no key a reader does not know, and
// no key given twice (yaml-cpp keeps the first of two equal keys and drops the other silently). And the
// YAML subset those files are written in: one document, no anchors or aliases, no tags.
#include <cstddef>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"

namespace uwb::core {

// One key of a mapping and its 1-based line in the file (0 when unknown).
struct ConfigKey {
  std::string name;
  int line = 0;
};

// Throws InputError "<source>:<line>: unknown key '<name>' in <where>; expected one of: a, b, c" when
// key.name is not in `known`. `where` is the mapping's field path ("walls[2]"); empty: "the top level".
void RefuseUnknownKey(const std::string& source, const ConfigKey& key, const std::string& where,
                      const std::vector<std::string>& known);

// Throws InputError "<source>:<line>: duplicate key 'fast' (first at line 31)" for the second of two keys
// with the same name.
void RefuseDuplicateKeys(const std::string& source, const std::vector<ConfigKey>& keys);

// The rules applied to a parsed YAML document. A template over the node type so that yaml-cpp stays out of
// core: io/ and sim/ pass their YAML::Node.
template <class YamlNode>
ConfigKey KeyOf(const YamlNode& key) {
  return {key.IsScalar() ? key.Scalar() : std::string(), key.Mark().line >= 0 ? key.Mark().line + 1 : 0};
}

// RefuseUnknownKey for every key of `map` (nothing when it is not a mapping).
template <class YamlNode>
void RefuseUnknownKeysIn(const std::string& source, const YamlNode& map, const std::string& where,
                         const std::vector<std::string>& known) {
  if (!map.IsMap()) return;
  for (const auto& kv : map) RefuseUnknownKey(source, KeyOf(kv.first), where, known);
}

// RefuseDuplicateKeys for every mapping in `node`, at any depth.
template <class YamlNode>
void RefuseDuplicateKeysIn(const std::string& source, const YamlNode& node) {
  if (node.IsMap()) {
    std::vector<ConfigKey> keys;
    for (const auto& kv : node) keys.push_back(KeyOf(kv.first));
    RefuseDuplicateKeys(source, keys);
    for (const auto& kv : node) RefuseDuplicateKeysIn(source, kv.second);
  } else if (node.IsSequence()) {
    for (const auto& item : node) RefuseDuplicateKeysIn(source, item);
  }
}

// The YAML subset of every uwbsim config, checked on the parser's events before the text becomes a tree.
// Refused, each with "<source>:<line>: ...": a second document ("a second YAML document (after '---'),
// expected one document per file"; yaml-cpp's Load reads the first and drops the rest), an anchor or alias
// ("YAML anchor '&name' is not supported, expected every value written out": yaml-cpp shares an aliased
// node, so 9 levels of aliases in 1 kB make a tree of 10^9 nodes for any walk) and a tag ("YAML tag '!x' is
// not supported, expected a plain value"). A template so that yaml-cpp stays out of core: pass
// YAML::Parser, YAML::EventHandler, YAML::Mark and YAML::EmitterStyle::value. Syntax errors propagate as
// the parser's exception. Linear in the text.
template <class EventHandler, class Mark, class Style>
class ConfigYamlEvents : public EventHandler {
 public:
  explicit ConfigYamlEvents(std::string source) : source_(std::move(source)) {}

  void OnDocumentStart(const Mark& mark) override {
    if (++documents_ > 1) Fail(mark, "a second YAML document (after '---'), expected one document per file");
  }
  void OnDocumentEnd() override {}
  void OnNull(const Mark&, std::size_t) override {}
  void OnAlias(const Mark& mark, std::size_t) override {
    Fail(mark, "YAML alias (*name) is not supported, expected every value written out");
  }
  void OnScalar(const Mark& mark, const std::string& tag, std::size_t, const std::string&) override {
    CheckTag(mark, tag);
  }
  void OnSequenceStart(const Mark& mark, const std::string& tag, std::size_t, Style) override { CheckTag(mark, tag); }
  void OnSequenceEnd() override {}
  void OnMapStart(const Mark& mark, const std::string& tag, std::size_t, Style) override { CheckTag(mark, tag); }
  void OnMapEnd() override {}
  void OnAnchor(const Mark& mark, const std::string& name) override {
    Fail(mark, "YAML anchor '&" + name + "' is not supported, expected every value written out");
  }

 private:
  // "?" is an untagged plain node, "!" an untagged quoted scalar.
  void CheckTag(const Mark& mark, const std::string& tag) {
    if (!tag.empty() && tag != "?" && tag != "!") Fail(mark, "YAML tag '" + tag + "' is not supported, expected a plain value");
  }
  [[noreturn]] void Fail(const Mark& mark, const std::string& what) {
    ThrowInputError(mark.line >= 0 ? source_ + ":" + std::to_string(mark.line + 1) : source_, what);
  }

  std::string source_;
  int documents_ = 0;
};

// Runs ConfigYamlEvents over `text` (see there).
template <class Parser, class EventHandler, class Mark, class Style>
void RefuseOutsideConfigYaml(const std::string& source, const std::string& text) {
  std::istringstream in(text);
  Parser parser(in);
  ConfigYamlEvents<EventHandler, Mark, Style> events(source);
  while (parser.HandleNextDocument(events)) {
  }
}

}  // namespace uwb::core
