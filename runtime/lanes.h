// Doubles in vector lanes (GCC's vector extensions), for loops whose lanes
// must give the bits of the scalar code: a choice made on the bits, and the
// finiteness test. Internal: its vectors are as wide as the library's build
// target, which a program including the public headers need not share.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

namespace isocloud::runtime::lanes {

// As many doubles as the target's vectors hold: AVX-512, AVX or SSE2.
#if defined(__AVX512F__)
inline constexpr std::size_t native = 8;
#elif defined(__AVX__)
inline constexpr std::size_t native = 4;
#else
inline constexpr std::size_t native = 2;
#endif
using Native = double __attribute__((vector_size(8 * native)));

// The mask (all ones or zeros per lane) that comparing two V gives.
template <class V>
using MaskOf = decltype(V{} < V{});

template <class V>
V load(const double* from) {
  V v;
  std::memcpy(&v, from, sizeof v);
  return v;
}

// Lane by lane, a where `first` is set, else b.
template <class V>
V choose(MaskOf<V> first, V a, V b) {
  return reinterpret_cast<V>((reinterpret_cast<MaskOf<V>>(a) & first) | (reinterpret_cast<MaskOf<V>>(b) & ~first));
}

// |v| lane by lane (the sign bits cleared, as std::fabs does).
template <class V>
V magnitude(V v) {
  return reinterpret_cast<V>(reinterpret_cast<MaskOf<V>>(v) & std::numeric_limits<std::int64_t>::max());
}

template <class V>
MaskOf<V> finite(V v) {
  return magnitude(v) <= std::numeric_limits<double>::max();
}

// The square root lane by lane, correctly rounded as std::sqrt is.
template <class V>
V sqrt(V v) {
  for (std::size_t lane = 0; lane < sizeof v / sizeof(double); ++lane) v[lane] = std::sqrt(v[lane]);
  return v;
}

}  // namespace isocloud::runtime::lanes
