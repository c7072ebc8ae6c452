// ASF/AMC: frame counts against the HDM05 manifest, constant bone lengths, and FK against an
// independent implementation of the Acclaim transformation chain (row vectors, as the spec writes it).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "data/amc.h"
#include "data/asf.h"
#include "data/error.h"
#include "data/fk.h"
#include "data/rotation.h"
#include "tests/common/paths.h"
#include "tests/data/test_util.h"

namespace fs = std::filesystem;
using namespace stickbot::data;

namespace {

std::map<std::string, int> manifest_frames(const std::string& dir) {
  std::ifstream f(dir + "/manifest.csv");
  std::string line;
  std::getline(f, line);
  std::map<std::string, int> m;
  while (std::getline(f, line)) {
    std::stringstream s(line);
    std::string file, actor, cls, frames;
    std::getline(s, file, ',');
    std::getline(s, actor, ',');
    std::getline(s, cls, ',');
    std::getline(s, frames, ',');
    m[file] = std::stoi(frames);
  }
  return m;
}

// The Acclaim spec's chain with row vectors: v_world = v_local * (C^-1 M C B) * parent chain.
// Written independently of data/amc.cpp: rotation matrices from raw degrees, parent walk.
Eigen::Matrix3d rot(char axis, double deg) {
  const double r = deg * kPi / 180;
  const double c = std::cos(r), s = std::sin(r);
  Eigen::Matrix3d m;  // row-vector rotation matrices (transpose of column-vector ones)
  if (axis == 'x') m << 1, 0, 0, 0, c, s, 0, -s, c;
  if (axis == 'y') m << c, 0, -s, 0, 1, 0, s, 0, c;
  if (axis == 'z') m << c, s, 0, -s, c, 0, 0, 0, 1;
  return m;
}

}  // namespace

TEST(Acclaim, Hdm05FrameCountsMatchManifestAndBonesKeepTheirLength) {
  STICKBOT_REQUIRE_SHARED(shared);
  const std::string dir = shared + "/data/hdm05";
  const auto frames = manifest_frames(dir);
  ASSERT_EQ(frames.size(), 232u);
  std::map<std::string, AcclaimSkeleton> asfs;
  for (const char* a : {"bd", "bk", "dg", "mm"})
    asfs[a] = read_asf(dir + "/asf/HDM_" + std::string(a) + ".asf");
  long total = 0;
  int files = 0;
  double worst = 0;
  for (const auto& [file, n] : frames) {
    const std::string actor = file.substr(4, 2);
    const SkeletalClip clip = read_amc(dir + "/amc/" + file, asfs.at(actor), 120);
    EXPECT_EQ(clip.motion.frames, n) << file;
    total += clip.motion.frames;
    ++files;
    if (files % 8 != 0) continue;  // FK on every 8th clip keeps the test fast
    const Poses p = forward_kinematics(clip.skeleton, clip.motion);
    for (int t = 0; t < p.frames; ++t)
      for (int j = 1; j < p.joints; ++j) {
        const double len = (p.pos(t, j) - p.pos(t, clip.skeleton.joints[j].parent)).norm();
        worst = std::max(worst, std::abs(len - clip.skeleton.joints[j].offset.norm()));
      }
  }
  EXPECT_EQ(files, 232);
  EXPECT_EQ(total, 13266 + 17952 + 13522 + 11993);
  EXPECT_LT(worst, 1e-9);
}

