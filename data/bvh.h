// data/bvh.h — Biovision hierarchy (BVH) reader and writer.
//
// Contract
//   read_bvh(path, metres_per_unit): any channel order, 0/3/6 channels on any joint, End Site,
//   CRLF, tabs and odd spacing. metres_per_unit <= 0 guesses the unit from the skeleton's size
//   (longest joint-to-joint path: 0.3-5 -> m, 30-500 -> cm, 300-5000 -> mm) and sets `warning`.
//   Values are stored in SI: values[t * num_channels + c] in metres and radians.
//   End Sites become joints named "<parent>_end" with no channels.
//   Errors: "FILE:LINE: expected ...", including wrong value counts per frame line and fewer
//   frame lines than "Frames:" declares.
//   Channel semantics: a joint's rotation is the product of its rotation channels in the listed
//   order (R = R_c0 R_c1 R_c2); position channels replace the OFFSET components they name.
//   bvh_to_clip converts channels to a Motion (SkeletalClip); bvh_from_clip converts any
//   SkeletalClip to channels (root: 3 positions + 3 rotations, others 3 rotations, or 6 when the
//   motion has joint translations; leaves become End Sites), with continuous Euler angles.
//   write_bvh writes atomically, lengths divided by metres_per_unit, angles in degrees, numbers in
//   shortest round-trip form, so read(write(read(f))) equals read(f) to rounding.
#pragma once

#include <string>
#include <vector>

#include "data/skeleton.h"

namespace stickbot::data {

// 0,1,2 = X/Y/Z position; 3,4,5 = X/Y/Z rotation
enum BvhChannel { kXpos = 0, kYpos, kZpos, kXrot, kYrot, kZrot };

struct BvhClip {
  std::string source;
  Skeleton skeleton;                       // offsets in metres
  std::vector<std::vector<int>> channels;  // per joint
  std::vector<int> first_channel;          // per joint, column of its first channel
  std::vector<bool> end_site;              // per joint
  int num_channels = 0;
  int frames = 0;
  double frame_time = 0;                   // seconds
  std::vector<double> values;              // frames x num_channels, SI
  double metres_per_unit = 1;              // unit the file used
  std::string warning;                     // set when the unit was guessed
};

BvhClip read_bvh(const std::string& path, double metres_per_unit = 0);
BvhClip parse_bvh(const std::string& source, const std::string& text, double metres_per_unit = 0);

SkeletalClip bvh_to_clip(const BvhClip& bvh);
// rotation_order: 3 letters such as "ZXY" (outer first, as BVH lists them).
BvhClip bvh_from_clip(const SkeletalClip& clip, const std::string& rotation_order = "ZXY");

std::string format_bvh(const BvhClip& bvh, double metres_per_unit = 1);
void write_bvh(const std::string& path, const BvhClip& bvh, double metres_per_unit = 1);

// Unit name -> metres per unit: m, cm, mm, in|inch, ft; or a positive number. Fails otherwise.
double parse_length_unit(const std::string& unit);

}  // namespace stickbot::data
