#include "render/prt/sparse_transfer.h"

#include "render/prt/internal/cpu_features.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <istream>
#include <limits>
#include <numeric>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace subdiv::render {

namespace {

struct Entry {
  std::uint32_t vertex, index;
  float value;
};
struct Slot {
  std::uint16_t local;
  float value;
};

int quantisation_max(TransferQuantisation q) {
  return q == TransferQuantisation::Int16 ? 32767 : q == TransferQuantisation::Int8 ? 127 : 0;
}

std::size_t value_bytes(TransferQuantisation q) {
  return q == TransferQuantisation::Float32 ? 4 : q == TransferQuantisation::Int16 ? 2 : 1;
}

// The first entry of each tile, plus the total, from per-tile offsets.
std::vector<std::uint64_t> tile_bases(const std::vector<std::uint32_t>& offset, std::size_t rows) {
  const std::size_t tiles = offset.size() / (rows + 1);
  std::vector<std::uint64_t> base(tiles + 1, 0);
  for (std::size_t t = 0; t < tiles; ++t) base[t + 1] = base[t] + offset[t * (rows + 1) + rows];
  return base;
}


}  // namespace

// Storage slot of each wavelet index: coarse levels first (the face scaling coefficients of all
// six faces, then level 0's details of all faces, then level 1's, ...), within a level by face,
// then Mallat position. The lighting terms a frame keeps are mostly coarse, so their rows lie
// near the start of each tile and are read forwards (measured: see docs/BENCHMARKS.md, PRT).
std::vector<std::uint32_t> SparseTransfer::coarse_first_slots(int size) {
  const int count = haar_cube_coefficients(size), per_face = size * size;
  auto level = [](int row, int col) {
    const int m = std::max(row, col);
    int l = 0;
    while ((1 << l) <= m) ++l;
    return l;  // 0: the scaling coefficient; l >= 1: 2^(l-1) <= max(row, col) < 2^l
  };
  std::vector<std::uint32_t> order(count);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const int pa = a % per_face, pb = b % per_face;
    const int la = level(pa / size, pa % size), lb = level(pb / size, pb % size);
    return la != lb ? la < lb : a < b;
  });
  std::vector<std::uint32_t> slot(count);
  for (int s = 0; s < count; ++s) slot[order[s]] = static_cast<std::uint32_t>(s);
  return slot;
}

void SparseTransfer::set_order() {
  slot_ = coarse_first_slots(size_);
  index_.assign(slot_.size(), 0);
  for (std::size_t i = 0; i < slot_.size(); ++i) index_[slot_[i]] = static_cast<std::uint32_t>(i);
}

namespace {

// Per-row factors scale_i * L_i of a relighting call.
struct Factor {
  std::size_t row;
  float f[3];
};

// The factors of a relighting call, in storage order of their rows (so that a tile's rows are
// read forwards; the sum's order is fixed by the terms, not by threads).
std::vector<Factor> make_factors(const std::vector<LightingTerm>& terms, const std::vector<float>& scale,
                                 const std::vector<std::uint32_t>& slot) {
  std::vector<Factor> factors;
  factors.reserve(terms.size());
  for (const LightingTerm& t : terms) {
    if (t.index < 0 || static_cast<std::size_t>(t.index) >= scale.size())
      throw std::invalid_argument("SparseTransfer::relight: term index " + std::to_string(t.index) + " outside [0, " +
                                  std::to_string(scale.size()) + ")");
    const std::size_t row = slot[t.index];
    const double s = scale[row];
    factors.push_back({row,
                       {static_cast<float>(s * t.rgb.x()), static_cast<float>(s * t.rgb.y()),
                        static_cast<float>(s * t.rgb.z())}});
  }
  std::stable_sort(factors.begin(), factors.end(), [](const Factor& a, const Factor& b) { return a.row < b.row; });
  return factors;
}

struct BuilderLocal {
  std::vector<Entry> entries;
  std::vector<std::uint32_t> kept;  // scratch: candidate indices of one vertex
};
using Locals = tbb::enumerable_thread_specific<BuilderLocal>;

}  // namespace