TEST(Acclaim, Hdm05UnitsAndPlausibleBody) {
  STICKBOT_REQUIRE_SHARED(shared);
  const AcclaimSkeleton asf = read_asf(shared + "/data/hdm05/asf/HDM_bd.asf");
  EXPECT_DOUBLE_EQ(asf.length_unit, 0.45);
  EXPECT_TRUE(asf.degrees);
  EXPECT_NEAR(asf.metres_per_unit, 0.0254 / 0.45, 1e-15);
  ASSERT_EQ(asf.bones.size(), 30u);
  const AcclaimBone& femur = asf.bones[asf.find("lfemur")];
  EXPECT_NEAR(femur.length * asf.metres_per_unit, 7.34031 * 0.0254 / 0.45, 1e-12);
  ASSERT_EQ(femur.dofs.size(), 3u);
  EXPECT_NEAR(femur.limits[0].first, -160 * kDeg, 1e-12);
  EXPECT_NEAR(femur.axis[2], 20 * kDeg, 1e-12);
  // a standing subject: head top about 1.5-2 m above the feet in the first frame
  const SkeletalClip clip = read_amc(shared + "/data/hdm05/amc/HDM_bd_depositFloorR_001_120.amc", asf, 120);
  const Poses p = forward_kinematics(clip.skeleton, clip.motion);
  const double head = p.pos(0, clip.skeleton.find("head_end")).y();
  const double toe = std::min(p.pos(0, clip.skeleton.find("ltoes_end")).y(), p.pos(0, clip.skeleton.find("rtoes_end")).y());
  EXPECT_GT(head - toe, 1.5);
  EXPECT_LT(head - toe, 2.0);
}

TEST(Acclaim, ForwardKinematicsMatchesTheSpecChain) {
  STICKBOT_REQUIRE_SHARED(shared);
  const AcclaimSkeleton asf = read_asf(shared + "/data/hdm05/asf/HDM_mm.asf");
  std::vector<double> raw;
  const SkeletalClip clip = read_amc(shared + "/data/hdm05/amc/HDM_mm_throwBasketball_010_120.amc", asf, 120, &raw);
  const Poses p = forward_kinematics(clip.skeleton, clip.motion);
  const AmcColumns cols = amc_columns(asf);
  const double s = 0.0254 / 0.45;
  double worst = 0;
  for (int t = 0; t < clip.motion.frames; t += 37) {
    const double* row = raw.data() + size_t(t) * cols.total;
    // root: TX TY TZ RX RY RZ, axis XYZ: row-vector M = Rx Ry Rz
    const Eigen::Matrix3d Mroot = rot('x', row[3] / kDeg) * rot('y', row[4] / kDeg) * rot('z', row[5] / kDeg);
    const Eigen::RowVector3d root_pos(row[0] * s, row[1] * s, row[2] * s);
    std::vector<Eigen::Matrix3d> W(asf.bones.size());  // row-vector local->world of each bone
    std::vector<Eigen::RowVector3d> end(asf.bones.size());
    for (size_t b = 0; b < asf.bones.size(); ++b) {  // bones are in topological order
      const AcclaimBone& bone = asf.bones[b];
      const double ax = bone.axis[0] / kDeg, ay = bone.axis[1] / kDeg, az = bone.axis[2] / kDeg;
      const Eigen::Matrix3d C = rot('x', ax) * rot('y', ay) * rot('z', az);  // all HDM05 axes are XYZ
      Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
      for (size_t k = 0; k < bone.dofs.size(); ++k) {
        const char a = "xyz"[int(bone.dofs[k])];
        M = M * rot(a, row[cols.first[b] + k] / kDeg);
      }
      const Eigen::Matrix3d L = C.inverse() * M * C;
      const Eigen::Matrix3d parent = bone.parent < 0 ? Mroot : W[bone.parent];
      W[b] = L * parent;
      const Eigen::RowVector3d start = bone.parent < 0 ? root_pos : end[bone.parent];
      // the bone vector is given in world axes at rest, i.e. in the bone's rest frame rotated by C
      const Eigen::RowVector3d v = (bone.direction * bone.length * s).transpose();
      end[b] = start + v * W[b];
    }
    for (size_t b = 0; b < asf.bones.size(); ++b) {
      int j = clip.skeleton.find(asf.bones[b].name + "_end");
      Eigen::Vector3d mine;
      if (j >= 0) mine = p.pos(t, j);
      else {  // the end of a bone with children is the start of its first child
        for (size_t c = 0; c < asf.bones.size(); ++c)
          if (asf.bones[c].parent == int(b)) {
            j = clip.skeleton.find(asf.bones[c].name);
            break;
          }
        mine = p.pos(t, j);
      }
      worst = std::max(worst, (mine - end[b].transpose()).norm());
    }
  }
  EXPECT_LT(worst, 1e-9);
}
