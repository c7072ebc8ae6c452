// nn/act_kernels.h (private to nn/) — vectorised elementwise kernels for the activations whose
// definition branches. Eigen 3.4 does not vectorise select() or comparisons, so each kernel is
// a functor with a packet path (Eigen's pcmp_lt / pselect / pexp / plog), usable in
// unaryExpr / binaryExpr on any block or strided view.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <type_traits>

namespace stickbot::nn::kernels {

using namespace Eigen::internal;

// Softplus above this (times beta) is the identity, as in PyTorch.
constexpr double kSoftplusThreshold = 20;

template <class S>
struct LeakyForward {  // x > 0 ? x : a x
  S a;
  S operator()(const S& x) const { return x > S(0) ? x : a * x; }
  template <class P>
  P packetOp(const P& x) const { return pselect(pcmp_lt(pzero(x), x), x, pmul(pset1<P>(a), x)); }
};
template <class S>
struct LeakyBackward {  // (x, g) -> x > 0 ? g : a g   (a = 0: ReLU)
  S a;
  S operator()(const S& x, const S& g) const { return x > S(0) ? g : a * g; }
  template <class P>
  P packetOp(const P& x, const P& g) const { return pselect(pcmp_lt(pzero(x), x), g, pmul(pset1<P>(a), g)); }
};
template <class S>
struct EluForward {  // x > 0 ? x : a (e^x - 1)
  S a;
  S operator()(const S& x) const { return x > S(0) ? x : a * (std::exp(x) - S(1)); }
  template <class P>
  P packetOp(const P& x) const {
    const P neg = pmul(pset1<P>(a), psub(pexp(pmin(x, pzero(x))), pset1<P>(S(1))));
    return pselect(pcmp_lt(pzero(x), x), x, neg);
  }
};
template <class S>
struct EluBackward {  // (x, g) -> x > 0 ? g : g a e^x
  S a;
  S operator()(const S& x, const S& g) const { return x > S(0) ? g : g * a * std::exp(x); }
  template <class P>
  P packetOp(const P& x, const P& g) const {
    return pselect(pcmp_lt(pzero(x), x), g, pmul(g, pmul(pset1<P>(a), pexp(pmin(x, pzero(x))))));
  }
};
// log1p(u) for u in [0, 1] as 2 atanh(s), s = u / (2 + u) in [0, 1/3]: an odd series in s whose
// terms fall by 9x each, so 7 terms reach float precision. Cheaper than plog (no exponent split)
// and accurate where plog(1 + u) is not: for tiny u, 1 + u rounds away u's digits.
template <class P>
P plog1p_unit_float(const P& u) {
  const P s = pdiv(u, padd(pset1<P>(2.0f), u));
  const P z = pmul(s, s);
  P q = pset1<P>(1.0f / 13);
  q = pmadd(q, z, pset1<P>(1.0f / 11));
  q = pmadd(q, z, pset1<P>(1.0f / 9));
  q = pmadd(q, z, pset1<P>(1.0f / 7));
  q = pmadd(q, z, pset1<P>(1.0f / 5));
  q = pmadd(q, z, pset1<P>(1.0f / 3));
  q = pmadd(q, z, pset1<P>(1.0f));
  return pmul(padd(s, s), q);
}

template <class S>
struct SoftplusForward {  // b x > 20 ? x : log(1 + e^(b x)) / b, as max(bx,0) + log(1 + e^-|bx|)
  S b;
  S operator()(const S& x) const {
    const S bx = b * x;
    return bx > S(kSoftplusThreshold) ? x : (std::max(bx, S(0)) + std::log1p(std::exp(-std::abs(bx)))) / b;
  }
  template <class P>
  P packetOp(const P& x) const {
    const P bx = pmul(pset1<P>(b), x);
    const P u = pexp(pnegate(pabs(bx)));  // in (0, 1]
    P l;
    if constexpr (std::is_same_v<S, float>) l = plog1p_unit_float(u);  // the STONES hot loop
    else l = plog(padd(pset1<P>(S(1)), u));  // double: gradient checks, keep Eigen's log
    const P soft = pmul(padd(pmax(bx, pzero(bx)), l), pset1<P>(S(1) / b));
    return pselect(pcmp_lt(pset1<P>(S(kSoftplusThreshold)), bx), x, soft);
  }
};
template <class S>
struct SoftplusBackward {  // (x, g) -> b x > 20 ? g : g sigmoid(b x)
  S b;
  S operator()(const S& x, const S& g) const {
    const S bx = b * x;
    return bx > S(kSoftplusThreshold) ? g : g / (S(1) + std::exp(-bx));
  }
  template <class P>
  P packetOp(const P& x, const P& g) const {
    const P bx = pmul(pset1<P>(b), x);
    const P s = pdiv(g, padd(pset1<P>(S(1)), pexp(pnegate(bx))));
    return pselect(pcmp_lt(pset1<P>(S(kSoftplusThreshold)), bx), g, s);
  }
};

}  // namespace stickbot::nn::kernels

namespace Eigen::internal {
template <class S>
struct functor_traits<stickbot::nn::kernels::LeakyForward<S>> { enum { Cost = 3, PacketAccess = true }; };
template <class S>
struct functor_traits<stickbot::nn::kernels::LeakyBackward<S>> { enum { Cost = 3, PacketAccess = true }; };
template <class S>
struct functor_traits<stickbot::nn::kernels::EluForward<S>> { enum { Cost = 20, PacketAccess = packet_traits<S>::HasExp }; };
template <class S>
struct functor_traits<stickbot::nn::kernels::EluBackward<S>> { enum { Cost = 20, PacketAccess = packet_traits<S>::HasExp }; };
template <class S>
struct functor_traits<stickbot::nn::kernels::SoftplusForward<S>> {
  enum { Cost = 40, PacketAccess = packet_traits<S>::HasExp && packet_traits<S>::HasLog };
};
template <class S>
struct functor_traits<stickbot::nn::kernels::SoftplusBackward<S>> { enum { Cost = 25, PacketAccess = packet_traits<S>::HasExp }; };
}  // namespace Eigen::internal