struct SparseTransferBuilder::Impl {
  int size = 0, vertex_count = 0, count = 0;
  TransferOptions options;
  bool built = false;
  Locals locals;
  std::vector<std::atomic<unsigned char>> added;   // value-initialised: 0
  std::vector<double> energy_all, energy_dropped;  // per vertex: sum T^2 of all / of dropped values
  std::vector<std::uint32_t> slot;                 // storage row of each index
};

SparseTransferBuilder::SparseTransferBuilder(int size, int vertex_count, const TransferOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->count = haar_cube_coefficients(size);
  if (vertex_count < 0) throw std::invalid_argument("SparseTransferBuilder: vertex_count < 0");
  if (!(options.relative_threshold >= 0.0 && options.relative_threshold <= 1.0))
    throw std::invalid_argument("SparseTransferBuilder: relative_threshold not in [0, 1]");
  if (options.max_terms < 0) throw std::invalid_argument("SparseTransferBuilder: max_terms < 0");
  if (options.tile_vertices < 1 || options.tile_vertices > 65536)
    throw std::invalid_argument("SparseTransferBuilder: tile_vertices " + std::to_string(options.tile_vertices) +
                                " not in [1, 65536]");
  impl_->size = size;
  impl_->vertex_count = vertex_count;
  impl_->options = options;
  impl_->added = std::vector<std::atomic<unsigned char>>(vertex_count);
  impl_->energy_all.assign(vertex_count, 0.0);
  impl_->energy_dropped.assign(vertex_count, 0.0);
  impl_->slot = SparseTransfer::coarse_first_slots(size);
}

SparseTransferBuilder::~SparseTransferBuilder() = default;

void SparseTransferBuilder::add(int v, const float* T) {
  Impl& m = *impl_;
  if (m.built) throw std::logic_error("SparseTransferBuilder::add after build()");
  if (v < 0 || v >= m.vertex_count)
    throw std::invalid_argument("SparseTransferBuilder::add: vertex " + std::to_string(v) + " out of range");
  double max_abs = 0.0, all = 0.0;
  for (int i = 0; i < m.count; ++i) {
    if (!std::isfinite(T[i]))
      throw std::invalid_argument("SparseTransferBuilder::add: vertex " + std::to_string(v) + " coefficient " +
                                  std::to_string(i) + " is not finite");
    const double a = std::abs(static_cast<double>(T[i]));
    max_abs = std::max(max_abs, a), all += a * a;
  }
  if (m.added[v].exchange(1))
    throw std::invalid_argument("SparseTransferBuilder::add: vertex " + std::to_string(v) + " added twice");
  BuilderLocal& local = m.locals.local();
  std::vector<std::uint32_t>& kept = local.kept;
  kept.clear();
  const double threshold = m.options.relative_threshold * max_abs;
  for (int i = 0; i < m.count; ++i)
    if (T[i] != 0.0f && std::abs(static_cast<double>(T[i])) >= threshold) kept.push_back(i);
  const std::size_t limit = m.options.max_terms;
  if (limit > 0 && kept.size() > limit) {
    auto larger = [&](std::uint32_t a, std::uint32_t b) {
      const float x = std::abs(T[a]), y = std::abs(T[b]);
      return x > y || (x == y && a < b);
    };
    std::nth_element(kept.begin(), kept.begin() + limit, kept.end(), larger);
    kept.resize(limit);
    std::sort(kept.begin(), kept.end());
  }
  double dropped = 0.0;
  std::size_t next = 0;
  for (int i = 0; i < m.count; ++i) {
    if (next < kept.size() && kept[next] == static_cast<std::uint32_t>(i)) {
      local.entries.push_back({static_cast<std::uint32_t>(v), m.slot[kept[next++]], T[i]});
    } else {
      dropped += static_cast<double>(T[i]) * T[i];
    }
  }
  m.energy_all[v] = all;
  m.energy_dropped[v] = dropped;
}

void SparseTransferBuilder::add_texel(int v, float* texel_transfer) {
  haar_forward_cube(texel_transfer, impl_->size, 1);
  add(v, texel_transfer);
}

