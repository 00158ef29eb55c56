#!/usr/bin/env python3
"""usage: json_check.py SUMMARY.json 'EXPR'|@FILE ...  -- each EXPR is a Python expression over the
summary's keys (e.g. "particles + particles_removed == 800"); all must hold. @FILE reads one
expression per line (lines starting with # are comments)."""
import json
import sys

summary = json.load(open(sys.argv[1]))
ok = True
exprs = []
for a in sys.argv[2:]:
    if a.startswith("@"):
        exprs += [l.strip() for l in open(a[1:]) if l.strip() and not l.lstrip().startswith("#")]
    else:
        exprs.append(a)
for expr in exprs:
    value = eval(expr, {}, dict(summary))
    print(("ok  " if value else "FAIL") + "  " + expr)
    ok = ok and bool(value)
sys.exit(0 if ok else 1)
