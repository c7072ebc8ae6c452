// data/amc.h — Acclaim motion (AMC) reader with the Acclaim forward-kinematics convention.
//
// Contract
//   read_amc(path, asf, fps) -> SkeletalClip on acclaim_skeleton(asf), in metres and radians.
//   Each frame is a frame number line followed by "bone v1 v2 ..." lines with exactly the bone's
//   dof count (root: its :root order). Missing bones keep zero rotation unless the file says
//   :FULLY-SPECIFIED, where every bone with dofs must appear. Bad numbers, wrong value counts,
//   unknown bones and truncated frames fail with "FILE:LINE: expected ...".
//   Kinematics (Acclaim): for a bone with axis rotation C and dof rotation M (dofs applied in the
//   listed order), its local rotation in the baked, world-aligned rest frame is C M C^-1; the root
//   is R(orientation) M_root with translation position + (TX, TY, TZ).
//   raw (optional) receives the file's values per frame, angles in radians: raw[t * cols + col]
//   where the columns are the bones' dofs in ASF bone order, root first (see amc_columns).
#pragma once

#include <string>
#include <vector>

#include "data/asf.h"
#include "data/skeleton.h"

namespace stickbot::data {

struct AmcColumns {
  int total = 0;
  std::vector<int> first;  // per ASF bone index, first column (root columns start at 0)
  int root_first = 0;
};
AmcColumns amc_columns(const AcclaimSkeleton& asf);

SkeletalClip read_amc(const std::string& path, const AcclaimSkeleton& asf, double fps, std::vector<double>* raw = nullptr);
SkeletalClip parse_amc(const std::string& source, const std::string& text, const AcclaimSkeleton& asf, double fps,
                       std::vector<double>* raw = nullptr);

}  // namespace stickbot::data
