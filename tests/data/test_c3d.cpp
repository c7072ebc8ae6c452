// C3D: facts of the two real files (checked by hand against their header bytes), conversion to
// the DEC and SGI processor types and to scaled integers reads back the same, damaged files fail.
#include <gtest/gtest.h>

#include <cmath>

#include "data/c3d.h"
#include "data/error.h"
#include "tests/common/paths.h"
#include "tests/data/test_util.h"

using namespace stickbot::data;

namespace {

void expect_same(const C3dFile& a, const C3dFile& b, double point_tol, double analog_tol) {
  ASSERT_EQ(a.points, b.points);
  ASSERT_EQ(a.frames_in_file, b.frames_in_file);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.analog_labels, b.analog_labels);
  EXPECT_DOUBLE_EQ(a.point_rate, b.point_rate);
  EXPECT_DOUBLE_EQ(a.analog_rate, b.analog_rate);
  ASSERT_EQ(a.point_data.size(), b.point_data.size());
  double worst = 0;
  for (size_t i = 0; i < a.point_data.size(); ++i) {
    ASSERT_EQ(a.point_data[i].allFinite(), b.point_data[i].allFinite()) << i;
    if (a.point_data[i].allFinite()) worst = std::max(worst, (a.point_data[i] - b.point_data[i]).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, point_tol);
  ASSERT_EQ(a.analog.size(), b.analog.size());
  double aw = 0;
  for (size_t i = 0; i < a.analog.size(); ++i) aw = std::max(aw, std::abs(a.analog[i] - b.analog[i]));
  EXPECT_LE(aw, analog_tol);
}

}  // namespace

TEST(C3d, QualisysFactsAsTheFileStatesThem) {
  STICKBOT_REQUIRE_SHARED(shared);
  const C3dFile c = read_c3d(shared + "/data/c3d/Qualisys.c3d");
  // header bytes: 55 points, 690 analog values per frame, frames 705..1044, scale -0.0762 (float),
  // data start block 29, 10 analog samples per frame, 200 Hz; parameter block byte 4 = 84 (Intel)
  EXPECT_EQ(c.processor, Processor::Intel);
  EXPECT_EQ(c.points, 55);
  EXPECT_EQ(c.first_frame, 705);
  EXPECT_EQ(c.last_frame, 1044);
  EXPECT_EQ(c.frames, 340);
  EXPECT_TRUE(c.float_data);
  EXPECT_DOUBLE_EQ(c.point_rate, 200);
  EXPECT_EQ(c.analog_channels, 69);
  EXPECT_EQ(c.analog_samples, 10);
  EXPECT_DOUBLE_EQ(c.analog_rate, 2000);
  EXPECT_EQ(c.data_start, 29);
  ASSERT_EQ(c.labels.size(), 55u);
  EXPECT_EQ(c.point_units, "mm");
  // marker coordinates are in a room: within 10 m, and most samples are valid
  const MarkerTable m = c3d_markers(c);
  EXPECT_LT(m.missing_fraction(), 0.5);
  for (const auto& p : m.positions)
    if (p.allFinite()) {
      EXPECT_LT(p.norm(), 10.0);
    }
}

TEST(C3d, OptotrakFactsAsTheFileStatesThem) {
  STICKBOT_REQUIRE_SHARED(shared);
  // the file declares 1149 frames but holds data for 29: strict reading fails at its end,
  // allow_truncated reads what is there and says so
  try {
    read_c3d(shared + "/data/c3d/Optotrak.c3d");
    ADD_FAILURE() << "truncated data accepted";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("byte 28640: expected point and analog data for 1149 frames"), std::string::npos) << e.what();
  }
  const C3dFile c = read_c3d(shared + "/data/c3d/Optotrak.c3d", true);
  EXPECT_EQ(c.frames_in_file, 29);
  EXPECT_NE(c.warning.find("truncated"), std::string::npos);
  // header bytes: 54 points, no analog, frames 1..1149, scale -7.866 (float), 30 Hz, Intel
  EXPECT_EQ(c.processor, Processor::Intel);
  EXPECT_EQ(c.points, 54);
  EXPECT_EQ(c.frames, 1149);
  EXPECT_TRUE(c.float_data);
  EXPECT_DOUBLE_EQ(c.point_rate, 30);
  EXPECT_EQ(c.analog_channels, 0);
  ASSERT_EQ(c.labels.size(), 54u);
  EXPECT_EQ(c.labels[0], "Marker_1");
}