std::size_t SparseTransfer::tile_count(std::size_t t) const {
  return std::min<std::size_t>(tile_, vertex_count_ - t * tile_);
}

void SparseTransfer::finish_layout() {
  const std::size_t rows = scale_.size();
  tile_base_ = tile_bases(offset_, rows);
  local_base_ = tile_bases(local_offset_, rows);
  stats_.bytes = scale_.size() * sizeof(float) + (offset_.size() + local_offset_.size()) * sizeof(std::uint32_t) +
                 (tile_base_.size() + local_base_.size()) * sizeof(std::uint64_t) +
                 local_base_.back() * sizeof(std::uint16_t) + tile_base_.back() * value_bytes(quantisation_);
}

namespace {

// Per tile, rows + 1 entry offsets relative to the tile's first entry.
std::vector<std::uint32_t> tile_row_offsets(const Locals& locals, std::size_t tile, std::size_t tiles,
                                            std::size_t rows) {
  std::vector<std::uint32_t> offset(tiles * (rows + 1), 0);
  for (const auto& local : locals)
    for (const Entry& e : local.entries) ++offset[e.vertex / tile * (rows + 1) + e.index + 1];
  for (std::size_t t = 0; t < tiles; ++t) {
    std::uint64_t run = 0;
    for (std::size_t r = 1; r <= rows; ++r) {
      run += offset[t * (rows + 1) + r];
      if (run > std::numeric_limits<std::uint32_t>::max())
        throw std::length_error("SparseTransferBuilder::build: a tile holds 2^32 entries or more");
      offset[t * (rows + 1) + r] = static_cast<std::uint32_t>(run);
    }
  }
  return offset;
}

// The entries in their final order: tile-major, then row, then vertex.
std::vector<Slot> gather_sorted(const Locals& locals, std::size_t tile, std::size_t rows,
                                const std::vector<std::uint32_t>& offset, const std::vector<std::uint64_t>& base) {
  const std::size_t tiles = base.size() - 1;
  std::vector<Slot> slots(base.back());
  std::vector<std::uint64_t> cursor(tiles * rows);
  for (std::size_t t = 0; t < tiles; ++t)
    for (std::size_t r = 0; r < rows; ++r) cursor[t * rows + r] = base[t] + offset[t * (rows + 1) + r];
  for (const auto& local : locals)
    for (const Entry& e : local.entries)
      slots[cursor[e.vertex / tile * rows + e.index]++] = {static_cast<std::uint16_t>(e.vertex % tile), e.value};
  tbb::parallel_for(std::size_t(0), tiles, [&](std::size_t t) {
    Slot* s = slots.data() + base[t];
    const std::uint32_t* off = &offset[t * (rows + 1)];
    for (std::size_t r = 0; r < rows; ++r)
      std::sort(s + off[r], s + off[r + 1], [](const Slot& a, const Slot& b) { return a.local < b.local; });
  });
  return slots;
}

// scale_r = max |value| of row r / qmax (0 for an empty row).
std::vector<float> row_scales(const std::vector<Slot>& slots, std::size_t rows,
                              const std::vector<std::uint32_t>& offset, const std::vector<std::uint64_t>& base,
                              int qmax) {
  std::vector<float> scale(rows, 0.0f);
  tbb::parallel_for(std::size_t(0), rows, [&](std::size_t r) {
    double max_abs = 0.0;
    for (std::size_t t = 0; t + 1 < base.size(); ++t) {
      const std::uint32_t* off = &offset[t * (rows + 1)];
      for (std::uint32_t p = off[r]; p < off[r + 1]; ++p)
        max_abs = std::max(max_abs, std::abs(static_cast<double>(slots[base[t] + p].value)));
    }
    if (max_abs > 0.0) scale[r] = std::max(static_cast<float>(max_abs / qmax), std::numeric_limits<float>::min());
  });
  return scale;
}

// Quantises every entry with its row's scale (Float32: copies); returns the sums (error^2,
// value^2), deterministic (per tile, then in tile order).
template <class Q>
std::pair<double, double> quantise_all(const std::vector<Slot>& slots, std::size_t rows,
                                       const std::vector<std::uint32_t>& offset, const std::vector<std::uint64_t>& base,
                                       const std::vector<float>& scale, int qmax, std::vector<Q>& values) {
  values.resize(slots.size());
  std::vector<std::pair<double, double>> sums(base.size() - 1, {0.0, 0.0});
  tbb::parallel_for(std::size_t(0), sums.size(), [&](std::size_t t) {
    const Slot* slot = slots.data() + base[t];
    Q* out = values.data() + base[t];
    for (std::size_t r = 0; r < rows; ++r)
      for (std::uint32_t p = offset[t * (rows + 1) + r]; p < offset[t * (rows + 1) + r + 1]; ++p) {
        const double v = slot[p].value, s = scale[r];
        sums[t].second += v * v;
        if constexpr (std::is_same_v<Q, float>) {
          out[p] = slot[p].value;
        } else {
          const double q = std::clamp(std::nearbyint(v / s), -static_cast<double>(qmax), static_cast<double>(qmax));
          out[p] = static_cast<Q>(q);
          sums[t].first += (v - q * s) * (v - q * s);
        }
      }
  });
  std::pair<double, double> total{0.0, 0.0};
  for (const auto& s : sums) total.first += s.first, total.second += s.second;
  return total;
}

// The arrays of the final layout.
template <class Q>
struct Packed {
  std::vector<std::uint32_t> offset, local_offset;
  std::vector<std::uint16_t> local;
  std::vector<Q> values;
};

// Re-lays every row of every tile of the sparse layout (offset, base, local, values) sparse or
// dense (rule below), leaving out values quantised to zero.
template <class Q>
Packed<Q> pack_rows(std::size_t rows, std::size_t tile, std::size_t vertices, const std::vector<std::uint32_t>& offset,
                    const std::vector<std::uint64_t>& base, const std::vector<std::uint16_t>& local,
                    const std::vector<Q>& values) {
  const std::size_t tiles = base.size() - 1;
  Packed<Q> out;
  out.offset.assign(offset.size(), 0);
  out.local_offset.assign(offset.size(), 0);
  // Dense from a third of the tile on: for 8-bit values that is where dense takes fewer bytes;
  // for 16-bit ones dense costs up to 1.5x the bytes of those rows, and it pays, as a sparse
  // entry costs about 3x a dense value to relight (scalar scatter against a vectorised stream;
  // measured, docs/BENCHMARKS.md).
  auto dense = [](std::size_t nonzero, std::size_t count) { return 3 * nonzero > count; };
  tbb::parallel_for(std::size_t(0), tiles, [&](std::size_t t) {  // sizes: at most 65536 x rows a tile, fits
    const std::size_t count = std::min(tile, vertices - t * tile);
    const std::uint32_t* off = &offset[t * (rows + 1)];
    const Q* q = values.data() + base[t];
    std::uint32_t* vo = &out.offset[t * (rows + 1)];
    std::uint32_t* lo = &out.local_offset[t * (rows + 1)];
    for (std::size_t r = 0; r < rows; ++r) {
      std::size_t nonzero = 0;
      for (std::uint32_t p = off[r]; p < off[r + 1]; ++p) nonzero += q[p] != Q(0);
      const bool d = nonzero > 0 && dense(nonzero, count);
      vo[r + 1] = vo[r] + static_cast<std::uint32_t>(d ? count : nonzero);
      lo[r + 1] = lo[r] + static_cast<std::uint32_t>(d ? 0 : nonzero);
    }
  });
  const std::vector<std::uint64_t> vbase = tile_bases(out.offset, rows), lbase = tile_bases(out.local_offset, rows);
  out.values.assign(vbase.back(), Q(0));
  out.local.resize(lbase.back());
  tbb::parallel_for(std::size_t(0), tiles, [&](std::size_t t) {
    const std::uint32_t* off = &offset[t * (rows + 1)];
    const std::uint32_t* vo = &out.offset[t * (rows + 1)];
    const std::uint32_t* lo = &out.local_offset[t * (rows + 1)];
    const Q* q = values.data() + base[t];
    const std::uint16_t* l = local.data() + base[t];
    Q* qv = out.values.data() + vbase[t];
    std::uint16_t* lv = out.local.data() + lbase[t];
    for (std::size_t r = 0; r < rows; ++r) {
      if (lo[r + 1] == lo[r]) {  // dense (or empty): the values at their vertices
        if (vo[r + 1] > vo[r])
          for (std::uint32_t p = off[r]; p < off[r + 1]; ++p) qv[vo[r] + l[p]] = q[p];
        continue;
      }
      std::uint32_t k = 0;
      for (std::uint32_t p = off[r]; p < off[r + 1]; ++p)
        if (q[p] != Q(0)) qv[vo[r] + k] = q[p], lv[lo[r] + k] = l[p], ++k;
    }
  });
  return out;
}

template <class Q>
std::size_t count_nonzero(const std::vector<Q>& values) {
  return static_cast<std::size_t>(std::count_if(values.begin(), values.end(), [](Q x) { return x != Q(0); }));
}

// Quantises the sorted slots (sparse layout; released on the way) and lays them out for
// relighting; returns the quantisation sums (error^2, value^2).
template <class Q>
std::pair<double, double> quantise_and_pack(std::vector<Slot>& slots, std::size_t rows, std::size_t tile,
                                            std::size_t vertices, const std::vector<std::uint32_t>& offset,
                                            const std::vector<std::uint64_t>& base, const std::vector<float>& scale,
                                            int qmax, Packed<Q>& out) {
  std::vector<Q> values;
  const std::pair<double, double> sums = quantise_all(slots, rows, offset, base, scale, qmax, values);
  std::vector<std::uint16_t> local(slots.size());
  for (std::size_t p = 0; p < slots.size(); ++p) local[p] = slots[p].local;
  std::vector<Slot>().swap(slots);  // before the packed copy: the peak memory
  out = pack_rows(rows, tile, vertices, offset, base, local, values);
  return sums;
}

}  // namespace

