#!/usr/bin/python3
"""rosidl_check.py SCHEMAS.json MSG_DIR: the message definitions of a uwbsim bag read by ROS 2's own IDL
parser (Debian's python3-rosidl, rosidl_adapter.parser, the parser rosidl_generate_interfaces runs).

For every ros2msg schema dumped by dump_schemas.mjs:
  - the text splits, as rosbag2 writes it, into the type's own definition and one `MSG: pkg/Type` section
    per dependency, separated by a line of 80 '=';
  - every section parses, with its constants and fields;
  - every non-primitive field type is defined by a section of the same schema (ROS 2 tools have nothing
    else to decode it with), and no section is defined twice.
Then each .msg file of MSG_DIR (the uwbsim_msgs package) parses, and is field for field and constant for
constant the definition the bag embeds under uwbsim_msgs/msg/<Name>.
Exits 1 with one line on the first problem.
"""
import json
import os
import sys

from rosidl_adapter.parser import parse_message_string

SEPARATOR = "=" * 80


def fail(message):
    print(f"rosidl_check: {message}", file=sys.stderr)
    sys.exit(1)


def parse(full_name, text, where):
    """full_name: pkg/msg/Type or pkg/Type."""
    parts = full_name.split("/")
    if len(parts) not in (2, 3) or (len(parts) == 3 and parts[1] != "msg"):
        fail(f"{where}: type name {full_name!r} is not pkg/msg/Type")
    try:
        return parse_message_string(parts[0], parts[-1], text)
    except Exception as e:  # the parser raises several exception types, each with its reason
        fail(f"{where}: ROS 2's parser refuses {full_name}: {type(e).__name__}: {e}")


def sections(schema):
    chunks = schema["data"].split("\n" + SEPARATOR + "\n")
    out = [(schema["name"], chunks[0])]
    for chunk in chunks[1:]:
        head, _, body = chunk.partition("\n")
        if not head.startswith("MSG: "):
            fail(f"schema {schema['name']}: a dependency section starts with {head!r}, expected 'MSG: pkg/Type'")
        out.append((head[len("MSG: "):], body))
    return out


def key(full_name):
    parts = full_name.split("/")
    return f"{parts[0]}/{parts[-1]}"


def summary(spec):
    return ([(str(f.type), f.name) for f in spec.fields], [(str(c.type), c.name, c.value) for c in spec.constants])


def main():
    if len(sys.argv) != 3:
        fail("usage: rosidl_check.py SCHEMAS.json MSG_DIR")
    schemas = json.load(open(sys.argv[1]))
    embedded = {}
    checked = 0
    for schema in schemas:
        if schema["encoding"] != "ros2msg":
            fail(f"schema {schema['name']}: encoding {schema['encoding']!r}, expected 'ros2msg'")
        defined = {}
        for name, text in sections(schema):
            if key(name) in defined:
                fail(f"schema {schema['name']}: {name} is defined twice")
            defined[key(name)] = parse(name, text, f"schema {schema['name']}")
            checked += 1
        for name, spec in defined.items():
            for field in spec.fields:
                if field.type.is_primitive_type():
                    continue
                wanted = f"{field.type.pkg_name}/{field.type.type}"
                if wanted not in defined:
                    fail(f"schema {schema['name']}: {name}.{field.name} is a {wanted}, which the schema does not define")
        embedded.update(defined)
    msgs = sorted(f for f in os.listdir(sys.argv[2]) if f.endswith(".msg"))
    if not msgs:
        fail(f"{sys.argv[2]}: no .msg file")
    for f in msgs:
        name = f"uwbsim_msgs/{f[:-4]}"
        spec = parse(name, open(os.path.join(sys.argv[2], f)).read(), f)
        if name not in embedded:
            fail(f"{f}: the bag embeds no {name}")
        if summary(spec) != summary(embedded[name]):
            fail(f"{f}: fields/constants {summary(spec)} differ from the bag's {name} {summary(embedded[name])}")
    print(f"rosidl_check: {len(schemas)} schemas, {checked} definitions parsed by ROS 2's parser; "
          f"{len(msgs)} uwbsim_msgs files match the bag")


main()
