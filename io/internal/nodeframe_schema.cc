#include "io/internal/nodeframe_schema.h"

#include <cstring>
#include <functional>
#include <map>
#include <sstream>

namespace uwb::io::internal {

namespace {

enum class Kind { kPrimitive, kString, kStruct };
enum class Array { kNone, kFixed, kSequence };

struct Field {
  std::string name;
  Kind kind = Kind::kPrimitive;
  int size = 0;          // primitive bytes (1, 2, 4, 8)
  bool is_float = false;
  bool is_signed = false;
  int type = -1;         // kStruct: index into Plan::types
  std::string type_name; // kStruct, until resolved
  Array array = Array::kNone;
  uint64_t count = 0;    // kFixed
};

struct Type {
  std::string name;  // "pkg/Type" ("" for the top type until named)
  std::vector<Field> fields;
};

bool Primitive(const std::string& t, Field* f) {
  static const std::map<std::string, std::pair<int, int>> kTypes = {
      // name -> (bytes, 0 unsigned / 1 signed / 2 float)
      {"bool", {1, 0}},    {"byte", {1, 0}},    {"char", {1, 0}},    {"uint8", {1, 0}},   {"int8", {1, 1}},
      {"uint16", {2, 0}},  {"int16", {2, 1}},   {"uint32", {4, 0}},  {"int32", {4, 1}},   {"uint64", {8, 0}},
      {"int64", {8, 1}},   {"float32", {4, 2}}, {"float64", {8, 2}}};
  const auto it = kTypes.find(t);
  if (it == kTypes.end()) return false;
  f->kind = Kind::kPrimitive;
  f->size = it->second.first;
  f->is_signed = it->second.second == 1;
  f->is_float = it->second.second == 2;
  return true;
}

// "pkg/msg/Type" -> "pkg/Type".
std::string Normalized(std::string name) {
  const size_t msg = name.find("/msg/");
  if (msg != std::string::npos) name.erase(msg, 4);
  return name;
}

std::string PackageOf(const std::string& name) {
  const size_t slash = name.find('/');
  return slash == std::string::npos ? "" : name.substr(0, slash);
}

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

// One field line ("float32[3] pos_3d", "LinktrackNode2[] nodes", "string<=8 name", "uint8 X=1"): false
// (and *constant) for a constant, false with *why for a line that is not a field.
bool ParseField(const std::string& line, Field* f, bool* constant, std::string* why) {
  std::istringstream in(line);
  std::string type, name;
  in >> type >> name;
  *constant = false;
  if (type.empty() || name.empty()) {
    *why = "expected 'TYPE name', got '" + line + "'";
    return false;
  }
  std::string rest;
  std::getline(in, rest);
  rest = Trim(rest);
  if (name.find('=') != std::string::npos || (!rest.empty() && rest[0] == '=')) {
    *constant = true;
    return false;
  }
  f->name = name;
  const size_t bracket = type.find('[');
  if (bracket != std::string::npos) {
    if (type.back() != ']') {
      *why = "bad array type '" + type + "'";
      return false;
    }
    const std::string inside = type.substr(bracket + 1, type.size() - bracket - 2);
    type = type.substr(0, bracket);
    if (inside.empty() || inside.rfind("<=", 0) == 0) {
      f->array = Array::kSequence;  // unbounded or bounded: a length on the wire either way
    } else {
      f->array = Array::kFixed;
      char* end = nullptr;
      f->count = std::strtoull(inside.c_str(), &end, 10);
      if (*end != '\0' || f->count > 1000000) {
        *why = "bad array size in '" + line + "'";
        return false;
      }
    }
  }
  const size_t bound = type.find("<=");
  if (bound != std::string::npos) type = type.substr(0, bound);  // bounded string
  if (type == "string") {
    f->kind = Kind::kString;
  } else if (type == "wstring") {
    *why = "wstring is not supported";
    return false;
  } else if (!Primitive(type, f)) {
    f->kind = Kind::kStruct;
    f->type_name = type == "time" || type == "duration" ? "builtin_interfaces/Time" : type;
  }
  return true;
}

}  // namespace

struct NodeFrameSchema::Plan {
  std::vector<Type> types;  // [0] the top type
  int nodes_field = -1;     // in types[0]
  int node_type = -1;
  int id = -1, dis = -1, fp = -1, rx = -1;  // field indices in types[node_type]
};

NodeFrameSchema::NodeFrameSchema() = default;
NodeFrameSchema::~NodeFrameSchema() = default;
NodeFrameSchema::NodeFrameSchema(NodeFrameSchema&&) noexcept = default;
NodeFrameSchema& NodeFrameSchema::operator=(NodeFrameSchema&&) noexcept = default;

bool NodeFrameSchema::Compile(const std::string& definition, std::string* why) {
  auto plan = std::make_unique<Plan>();
  plan->types.emplace_back();
  std::istringstream lines(definition);
  std::string line;
  bool expect_msg_line = false;
  while (std::getline(lines, line)) {
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    line = Trim(line);
    if (line.empty()) continue;
    if (line.size() >= 3 && line.find_first_not_of('=') == std::string::npos) {
      expect_msg_line = true;
      continue;
    }
    if (expect_msg_line) {
      if (line.rfind("MSG:", 0) != 0) {
        *why = "expected 'MSG: pkg/Type' after a '====' line, got '" + line + "'";
        return false;
      }
      plan->types.push_back({Normalized(Trim(line.substr(4))), {}});
      expect_msg_line = false;
      continue;
    }
    Field f;
    bool constant = false;
    if (!ParseField(line, &f, &constant, why)) {
      if (constant) continue;
      return false;
    }
    plan->types.back().fields.push_back(f);
  }
  // Resolve nested types: "pkg/Type" as given, a bare name in the referencing type's package or by its
  // short name, "Header" as std_msgs/Header (the ROS 1 shorthand).
  for (size_t t = 0; t < plan->types.size(); ++t) {
    const std::string package = PackageOf(plan->types[t].name);
    for (Field& f : plan->types[t].fields) {
      if (f.kind != Kind::kStruct) continue;
      std::string want = Normalized(f.type_name == "Header" ? "std_msgs/Header" : f.type_name);
      int found = -1;
      for (size_t u = 1; u < plan->types.size(); ++u) {
        const std::string& name = plan->types[u].name;
        const std::string shortname = name.substr(name.find('/') + 1);
        if (name == want || (want.find('/') == std::string::npos && shortname == want &&
                             (found < 0 || PackageOf(name) == package))) {
          found = static_cast<int>(u);
        }
      }
      if (found < 0) {
        *why = "field " + f.name + ": type " + f.type_name + " is not defined in the schema";
        return false;
      }
      f.type = found;
    }
  }
  // No type may contain itself (a hostile schema would recurse forever).
  std::vector<int> state(plan->types.size(), 0);  // 0 new, 1 on the path, 2 done
  std::function<bool(int)> acyclic = [&](int t) {
    if (state[t] == 1) return false;
    if (state[t] == 2) return true;
    state[t] = 1;
    for (const Field& f : plan->types[t].fields) {
      if (f.kind == Kind::kStruct && !acyclic(f.type)) return false;
    }
    state[t] = 2;
    return true;
  };
  if (!acyclic(0)) {
    *why = "a message type contains itself";
    return false;
  }
  // The nodes: the first array of a message type with id, dis and both powers.
  for (size_t i = 0; i < plan->types[0].fields.size() && plan->nodes_field < 0; ++i) {
    const Field& f = plan->types[0].fields[i];
    if (f.kind != Kind::kStruct || f.array == Array::kNone) continue;
    const Type& node = plan->types[f.type];
    int id = -1, dis = -1, fp = -1, rx = -1;
    for (size_t k = 0; k < node.fields.size(); ++k) {
      const Field& n = node.fields[k];
      const bool number = n.kind == Kind::kPrimitive && n.array == Array::kNone;
      if (!number) continue;
      if (n.name == "id" && !n.is_float) id = static_cast<int>(k);
      if (n.name == "dis" && n.is_float) dis = static_cast<int>(k);
      if ((n.name == "fp_rssi" || n.name == "fpRssi") && n.is_float) fp = static_cast<int>(k);
      if ((n.name == "rx_rssi" || n.name == "rxRssi") && n.is_float) rx = static_cast<int>(k);
    }
    if (id >= 0 && dis >= 0 && fp >= 0 && rx >= 0) {
      plan->nodes_field = static_cast<int>(i);
      plan->node_type = f.type;
      plan->id = id;
      plan->dis = dis;
      plan->fp = fp;
      plan->rx = rx;
    }
  }
  if (plan->nodes_field < 0) {
    *why = "no array of nodes with fields id, dis, fp_rssi and rx_rssi (float32 or float64)";
    return false;
  }
  plan_ = std::move(plan);
  return true;
}

namespace {

// Walks CDR bytes (XCDR1: each primitive aligned to its size, at most 8, from the end of the 4-byte
// encapsulation header).
class Cursor {
 public:
  Cursor(const uint8_t* data, size_t size, bool little) : data_(data), size_(size), little_(little) {}