SparseTransfer SparseTransferBuilder::build() {
  Impl& m = *impl_;
  if (m.built) throw std::logic_error("SparseTransferBuilder::build called twice");
  m.built = true;
  SparseTransfer out;
  out.size_ = m.size, out.vertex_count_ = m.vertex_count, out.tile_ = m.options.tile_vertices;
  out.quantisation_ = m.options.quantisation;
  out.set_order();
  const std::size_t rows = m.count, tile = out.tile_, tiles = (m.vertex_count + tile - 1) / tile;
  out.scale_.assign(rows, 1.0f);
  const std::vector<std::uint32_t> offset = tile_row_offsets(m.locals, tile, tiles, rows);
  const std::vector<std::uint64_t> base = tile_bases(offset, rows);
  std::vector<Slot> slots = gather_sorted(m.locals, tile, rows, offset, base);
  m.locals.clear();
  const int qmax = quantisation_max(out.quantisation_);
  if (qmax > 0) out.scale_ = row_scales(slots, rows, offset, base, qmax);
  std::pair<double, double> sums;
  auto finish = [&](auto& packed, auto& values) {
    out.offset_ = std::move(packed.offset), out.local_offset_ = std::move(packed.local_offset);
    out.local_ = std::move(packed.local), values = std::move(packed.values);
    out.stats_.entries = count_nonzero(values);
  };
  const std::size_t n = m.vertex_count;
  if (out.quantisation_ == TransferQuantisation::Float32) {
    Packed<float> p;
    sums = quantise_and_pack(slots, rows, tile, n, offset, base, out.scale_, qmax, p);
    finish(p, out.value_f32_);
  } else if (out.quantisation_ == TransferQuantisation::Int16) {
    Packed<std::int16_t> p;
    sums = quantise_and_pack(slots, rows, tile, n, offset, base, out.scale_, qmax, p);
    finish(p, out.value_i16_);
  } else {
    Packed<std::int8_t> p;
    sums = quantise_and_pack(slots, rows, tile, n, offset, base, out.scale_, qmax, p);
    finish(p, out.value_i8_);
  }
  out.finish_layout();
  double all = 0.0, dropped = 0.0;
  for (int v = 0; v < m.vertex_count; ++v) all += m.energy_all[v], dropped += m.energy_dropped[v];
  const auto [err, kept] = sums;
  out.stats_.truncation_error = all > 0.0 ? std::sqrt(dropped / all) : 0.0;
  out.stats_.quantisation_error = kept > 0.0 ? std::sqrt(err / kept) : 0.0;
  out.stats_.total_error = all > 0.0 ? std::sqrt((dropped + err) / all) : 0.0;
  return out;
}

