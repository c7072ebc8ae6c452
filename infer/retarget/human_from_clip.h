// infer/retarget/human_from_clip.h — canonical human keypoints from a mocap skeleton clip
// (data/ readers: ASF/AMC, BVH), for `stickbot retarget`.
//
// Joint positions come from data::forward_kinematics; the source's up axis ("x", "y" or "z") is
// turned to z by a cyclic axis permutation (y-up (x, y, z) -> (z, x, y)), keeping handedness.
// Canonical names (see infer/retarget/human_motion.h) are found by case-insensitive candidate
// lists covering Acclaim/CMU/HDM05 bone names (root, lfemur, ltibia, lfoot, ltoes, thorax,
// lowerneck, head, lhumerus, lradius, lwrist, lhand, lfingers, lthumb, ...) and common BVH
// names (Hips, Spine, Chest, Neck, Head, UpperArm_L / LeftArm, LowerArm_L / LeftForeArm,
// Hand_L / LeftHand, UpperLeg_L / LeftUpLeg, LowerLeg_L / LeftLeg, Foot_L / LeftFoot, Toes_L /
// LeftToeBase, ...). "head" is the middle of the head bone when its end is known.
// Keypoints without a candidate are left out (maps mark them optional or fail naming them).
#pragma once

#include "data/skeleton.h"
#include "infer/retarget/human_motion.h"

namespace stickbot::infer {

HumanMotion human_motion_from_clip(const data::SkeletalClip& clip);

}  // namespace stickbot::infer
