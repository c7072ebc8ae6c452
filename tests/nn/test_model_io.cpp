// Model files: round trip, PyTorch-style import with renames, and the errors a user sees.
#include <gtest/gtest.h>

#include <H5Cpp.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "nn/builder.h"
#include "nn/model_io.h"
#include "tests/common/temp_dir.h"
#include "tests/nn/gradcheck.h"

using namespace stickbot;
using stickbot::test::TempDir;
namespace fs = std::filesystem;

namespace {

nn::MartinezSpec small() {
  nn::MartinezSpec s;
  s.in = 6; s.out = 9; s.width = 16; s.blocks = 2; s.dropout = 0.25;
  return s;
}

std::string error_of(const std::function<void()>& f) {
  try { f(); } catch (const std::exception& e) { return e.what(); }
  return "";
}

// Trains a few steps so BatchNorm buffers move away from their defaults.
void perturb(nn::Network<float>& net) {
  const nn::Mat<float> x = test::random_mat(net.in_features(), 32, 3).cast<float>();
  for (int i = 0; i < 3; ++i) net.forward(x, nn::Mode::Train);
}

}  // namespace

TEST(ModelIO, RoundTripIsExact) {
  TempDir d;
  nn::Network<float> net(nn::martinez_architecture(small()), 42);
  perturb(net);
  nn::ArrayMap arrays;
  arrays["input_mean"] = nn::Mat<double>::Constant(6, 1, 0.25);
  arrays["output_std"] = test::random_mat(9, 2, 1);
  const nlohmann::json meta = {{"task", "lift"}, {"keypoints", "h36m17"}, {"window", 1}};
  nn::save_model(d.file("m.h5"), net, meta, arrays);
  EXPECT_FALSE(fs::exists(d.file("m.h5") + ".tmp." + std::to_string(::getpid())));

  nn::LoadedModelInfo info;
  auto back = nn::load_model<float>(d.file("m.h5"), &info);
  EXPECT_EQ(info.metadata, meta);
  EXPECT_EQ(info.architecture, net.architecture());
  ASSERT_EQ(info.arrays.size(), 2u);
  EXPECT_EQ(info.arrays["output_std"], arrays["output_std"]);
  EXPECT_EQ(info.arrays["input_mean"], arrays["input_mean"]);
  ASSERT_EQ(back->num_params(), net.num_params());
  for (size_t i = 0; i < net.param_list().size(); ++i)
    EXPECT_EQ(back->param_list()[i]->W(), net.param_list()[i]->W()) << net.param_list()[i]->name;
  for (size_t i = 0; i < net.buffer_list().size(); ++i)
    EXPECT_EQ(back->buffer_list()[i]->v(), net.buffer_list()[i]->v()) << net.buffer_list()[i]->name;
  const nn::Mat<float> x = test::random_mat(6, 5, 9).cast<float>();
  const nn::Mat<float> y1 = net.forward(x, nn::Mode::Eval), y2 = back->forward(x, nn::Mode::Eval);
  EXPECT_EQ(y1, y2);
}

TEST(ModelIO, WeightsAreStoredInPyTorchLayout) {
  TempDir d;
  nn::Network<float> net(nn::martinez_architecture(small()), 1);
  nn::save_model(d.file("m.h5"), net);
  H5::H5File f(d.file("m.h5"), H5F_ACC_RDONLY);
  H5::DataSet ds = f.openDataSet("/state_dict/input.linear.weight");
  hsize_t dims[2];
  ds.getSpace().getSimpleExtentDims(dims);
  EXPECT_EQ(dims[0], 16u);  // out
  EXPECT_EQ(dims[1], 6u);   // in
  std::vector<float> rm(16 * 6);
  ds.read(rm.data(), H5::PredType::NATIVE_FLOAT);
  const nn::Param<float>* w = net.find_param("input.linear.weight");
  EXPECT_EQ(rm[1], w->W()(0, 1));  // row-major (out, in): element [0][1]
  EXPECT_EQ(rm[6], w->W()(1, 0));
  H5::DataSet nb = f.openDataSet("/state_dict/input.bn.num_batches_tracked");
  EXPECT_EQ(nb.getDataType().getClass(), H5T_INTEGER);
  EXPECT_EQ(nb.getSpace().getSimpleExtentNdims(), 0);  // a 0-d tensor, as torch saves it
}

