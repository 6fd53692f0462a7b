// stream_pairs: the one loop over a chunk of rows' pairs that both pair
// strategies run, feeding touching pairs through the lanes of pair_lanes.hpp
// in row order and telling the strategy what each pair did.
#pragma once
#include "pair_lanes.hpp"

namespace tumbler {

// Streams the pairs of rows [first, last) through W-lane batches in row
// order, telling `sink` (a strategy's row sink: OnceRowSink, BothRowSink)
// what each pair did:
//   sink.from(r), sink.to(r)     row r's slots [from, to); pair (r, k) is
//                                evaluated with r as "a" when k >= split(r)
//   sink.consume(outcome, r, k)  each touching pair, in order
//   sink.apart(r, k)             a pair that has just stopped touching
//   sink.end_row(r)              once per row, in order, after its last pair
// Only touching pairs fill lanes. A pair that is apart contributes nothing,
// so skipping it leaves every sum bitwise as it was; only when it has just
// stopped touching (list.touched, which a new list sets for every slot)
// does it drop its history and reach apart(r, k), which clears what the
// pair wrote elsewhere; that stays cleared until it touches again.
//
// With lanes (host), in two passes per block of pairs: first every pair's
// distance test, without a branch, sorting the block into touching and
// just-separated pairs; then the touching ones W at a time. Interleaving
// the test with the lane filling put an unpredictable branch (half the
// pairs of a skin list touch) between each partner's loads and the next,
// which cost 1.5x in a standalone model of the kernel (bench_20k bed, one
// thread).
template <class Model, int W, class Space, class Real, class List, class Sink>
KOKKOS_FORCEINLINE_FUNCTION void stream_pairs(const ForceParams<Real>& prm, const Particles<Real, Space>& p,
                                              const List& list, int first, int last, Sink& sink) {
  PairBatch<Real, W> b{};
  int r = first, k = first < last ? sink.from(first) : 0, k_end = first < last ? sink.to(first) : 0;
  int split = first < last ? list.split(first) : 0;
  int next_to_end = first;  // rows before it are finished
  if constexpr (W == 1) {
    while (r < last) {
      if (k >= k_end) {
        if (++r < last) { k = sink.from(r); k_end = sink.to(r); split = list.split(r); }
        continue;
      }
      const int kk = k++;
      const PairGeometry<Real> g = pair_geometry(prm.length, p, list, r, kk, kk >= split);
      const bool was_touching = list.touched(kk);
      if (g.touching != was_touching) list.touched(kk) = g.touching;
      if (!g.touching) {
        if (was_touching) {
          drop_history<Model>(list, kk);
          sink.apart(r, kk);
        }
        continue;
      }
      load_pair<Model>(prm, p, list, g, kk, kk >= split, b, 0);
      contact_lanes<Model>(b, prm);
      while (next_to_end < r) sink.end_row(next_to_end++);
      store_history<Model>(list, b, 0, kk);
      sink.consume(LaneOutcome<Real, W>(b, 0), r, kk);
    }
  } else {
    constexpr int B = 16 * W;  // pairs per block (8 W and 32 W measured the same)
    int touch_row[B], touch_slot[B], apart_row[B], apart_slot[B];
    while (r < last) {
      int n_touch = 0, n_apart = 0;
      while (n_touch + n_apart < B && r < last) {
        if (k >= k_end) {
          if (++r < last) { k = sink.from(r); k_end = sink.to(r); split = list.split(r); }
          continue;
        }
        const PairGeometry<Real> g = pair_geometry(prm.length, p, list, r, k, k >= split);
        const bool was_touching = list.touched(k) != 0;  // written below, not here (cheaper)
        touch_row[n_touch] = r; touch_slot[n_touch] = k;
        apart_row[n_apart] = r; apart_slot[n_apart] = k;
        n_touch += g.touching ? 1 : 0;
        n_apart += int(!g.touching) & int(was_touching);  // no branch
        ++k;
      }
      for (int q = 0; q < n_apart; ++q) {
        drop_history<Model>(list, apart_slot[q]);
        sink.apart(apart_row[q], apart_slot[q]);
        list.touched(apart_slot[q]) = 0;
      }
      for (int q0 = 0; q0 < n_touch; q0 += W) {
        const int fill = n_touch - q0 < W ? n_touch - q0 : W;
        for (int l = 0; l < fill; ++l) {
          const int q = q0 + l, rq = touch_row[q], kq = touch_slot[q];
          const bool i_is_a = kq >= list.split(rq);
          load_pair<Model>(prm, p, list, pair_geometry(prm.length, p, list, rq, kq, i_is_a), kq, i_is_a, b, l);
        }
        contact_lanes<Model>(b, prm);
        for (int l = 0; l < fill; ++l) {
          const int q = q0 + l;
          while (next_to_end < touch_row[q]) sink.end_row(next_to_end++);
          store_history<Model>(list, b, l, touch_slot[q]);
          list.touched(touch_slot[q]) = 1;
          sink.consume(LaneOutcome<Real, W>(b, l), touch_row[q], touch_slot[q]);
        }
      }
    }
  }
  while (next_to_end < last) sink.end_row(next_to_end++);
}

}  // namespace tumbler
