#!/usr/bin/env bash
# Fails when a library includes a folder it must not depend on:
#   nn -> nothing of ours; data -> nothing of ours; train -> nn, data; infer -> nn, data, train.
set -u
root="$1"
status=0
check() {  # folder, forbidden include prefixes...
  local folder="$1"; shift
  for bad in "$@"; do
    hits=$(grep -rnE "#include \"$bad/" "$root/$folder" --include='*.h' --include='*.cpp' 2>/dev/null)
    if [ -n "$hits" ]; then
      echo "$folder must not include $bad/:"; echo "$hits"; status=1
    fi
  done
}
check nn data train infer cli
check data nn train infer cli
check train infer cli
check infer cli
[ $status -eq 0 ] && echo "dependency direction ok"
exit $status