TEST(ModelIO, ImportWithRenames) {
  TempDir d;
  nn::Network<float> src(nn::martinez_architecture(small()), 5);
  perturb(src);
  {  // a state dict as PyTorch code with other module names would export it, flat at "/"
    H5::H5File f(d.file("torch.h5"), H5F_ACC_TRUNC);
    for (const nn::Param<float>* p : src.param_list()) {
      std::string n = p->name;
      if (n.rfind("input.linear.", 0) == 0) n = "inp.0." + n.substr(13);
      const Eigen::Matrix<float, -1, -1, Eigen::RowMajor> rm = p->W();
      const hsize_t dims[2] = {hsize_t(p->rows), hsize_t(p->cols)};
      H5::DataSet ds = f.createDataSet(n, H5::PredType::NATIVE_FLOAT, H5::DataSpace(p->matrix ? 2 : 1, dims));
      ds.write(rm.data(), H5::PredType::NATIVE_FLOAT);
    }
    for (const nn::Buffer<float>* b : src.buffer_list()) {
      const hsize_t dims[1] = {hsize_t(b->size)};
      if (b->integer) {
        const long long v = (long long)b->value[0];
        f.createDataSet(b->name, H5::PredType::NATIVE_LLONG, H5::DataSpace(H5S_SCALAR)).write(&v, H5::PredType::NATIVE_LLONG);
      } else {
        f.createDataSet(b->name, H5::PredType::NATIVE_FLOAT, H5::DataSpace(1, dims)).write(b->value, H5::PredType::NATIVE_FLOAT);
      }
    }
  }
  nn::Network<float> dst(nn::martinez_architecture(small()), 99);
  EXPECT_NE(error_of([&] { nn::load_state_dict(dst, d.file("torch.h5"), "/"); }).find("input.linear.weight"),
            std::string::npos);
  nn::load_state_dict(dst, d.file("torch.h5"), "/", {{"inp.0.", "input.linear."}});
  const nn::Mat<float> x = test::random_mat(6, 4, 2).cast<float>();
  const nn::Mat<float> a = src.forward(x, nn::Mode::Eval);
  EXPECT_EQ(a, dst.forward(x, nn::Mode::Eval));
}

TEST(ModelIO, ErrorsNameTheTensorAndShapes) {
  TempDir d;
  nn::Network<float> net(nn::martinez_architecture(small()), 1);
  nn::save_model(d.file("m.h5"), net);

  nn::MartinezSpec wide = small();
  wide.width = 20;
  nn::Network<float> other(nn::martinez_architecture(wide), 1);
  const std::string shape_err = error_of([&] { nn::load_state_dict(other, d.file("m.h5")); });
  EXPECT_NE(shape_err.find("'input.linear.weight'"), std::string::npos) << shape_err;
  EXPECT_NE(shape_err.find("(16, 6)"), std::string::npos) << shape_err;
  EXPECT_NE(shape_err.find("(20, 6)"), std::string::npos) << shape_err;

  {  // delete a tensor
    H5::H5File f(d.file("m.h5"), H5F_ACC_RDWR);
    f.unlink("/state_dict/blocks.1.linear2.bias");
  }
  const std::string missing = error_of([&] { nn::load_model<float>(d.file("m.h5")); });
  EXPECT_NE(missing.find("'blocks.1.linear2.bias' is missing"), std::string::npos) << missing;

  {  // a newer format version
    H5::H5File f(d.file("m.h5"), H5F_ACC_RDWR);
    long long v = 7;
    f.openAttribute("format_version").write(H5::PredType::NATIVE_LLONG, &v);
  }
  const std::string version = error_of([&] { nn::load_model<float>(d.file("m.h5")); });
  EXPECT_NE(version.find("version 7 is not supported"), std::string::npos) << version;

  std::FILE* junk = std::fopen(d.file("junk.h5").c_str(), "wb");
  std::fputs("this is not HDF5", junk);
  std::fclose(junk);
  EXPECT_NE(error_of([&] { nn::load_model<float>(d.file("junk.h5")); }).find("junk.h5"), std::string::npos);
  EXPECT_NE(error_of([&] { nn::load_model<float>(d.file("absent.h5")); }).find("absent.h5"), std::string::npos);
}

TEST(ModelIO, FailedWriteLeavesNothing) {
  TempDir d;
  nn::Network<float> net(nn::martinez_architecture(small()), 1);
  const std::string target = d.file("no/such/dir/m.h5");
  EXPECT_THROW(nn::save_model(target, net), nn::ModelFileError);
  EXPECT_TRUE(fs::is_empty(d.path()));
}

TEST(ModelIO, ArchitectureErrorsAreClear) {
  const std::string e1 = error_of([] { nn::Network<float>(nlohmann::json::parse(R"({"type":"sequential","layers":[{"type":"linear","in":3,"out":4},{"type":"conv"}]})")); });
  EXPECT_NE(e1.find("$.layers[1]"), std::string::npos) << e1;
  EXPECT_NE(e1.find("unknown type 'conv'"), std::string::npos) << e1;
  const std::string e2 = error_of([] { nn::Network<float>(nlohmann::json::parse(R"({"type":"linear","in":3,"out":4,"outs":5})")); });
  EXPECT_NE(e2.find("unknown key 'outs'"), std::string::npos) << e2;
  const std::string e3 = error_of([] { nn::Network<float>(nlohmann::json::parse(R"({"type":"sequential","layers":[{"type":"linear","in":3,"out":4},{"type":"linear","in":5,"out":2}]})")); });
  EXPECT_NE(e3.find("previous layer gives 4"), std::string::npos) << e3;
}