// ---------------------------------------------------------------------------------------------
// Relighting and queries.

namespace {

// One row of a tile into the accumulators (R, G, B: the tile's vertices). Dense rows are a
// contiguous stream the compiler vectorises; sparse ones scatter through the vertex offsets.
template <class Q>
void accumulate_dense(const Q* __restrict q, std::size_t count, const float* f, float* __restrict R,
                      float* __restrict G, float* __restrict B) {
  const float r = f[0], g = f[1], b = f[2];
  for (std::size_t i = 0; i < count; ++i) {
    const float x = static_cast<float>(q[i]);
    R[i] += x * r, G[i] += x * g, B[i] += x * b;
  }
}

// The same loop compiled for AVX2 + FMA (8 values a step), chosen at run time where the CPU has
// them (internal/cpu_features.h); the build itself targets plain x86-64.
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define SUBDIV_PRT_AVX2 1
template <class Q>
__attribute__((target("avx2,fma"))) void accumulate_dense_avx2(const Q* __restrict q, std::size_t count,
                                                               const float* f, float* __restrict R,
                                                               float* __restrict G, float* __restrict B) {
  const float r = f[0], g = f[1], b = f[2];
  for (std::size_t i = 0; i < count; ++i) {
    const float x = static_cast<float>(q[i]);
    R[i] += x * r, G[i] += x * g, B[i] += x * b;
  }
}
#endif

template <class Q>
using DenseKernel = void (*)(const Q*, std::size_t, const float*, float*, float*, float*);

template <class Q>
DenseKernel<Q> dense_kernel() {
#ifdef SUBDIV_PRT_AVX2
  if (internal::relight_avx2()) return &accumulate_dense_avx2<Q>;
#endif
  return &accumulate_dense<Q>;
}

template <class Q>
void accumulate_sparse(const Q* __restrict q, const std::uint16_t* __restrict local, std::size_t n, const float* f,
                       float* __restrict R, float* __restrict G, float* __restrict B) {
  const float r = f[0], g = f[1], b = f[2];
  for (std::size_t p = 0; p < n; ++p) {
    const float x = static_cast<float>(q[p]);
    const std::size_t i = local[p];
    R[i] += x * r, G[i] += x * g, B[i] += x * b;
  }
}

}  // namespace

