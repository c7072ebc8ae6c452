# Sourced by the HDM05 retargeting scripts (retarget_goals.sh, retarget_survey.sh) with NAME set:
# finds ../shared's HDM05 data (SHARED=path) and a built stickbot (STICKBOT=path, else
# build-infer/ then build/), and makes a scratch directory removed on exit. Without the data it
# says so and exits 0 (the scripts are optional checks, not a build step).
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
shared="${SHARED:-$root/../shared}"
hdm="$shared/data/hdm05"
if [[ ! -d "$hdm/amc" || ! -d "$hdm/asf" ]]; then
  echo "$NAME: skipped: no HDM05 data in $hdm (set SHARED=/path/to/shared)"
  exit 0
fi
bin="${STICKBOT:-}"
if [[ -z "$bin" ]]; then
  for b in "$root/build-infer/stickbot" "$root/build/stickbot"; do
    [[ -x "$b" ]] && { bin="$b"; break; }
  done
fi
[[ -x "$bin" ]] || { echo "$NAME: no stickbot binary (build it, or set STICKBOT=path)" >&2; exit 1; }
command -v jq >/dev/null || { echo "$NAME: needs jq" >&2; exit 1; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
