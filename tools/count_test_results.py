#!/usr/bin/python3
"""Counts the test cases in catkin's JUnit XML results (gtest, rostest, roslaunch checks) plus extra
checks passed on the command line, prints each failure and a last line 'N passed, N failed'.
Exits 1 on any failure or when no test ran at all."""
import argparse
import glob
import os
import sys
import xml.etree.ElementTree as ET


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument('results_dir')
    parser.add_argument('--check', action='append', default=[], metavar='NAME=RC',
                        help='an extra check run by the Makefile, with its exit code')
    args = parser.parse_args()

    passed, failed = 0, []
    files = sorted(glob.glob(os.path.join(args.results_dir, '**', '*.xml'), recursive=True))
    for path in files:
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError as e:
            failed.append('%s: unreadable result file (%s)' % (path, e))
            continue
        for case in root.iter('testcase'):
            name = '%s.%s' % (case.get('classname', ''), case.get('name', ''))
            bad = case.find('failure') if case.find('failure') is not None else case.find('error')
            if bad is not None:
                text = (bad.get('message') or bad.text or '').strip().splitlines()
                failed.append('%s (%s): %s' % (name, os.path.basename(path), text[0] if text else 'failed'))
            elif case.find('skipped') is None:
                passed += 1
    for check in args.check:
        name, _, rc = check.partition('=')
        if rc == '0':
            passed += 1
        else:
            failed.append('%s: exit code %s' % (name, rc))

    for f in failed:
        print('FAILED: ' + f)
    print('%d passed, %d failed' % (passed, len(failed)))
    return 1 if failed or passed == 0 else 0


if __name__ == '__main__':
    sys.exit(main())