template <class Q>
void SparseTransfer::relight_tiles(const std::vector<LightingTerm>& terms, const Q* values, float* rgb_out) const {
  const std::vector<Factor> factors = make_factors(terms, scale_, slot_);
  const std::size_t rows = scale_.size(), tiles = tile_base_.size() - 1, tile = tile_;
  tbb::enumerable_thread_specific<std::vector<float>> scratch(3 * tile, 0.0f);
  const DenseKernel<Q> dense = dense_kernel<Q>();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tiles, 1), [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<float>& acc = scratch.local();
    float *const R = acc.data(), *const G = R + tile, *const B = G + tile;
    for (std::size_t t = range.begin(); t != range.end(); ++t) {
      const std::size_t first = t * tile, count = tile_count(t);
      std::fill(R, R + count, 0.0f), std::fill(G, G + count, 0.0f), std::fill(B, B + count, 0.0f);
      const std::uint32_t* off = &offset_[t * (rows + 1)];
      const std::uint32_t* loff = &local_offset_[t * (rows + 1)];
      const std::uint16_t* local = local_.data() + local_base_[t];
      const Q* q = values + tile_base_[t];
      for (const Factor& f : factors) {
        const std::uint32_t v0 = off[f.row], v1 = off[f.row + 1], l0 = loff[f.row], l1 = loff[f.row + 1];
        if (v0 == v1) continue;
        if (l0 == l1)
          dense(q + v0, count, f.f, R, G, B);
        else
          accumulate_sparse(q + v0, local + l0, l1 - l0, f.f, R, G, B);
      }
      float* out = rgb_out + 3 * first;
      for (std::size_t i = 0; i < count; ++i) out[3 * i] = R[i], out[3 * i + 1] = G[i], out[3 * i + 2] = B[i];
    }
  });
}

