#!/usr/bin/env bash
# Issue #6 goals over every HDM05 clip of their kinds, per-frame to the Unitree G1 at 30 fps
# (ROBOT=name for another robot with a map):
#   * arm clips (all grabHighR, throwBasketball, rotateArmsBothBackward): all-keypoint and hand
#     error, pooled mean over the clips, and how many clips miss 5 cm / 3 cm;
#   * squat and kick clips (all squat1Reps, kickLFront1Reps): CoM inside the support polygon,
#     pooled over their support frames, and how many clips are below 99%;
#   * every clip: the pelvis's largest frame-to-frame speed (base_speed_m_s_max), violations, and
#     the --auto-map error over the hand-written map's (AUTO=0 skips it).
# Extra arguments go to every `stickbot retarget` (e.g. --base-speed 3 --base-turn-rate 6).
# Needs a built stickbot (STICKBOT=path, else build-infer/ or build/) and ../shared (SHARED=path); skips with a
# message (exit 0) when the data is absent. One clip at a time, ~1 min per pass on 2 cores.
set -euo pipefail
NAME=retarget_survey
# shellcheck source=scripts/hdm05_retarget_env.sh
source "$(dirname "$0")/hdm05_retarget_env.sh"

# run AMC ACTOR EXTRA...: one per-frame retarget of the clip, its metrics JSON on stdout
run() {
  local amc="$1" actor="$2"
  shift 2
  "$bin" retarget --input "$amc" --asf "$hdm/asf/HDM_$actor.asf" --robot "${ROBOT:-g1}" --fps 30 --out "$tmp/t.csv" --format csv --json "$@" 2>/dev/null
}

rows="$tmp/rows.tsv"
: >"$rows"
for f in "$hdm"/amc/*.amc; do
  clip="$(basename "$f" .amc)"
  case "$clip" in
    *grabHighR*|*throwBasketball*|*rotateArms*) kind=arm ;;
    *squat1Reps*|*kickLFront1Reps*) kind=squat_kick ;;
    *) continue ;;
  esac
  actor="$(echo "$clip" | cut -d_ -f2)"
  hand="$(run "$f" "$actor" "$@")"
  auto_err=nan
  if [[ "${AUTO:-1}" != 0 ]]; then auto_err="$(run "$f" "$actor" --auto-map "$@" | jq .keypoint_err_m_mean)"; fi
  jq -r --arg kind "$kind" --arg clip "$clip" --arg auto "$auto_err" \
    '[$kind, $clip, .keypoint_err_m_mean, .hand_err_m_mean, .com_inside_support_share, .support_frames,
      .limit_violations + .velocity_violations, .base_speed_m_s_max, $auto] | @tsv' <<<"$hand" >>"$rows"
done

median_speed="$(cut -f8 "$rows" | sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }')"
awk -F'\t' -v median_speed="$median_speed" '
  $1 == "arm" { na++; e += $3; h += $4; if ($3 > 0.05) e5++; if ($4 > 0.03) h3++;
                if ($3 > worst) { worst = $3; wc = $2 } }
  $1 == "squat_kick" { nk++; inside += $5 * $6; frames += $6; if ($5 < 0.99) k99++;
                       if (nk == 1 || $5 < low) { low = $5; lc = $2 } }
  { n++; viol += $7; if ($8 > smax) { smax = $8; sc = $2 }
    if ($9 != "nan") { na2++; r = $9 / $3; ratio += r; if (r > 1.5) r15++; if (r > rmax) { rmax = r; rc = $2 } } }
  END {
    printf "arm clips: %d, keypoint error %.2f cm mean, hand %.2f cm; clips above 5 cm: %d, hand above 3 cm: %d (worst %s %.2f cm)\n",
           na, 100 * e / na, 100 * h / na, e5, h3, wc, 100 * worst
    printf "squat/kick clips: %d, CoM inside the support in %.2f%% of %d support frames; clips below 99%%: %d (lowest %s %.1f%%)\n",
           nk, 100 * inside / frames, frames, k99, lc, 100 * low
    printf "all %d clips: %d limit/velocity violations; largest pelvis speed per clip: median %.2f m/s, worst %.2f (%s)\n",
           n, viol, median_speed, smax, sc
    if (na2) printf "--auto-map / hand-written map error: %.3f mean over %d clips, %d above 1.5x (worst %s %.2fx)\n",
                    ratio / na2, na2, r15, rc, rmax
  }' "$rows"
