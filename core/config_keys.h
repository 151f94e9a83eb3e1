#pragma once
// The one key rule for every config mapping (scenes, materials.yaml, anchor layout and mounts files,
// dataset recipes, experiment configs, the LinkTrack anchor sidecar): no key a reader does not know, and
// no key given twice (yaml-cpp keeps the first of two equal keys and drops the other silently).
#include <string>
#include <vector>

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

}  // namespace uwb::core