void SparseTransfer::relight(const std::vector<LightingTerm>& terms, float* rgb_out) const {
  if (vertex_count_ == 0) return;
  if (quantisation_ == TransferQuantisation::Float32) return relight_tiles(terms, value_f32_.data(), rgb_out);
  if (quantisation_ == TransferQuantisation::Int16) return relight_tiles(terms, value_i16_.data(), rgb_out);
  relight_tiles(terms, value_i8_.data(), rgb_out);
}

SparseTransfer::RelightWork SparseTransfer::relight_work(const std::vector<LightingTerm>& terms) const {
  RelightWork w;
  const std::size_t rows = scale_.size();
  for (const Factor& f : make_factors(terms, scale_, slot_))
    for (std::size_t t = 0; t + 1 < tile_base_.size(); ++t) {
      const std::size_t k = t * (rows + 1) + f.row, values = offset_[k + 1] - offset_[k];
      if (local_offset_[k + 1] > local_offset_[k])
        w.sparse_entries += values;
      else
        w.dense_values += values;
    }
  w.bytes = (w.dense_values + w.sparse_entries) * value_bytes(quantisation_) +
            w.sparse_entries * sizeof(std::uint16_t);
  return w;
}

double SparseTransfer::stored_value(std::size_t p, int row) const {
  return quantisation_ == TransferQuantisation::Float32 ? value_f32_[p]
         : quantisation_ == TransferQuantisation::Int16 ? double(scale_[row]) * value_i16_[p]
                                                        : double(scale_[row]) * value_i8_[p];
}

std::size_t SparseTransfer::row_entries(int index) const {
  quantisation_step(index);  // range check
  std::size_t count = 0;
  for (std::size_t t = 0, rows = scale_.size(); t + 1 < tile_base_.size(); ++t) {
    const std::size_t row = slot_[index], k = t * (rows + 1) + row;
    const std::size_t v0 = tile_base_[t] + offset_[k], v1 = tile_base_[t] + offset_[k + 1];
    if (local_offset_[k + 1] > local_offset_[k]) {
      count += v1 - v0;
    } else {
      for (std::size_t p = v0; p < v1; ++p) count += stored_value(p, static_cast<int>(row)) != 0.0;
    }
  }
  return count;
}

std::vector<double> SparseTransfer::vertex_transfer(int v) const {
  if (v < 0 || v >= vertex_count_)
    throw std::invalid_argument("SparseTransfer::vertex_transfer: vertex " + std::to_string(v) + " out of range");
  const std::size_t rows = scale_.size(), t = v / tile_;
  const std::uint16_t key = static_cast<std::uint16_t>(v % tile_);
  const std::uint16_t* local = local_.data() + local_base_[t];
  const std::uint32_t* off = &offset_[t * (rows + 1)];
  const std::uint32_t* loff = &local_offset_[t * (rows + 1)];
  std::vector<double> T(rows, 0.0);
  for (std::size_t r = 0; r < rows; ++r) {
    if (off[r] == off[r + 1]) continue;
    std::size_t p = tile_base_[t] + off[r];
    if (loff[r] == loff[r + 1]) {  // dense
      p += key;
    } else {
      const std::uint16_t* at = std::lower_bound(local + loff[r], local + loff[r + 1], key);
      if (at == local + loff[r + 1] || *at != key) continue;
      p += at - (local + loff[r]);
    }
    T[index_[r]] = stored_value(p, static_cast<int>(r));
  }
  return T;
}

double SparseTransfer::quantisation_step(int index) const {
  if (index < 0 || static_cast<std::size_t>(index) >= scale_.size())
    throw std::invalid_argument("SparseTransfer::quantisation_step: index " + std::to_string(index) + " out of range");
  return quantisation_ == TransferQuantisation::Float32 ? 0.0 : scale_[slot_[index]];
}

}  // namespace subdiv::render
