#!/usr/bin/env bash
# Issue #6 retargeting goals on real HDM05 clips to the Unitree G1, one row per clip:
#   * --offline lowers the mean joint jerk >= 2x against per-frame solving at <= +10% keypoint
#     (tracking) error: columns jerk_pf, jerk_off, jerk_x (= jerk_pf / jerk_off), err_x
#     (= err_off / err_pf);
#   * --auto-map tracks within 1.5x of the hand-written map: err_auto, auto_x (= err_auto / err_pf).
# Errors are metrics.json's keypoint_err_m_mean (cm here), jerk its jerk_mean (rad/s^3).
# Needs a built stickbot (STICKBOT=path, else build-infer/ then build/) and ../shared (SHARED=path);
# skips with a message (exit 0) when the data is absent. Clips run one after another (the machine
# is shared); CLIPS="HDM_bd_squat1Reps_001_120 ..." picks others.
set -euo pipefail
NAME=retarget_goals
# shellcheck source=scripts/hdm05_retarget_env.sh
source "$(dirname "$0")/hdm05_retarget_env.sh"

# Arm clips (the issue's set: first clip of each actor) and some whole-body squats / kicks.
default_clips="
HDM_bd_grabHighR_001_120 HDM_bk_grabHighR_005_120 HDM_dg_grabHighR_011_120 HDM_mm_grabHighR_017_120
HDM_bd_throwBasketball_001_120 HDM_bk_throwBasketball_004_120 HDM_mm_throwBasketball_010_120
HDM_bd_rotateArmsBothBackward1Reps_001_120 HDM_bk_rotateArmsBothBackward1Reps_005_120
HDM_dg_rotateArmsBothBackward1Reps_009_120 HDM_mm_rotateArmsBothBackward1Reps_011_120
HDM_bd_squat1Reps_001_120 HDM_dg_squat1Reps_025_120 HDM_bk_kickLFront1Reps_007_120 HDM_mm_kickLFront1Reps_019_120"
clips="${CLIPS:-$default_clips}"
fps="${FPS:-30}"

# run CLIP ACTOR TAG EXTRA...: one retarget, metrics to $tmp/TAG.json
run() {
  local clip="$1" actor="$2" tag="$3"
  shift 3
  "$bin" retarget --input "$hdm/amc/$clip.amc" --asf "$hdm/asf/HDM_$actor.asf" --robot g1 --fps "$fps" \
    --out "$tmp/$tag.csv" --format csv --metrics "$tmp/$tag.json" "$@" 2>/dev/null >/dev/null
}

printf '%-42s %9s %9s %7s %7s %7s %6s %8s %6s\n' clip jerk_pf jerk_off jerk_x err_pf err_off err_x err_auto auto_x
sum_jx=0; sum_ex=0; sum_ax=0; n=0; n_arm=0; sum_ax_arm=0
for clip in $clips; do
  actor="$(echo "$clip" | cut -d_ -f2)"
  run "$clip" "$actor" pf
  run "$clip" "$actor" off --offline
  run "$clip" "$actor" auto --auto-map
  row="$(jq -rn --slurpfile a "$tmp/pf.json" --slurpfile b "$tmp/off.json" --slurpfile c "$tmp/auto.json" \
    '[$a[0].jerk_mean, $b[0].jerk_mean, $a[0].jerk_mean / $b[0].jerk_mean,
      100 * $a[0].keypoint_err_m_mean, 100 * $b[0].keypoint_err_m_mean,
      $b[0].keypoint_err_m_mean / $a[0].keypoint_err_m_mean,
      100 * $c[0].keypoint_err_m_mean, $c[0].keypoint_err_m_mean / $a[0].keypoint_err_m_mean] | @tsv')"
  read -r jpf joff jx epf eoff ex eauto ax <<<"$row"
  printf '%-42s %9.1f %9.1f %7.2f %7.2f %7.2f %6.3f %8.2f %6.3f\n' "$clip" "$jpf" "$joff" "$jx" "$epf" "$eoff" "$ex" "$eauto" "$ax"
  sum_jx="$(echo "$sum_jx + $jx" | bc -l)"; sum_ex="$(echo "$sum_ex + $ex" | bc -l)"; sum_ax="$(echo "$sum_ax + $ax" | bc -l)"
  n=$((n + 1))
  if [[ "$clip" =~ grabHighR|throwBasketball|rotateArms ]]; then
    n_arm=$((n_arm + 1)); sum_ax_arm="$(echo "$sum_ax_arm + $ax" | bc -l)"
  fi
done
printf 'mean over %d clips: jerk_x %.2f (goal >= 2 per clip), err_x %.3f (goal <= 1.10), auto_x %.3f\n' \
  "$n" "$(echo "$sum_jx / $n" | bc -l)" "$(echo "$sum_ex / $n" | bc -l)" "$(echo "$sum_ax / $n" | bc -l)"
if ((n_arm > 0)); then
  printf 'auto_x mean over the %d arm clips: %.3f (goal <= 1.5)\n' "$n_arm" "$(echo "$sum_ax_arm / $n_arm" | bc -l)"
fi