TEST(C3d, EveryProcessorTypeAndStorageReadsBackTheSame) {
  STICKBOT_REQUIRE_SHARED(shared);
  stickbot::test::TempDir tmp;
  for (const char* name : {"Qualisys.c3d", "Optotrak.c3d"}) {
    const C3dFile a = read_c3d(shared + "/data/c3d/" + name, true);
    double max_abs = 0;
    for (const auto& p : a.point_data)
      if (p.allFinite()) max_abs = std::max(max_abs, p.cwiseAbs().maxCoeff());
    for (Processor proc : {Processor::Intel, Processor::Dec, Processor::Sgi}) {
      for (bool fl : {true, false}) {
        const std::string path = tmp.file(std::string(processor_name(proc)) + (fl ? "_float_" : "_int_") + name);
        write_c3d(path, a, proc, fl);
        const C3dFile b = read_c3d(path);
        EXPECT_EQ(b.processor, proc);
        EXPECT_EQ(b.float_data, fl);
        // float: float32 values come back exactly (up to the mm->m double product);
        // scaled integers: half a scale step
        const double tol = fl ? 1e-9 : 0.5 * max_abs / 32000.0 * 1.0001 + 1e-9;
        SCOPED_TRACE(path);
        expect_same(a, b, tol, fl ? 1e-6 : 1e9);
      }
    }
  }
}

TEST(C3d, DecFloatEncoding) {
  // VAX F_floating 1.0 is 0x4080 0x0000 (words), stored little-endian word by word
  const uint8_t one[4] = {0x80, 0x40, 0x00, 0x00};
  EXPECT_FLOAT_EQ(load_f32(one, Processor::Dec), 1.0f);
  const uint8_t minus_half[4] = {0x00, 0xC0, 0x00, 0x00};
  EXPECT_FLOAT_EQ(load_f32(minus_half, Processor::Dec), -0.5f);
  uint8_t buf[4];
  for (float v : {3.14159f, -123.456f, 1e-20f, 6.5e30f}) {
    store_f32(buf, v, Processor::Dec);
    EXPECT_EQ(load_f32(buf, Processor::Dec), v);
  }
  const uint8_t be[4] = {0x3f, 0x80, 0, 0};
  EXPECT_FLOAT_EQ(load_f32(be, Processor::Sgi), 1.0f);
}

TEST(C3d, DamagedFilesFailWithAByteOffset) {
  STICKBOT_REQUIRE_SHARED(shared);
  const std::string good = stickbot::test::read_text(shared + "/data/c3d/Optotrak.c3d");
  for (size_t cut : {size_t(0), size_t(100), size_t(512), size_t(600), size_t(2000), good.size() / 2, good.size() - 100}) {
    try {
      parse_c3d("cut.c3d", good.substr(0, cut));
      ADD_FAILURE() << "truncated at " << cut << " parsed";
    } catch (const DataError& e) {
      EXPECT_NE(std::string(e.what()).find("byte"), std::string::npos) << e.what();
    }
  }
  for (unsigned seed = 0; seed < 50; ++seed) {  // random bytes, and random bytes with a valid key
    std::string junk = stickbot::test::random_bytes(4096, seed);
    if (seed % 2) {
      junk[0] = 2;
      junk[1] = 0x50;
      junk[512 + 3] = char(84 + seed % 3);
    }
    EXPECT_THROW(parse_c3d("junk.c3d", junk), DataError);
  }
  std::string bad_proc = good;
  bad_proc[512 + 3] = 99;
  try {
    parse_c3d("p.c3d", bad_proc);
    ADD_FAILURE();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("byte 515: expected processor type"), std::string::npos) << e.what();
  }
}
