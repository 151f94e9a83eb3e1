#!/usr/bin/env python3
"""Checks a JUnit XML file against the rules of the schema Jenkins (junit plugin) and GitLab (unit test
reports) read: well-formed XML; a <testsuites> root (or a lone <testsuite>); each <testsuite> with name,
tests, failures, errors and time, whose counts match its <testcase> children; each <testcase> with
classname, name and time, holding at most one <failure>, <error> or <skipped>; a <failure> or <error> with
message and type attributes. Optionally the expected numbers of tests and failures.

usage: check_junit.py FILE [--tests N] [--failures N]   (exit 0 when valid; else 1 with the reason)
"""
import argparse
import sys
import xml.etree.ElementTree as ET


def fail(reason):
    print("check_junit: " + reason)
    sys.exit(1)


def as_int(element, attribute):
    value = element.get(attribute)
    if value is None:
        fail("<%s> lacks the '%s' attribute" % (element.tag, attribute))
    try:
        number = int(value)
    except ValueError:
        fail("<%s %s=%r>: expected an integer" % (element.tag, attribute, value))
    if number < 0:
        fail("<%s %s=%r>: expected a count >= 0" % (element.tag, attribute, value))
    return number


def as_time(element):
    value = element.get("time")
    if value is None:
        fail("<%s> lacks the 'time' attribute" % element.tag)
    try:
        seconds = float(value)
    except ValueError:
        fail("<%s time=%r>: expected seconds as a decimal number" % (element.tag, value))
    if seconds < 0:
        fail("<%s time=%r>: expected seconds >= 0" % (element.tag, value))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("file")
    parser.add_argument("--tests", type=int)
    parser.add_argument("--failures", type=int)
    args = parser.parse_args()
    try:
        root = ET.parse(args.file).getroot()
    except ET.ParseError as e:
        fail("not well-formed XML: %s" % e)
    suites = [root] if root.tag == "testsuite" else list(root)
    if root.tag not in ("testsuites", "testsuite"):
        fail("root element <%s>, expected <testsuites>" % root.tag)
    if not suites:
        fail("<testsuites> holds no <testsuite>")
    total_tests = total_failures = 0
    for suite in suites:
        if suite.tag != "testsuite":
            fail("<testsuites> holds <%s>, expected only <testsuite>" % suite.tag)
        if not suite.get("name"):
            fail("<testsuite> lacks a non-empty 'name'")
        tests, failures, errors = as_int(suite, "tests"), as_int(suite, "failures"), as_int(suite, "errors")
        as_time(suite)
        cases = [c for c in suite if c.tag == "testcase"]
        for child in suite:
            if child.tag not in ("testcase", "properties", "system-out", "system-err"):
                fail("<testsuite> holds <%s>" % child.tag)
        n_failed = n_errors = 0
        for case in cases:
            for attribute in ("classname", "name"):
                if not case.get(attribute):
                    fail("<testcase> lacks a non-empty '%s'" % attribute)
            as_time(case)
            outcomes = [c for c in case if c.tag in ("failure", "error", "skipped")]
            for child in case:
                if child.tag not in ("failure", "error", "skipped", "system-out", "system-err"):
                    fail("<testcase name=%r> holds <%s>" % (case.get("name"), child.tag))
            if len(outcomes) > 1:
                fail("<testcase name=%r> has %d outcomes, expected at most one" % (case.get("name"), len(outcomes)))
            for outcome in outcomes:
                if outcome.tag in ("failure", "error"):
                    for attribute in ("message", "type"):
                        if outcome.get(attribute) is None:
                            fail("<%s> of %r lacks '%s'" % (outcome.tag, case.get("name"), attribute))
                n_failed += outcome.tag == "failure"
                n_errors += outcome.tag == "error"
        if tests != len(cases):
            fail("<testsuite tests=%d> holds %d <testcase>" % (tests, len(cases)))
        if failures != n_failed:
            fail("<testsuite failures=%d> holds %d <failure>" % (failures, n_failed))
        if errors != n_errors:
            fail("<testsuite errors=%d> holds %d <error>" % (errors, n_errors))
        total_tests += tests
        total_failures += failures
    if root.tag == "testsuites":
        for attribute, total in (("tests", total_tests), ("failures", total_failures)):
            if root.get(attribute) is not None and as_int(root, attribute) != total:
                fail("<testsuites %s=%s>, the suites hold %d" % (attribute, root.get(attribute), total))
    if args.tests is not None and total_tests != args.tests:
        fail("%d testcases, expected %d" % (total_tests, args.tests))
    if args.failures is not None and total_failures != args.failures:
        fail("%d failures, expected %d" % (total_failures, args.failures))
    print("check_junit: %s valid: %d testcase(s), %d failure(s)" % (args.file, total_tests, total_failures))


if __name__ == "__main__":
    main()
