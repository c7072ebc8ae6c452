// nn/tensor.h — the one data layout of nn/.
//
// Contract
//   * A batch is an Eigen column-major matrix of shape (features x columns): one column per
//     sample, so a column is contiguous in memory and `W * X` applies a layer to a whole batch
//     in one GEMM.
//   * Sequences (recurrent layers) use the same matrix with columns ordered batch-major:
//     column b*T + t is sample b at time step t. In memory that is exactly PyTorch's
//     batch_first (batch x time x features) contiguous tensor, so arrays move between numpy
//     and stickbot with a memcpy. Feed-forward layers treat every column independently.
//   * Every layer is a template over the scalar type; float is the product, double exists for
//     finite-difference gradient checks. Both are compiled once, in the layer's .cpp.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace stickbot::nn {

using Index = Eigen::Index;

template <class T>
using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor>;
template <class T>
using Vec = Eigen::Matrix<T, Eigen::Dynamic, 1>;
template <class T>
using MatMap = Eigen::Map<Mat<T>, Eigen::Aligned64>;
template <class T>
using VecMap = Eigen::Map<Vec<T>, Eigen::Aligned64>;

// Train: dropout active, BatchNorm uses batch statistics and updates running ones.
// Eval: deterministic inference; backward() may follow (input gradients, frozen-BN fine-tuning).
// Infer: Eval's results (to rounding) with no backward allowed, so containers may fuse layers
//   (Sequential folds Linear + BatchNorm1d + activation into one GEMM and one pass over y), as
//   PyTorch's inference_mode; backward() after an Infer forward throws std::logic_error.
enum class Mode { Train, Eval, Infer };

// Resize without reallocating when the shape is unchanged (Eigen guarantees this), so buffers
// sized on the first batch are reused for every later batch of the same size.
template <class M>
inline void ensure_shape(M& m, Index rows, Index cols) {
  if (m.rows() != rows || m.cols() != cols) m.resize(rows, cols);
}

}  // namespace stickbot::nn
