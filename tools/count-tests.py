#!/usr/bin/env python3
"""Count passed/failed subtests from meson test logs (testlog.json).

A TAP test contributes its 'ok' / 'not ok' lines; a test binary that aborts
before reporting all planned subtests counts the missing ones as failed; a
test that failed without any TAP output counts as one failure.
Usage: count-tests.py LOG.json [LOG.json ...]  -> prints 'N passed, N failed'.
"""
import json
import re
import sys

def count(path):
    passed = failed = skipped = 0
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            t = json.loads(line)
            out = t.get('stdout') or ''
            ok = bad = skip = 0
            plan = None
            for l in out.splitlines():
                m = re.match(r'^1\.\.(\d+)', l)
                if m:
                    plan = int(m.group(1))
                    continue
                if re.match(r'^not ok\b', l):
                    if '# TODO' in l:
                        continue
                    bad += 1
                elif re.match(r'^ok\b', l):
                    if re.search(r'#\s*SKIP', l, re.I):
                        skip += 1
                    else:
                        ok += 1
            result = t.get('result', '')
            good = result in ('OK', 'EXPECTEDFAIL', 'SKIP')
            reported = ok + bad + skip
            if plan is not None and reported < plan:
                bad += plan - reported
            if not good and bad == 0:
                bad = 1
            if reported == 0 and plan is None and good and result != 'SKIP':
                ok = 1
            passed += ok
            failed += bad
            skipped += skip
    return passed, failed, skipped

def main():
    p = f = s = 0
    for path in sys.argv[1:]:
        try:
            a, b, c = count(path)
        except FileNotFoundError:
            print(f'count-tests: {path}: no test log', file=sys.stderr)
            a, b, c = 0, 1, 0
        p += a; f += b; s += c
    print(f'{p} passed, {f} failed' + (f', {s} skipped' if s else ''))
    return 0 if f == 0 else 1

if __name__ == '__main__':
    sys.exit(main())
