#!/usr/bin/env bash
# usage: check_layering.sh REPO: the include rules of the layers (apps/README.md):
#  - apps/ (the executable) includes no deal.II header and no fem/ header but the deal.II-free
#    fem/input_error.h, except the FEM plugin (apps/fem_plugin.cc, apps/fem/);
#  - apps/rsm and apps/validate include nothing of the executable's layers (case/, machines/,
#    commands/) and nothing of dem/;
#  - dem/ and fem/ include nothing of apps/ or coupling/; dem/ no deal.II.
# Prints every offending line; exit 1 if there is one.
set -u
repo=$1
fail=0
check() { # description, grep -E pattern, allowed (grep -E, "" for none), files...
  local what=$1 pattern=$2 allowed=$3; shift 3
  local hits
  hits=$(grep -nE "$pattern" "$@" 2>/dev/null | { [ -n "$allowed" ] && grep -vE "$allowed" || cat; })
  if [ -n "$hits" ]; then
    echo "FAIL: $what"
    echo "$hits"
    fail=1
  else
    echo "ok    $what"
  fi
}
cd "$repo"
exe_files=$(find apps -name '*.cc' -o -name '*.h' | grep -v '^apps/fem/' | grep -v '^apps/fem_plugin.cc$')
check "apps/ includes no deal.II (but the FEM plugin)" '#include *[<"]deal\.II/' "" $exe_files
check "apps/ includes of fem/ are fem/input_error.h only" '#include *"fem/' '"fem/input_error\.h"' $exe_files
lib_files=$(find apps/rsm apps/validate apps/util -name '*.cc' -o -name '*.h')
check "rsm/, validate/, util/ do not include the executable's layers or dem/" \
  '#include *"(case|machines|commands|dem)/' "" $lib_files
core_files=$(find dem fem -name '*.cc' -o -name '*.h')
check "dem/ and fem/ include nothing of apps/ or coupling/" \
  '#include *"(util|case|machines|commands|rsm|validate|coupling)/' "" $core_files
check "dem/ includes no deal.II" '#include *[<"]deal\.II/' "" $(find dem -name '*.cc' -o -name '*.h')
exit $fail
