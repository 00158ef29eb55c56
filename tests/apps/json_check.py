#!/usr/bin/env python3
"""usage: json_check.py SUMMARY.json 'EXPR' ...  -- each EXPR is a Python expression over the
summary's keys (e.g. "particles + particles_removed == 800"); all must hold."""
import json
import sys

summary = json.load(open(sys.argv[1]))
ok = True
for expr in sys.argv[2:]:
    value = eval(expr, {}, dict(summary))
    print(("ok  " if value else "FAIL") + "  " + expr)
    ok = ok and bool(value)
sys.exit(0 if ok else 1)