  bool Align(size_t n) {
    const size_t rel = pos_ - 4;
    const size_t pad = (n - rel % n) % n;
    return Skip(pad);
  }
  bool Skip(size_t n) {
    if (n > size_ - pos_) return Fail("past the end");
    pos_ += n;
    return true;
  }
  bool Read(size_t n, uint64_t* bits) {
    if (!Align(n) || n > size_ - pos_) return Fail("past the end");
    uint64_t v = 0;
    for (size_t i = 0; i < n; ++i) {
      const uint64_t byte = data_[pos_ + i];
      v |= little_ ? byte << (8 * i) : byte << (8 * (n - 1 - i));
    }
    pos_ += n;
    *bits = v;
    return true;
  }
  bool Fail(const char* what) {
    if (error_.empty()) error_ = "byte " + std::to_string(pos_) + ": " + what + " (" + std::to_string(size_) + " bytes)";
    return false;
  }
  size_t remaining() const { return size_ - pos_; }
  const std::string& error() const { return error_; }

 private:
  const uint8_t* data_;
  size_t size_;
  bool little_;
  size_t pos_ = 4;
  std::string error_;
};

double AsFloat(const Field& f, uint64_t bits) {
  if (f.size == 4) {
    const auto b = static_cast<uint32_t>(bits);
    float v;
    std::memcpy(&v, &b, 4);
    return v;
  }
  double v;
  std::memcpy(&v, &bits, 8);
  return v;
}

}  // namespace

bool NodeFrameSchema::Decode(const uint8_t* data, size_t size, NodeFrameFields* out, std::string* why) const {
  out->nodes.clear();
  if (size < 4 || data[0] != 0 || (data[1] != 0 && data[1] != 1)) {
    if (why) *why = "byte 0: expected a CDR encapsulation header 00 01 (little-endian) or 00 00 (big-endian)";
    return false;
  }
  Cursor c(data, size, data[1] == 1);
  const Plan& p = *plan_;
  NodeFrameNode* node = nullptr;
  // Decodes one value of field f of type t; for the node type, keeps the fields uwbsim reads.
  std::function<bool(int, const Field&, int)> value;
  std::function<bool(int)> message = [&](int t) {
    const std::vector<Field>& fields = p.types[t].fields;
    for (size_t k = 0; k < fields.size(); ++k) {
      const Field& f = fields[k];
      const bool nodes = t == 0 && static_cast<int>(k) == p.nodes_field;
      uint64_t n = f.array == Array::kFixed ? f.count : 1;
      if (f.array == Array::kSequence) {
        uint64_t count = 0;
        if (!c.Read(4, &count)) return false;
        // Every element takes at least a byte, but a struct of no fields takes none: bound by the bytes.
        if (count > c.remaining() && !(f.kind == Kind::kStruct && p.types[f.type].fields.empty())) {
          return c.Fail("sequence length past the end");
        }
        n = count;
      }
      for (uint64_t e = 0; e < n; ++e) {
        if (nodes) {
          out->nodes.emplace_back();
          node = &out->nodes.back();
        }
        if (!value(t, f, static_cast<int>(k))) return false;
        if (nodes) node = nullptr;
      }
    }
    return true;
  };
  value = [&](int t, const Field& f, int k) {
    if (f.kind == Kind::kStruct) return message(f.type);
    if (f.kind == Kind::kString) {
      uint64_t length = 0;
      return c.Read(4, &length) && (length <= c.remaining() ? c.Skip(length) : c.Fail("string length past the end"));
    }
    uint64_t bits = 0;
    if (!c.Read(static_cast<size_t>(f.size), &bits)) return false;
    if (node != nullptr && t == p.node_type) {
      if (k == p.id) node->id = static_cast<uint8_t>(bits);
      if (k == p.dis) node->dis = static_cast<float>(AsFloat(f, bits));
      if (k == p.fp) node->fp_rssi = static_cast<float>(AsFloat(f, bits));
      if (k == p.rx) node->rx_rssi = static_cast<float>(AsFloat(f, bits));
    }
    return true;
  };
  if (!message(0)) {
    if (why) *why = c.error();
    return false;
  }
  return true;
}

}  // namespace uwb::io::internal
