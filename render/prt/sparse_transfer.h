// sparse_transfer: the per-vertex Haar-wavelet transfer of all-frequency PRT, truncated,
// quantised and stored for the relighting loop [Ng03 sec. 5] (Ng, Ramamoorthi & Hanrahan 2003,
// see haar_cube.h for the wavelet layout and the lighting side).
#pragma once

#include "render/prt/haar_cube.h"

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <vector>

namespace subdiv::render {

enum class TransferQuantisation {
  Float32,  // values stored as float (no quantisation)
  Int16,    // q in [-32767, 32767], value = scale_i * q
  Int8,     // q in [-127, 127], value = scale_i * q
};

struct TransferOptions {
  double relative_threshold = 0.0;  // keep |T_i| >= relative_threshold * max_i |T_i| of the vertex
  int max_terms = 0;                // and at most this many largest |T_i| per vertex (ties: lower i; 0: no limit)
  TransferQuantisation quantisation = TransferQuantisation::Int16;
  int tile_vertices = 1024;  // vertices per tile of the layout (1 .. 65536), see SparseTransfer;
                             // 256 and 4096 measured within 10% of 1024
};

//! Size and accuracy of a built matrix, for benchmarks. Errors are relative L2 norms in the
//! wavelet domain (= texel domain, orthonormality), summed over all vertices:
//!   truncation   = ||T - T_kept|| / ||T||       (the dropped coefficients)
//!   quantisation = ||T_kept - Q(T_kept)|| / ||T_kept||
//!   total        = ||T - Q(T_kept)|| / ||T||
//! with T the float vectors given to the builder.
struct TransferStats {
  std::size_t entries = 0;  // stored nonzero values (kept entries whose quantised value is not 0)
  std::size_t bytes = 0;    // memory of the stored matrix (arrays only)
  double truncation_error = 0.0, quantisation_error = 0.0, total_error = 0.0;
};

//! The transfer matrix stored by wavelet index, cut into tiles of tile_vertices consecutive
//! vertices (tile-major), so that relighting runs over tiles in parallel, each tile's
//! accumulators in L1. Within a tile each row (coefficient i) is stored one of two ways: sparse,
//! as (16-bit vertex offset, quantised value) pairs sorted by vertex, or, when more than a third
//! of the tile's vertices have a value, dense: one quantised value for every vertex of the tile
//! (zeros included) and no offsets. The coarse wavelets the lighting keeps are nonzero at nearly
//! every vertex, so their rows are dense and relight as a contiguous, vectorised stream; fine
//! ones stay sparse. Rows are stored coarse levels first (see coarse_first_slots). One float scale
//! per row (value = scale_i * q). Entries quantised to zero are not stored. Built by
//! SparseTransferBuilder; immutable and thread-safe to read.
class SparseTransfer {
 public:
  SparseTransfer() = default;

  int size() const { return size_; }
  int vertex_count() const { return vertex_count_; }
  int tile_vertices() const { return tile_; }
  TransferQuantisation quantisation() const { return quantisation_; }
  const TransferStats& stats() const { return stats_; }

  //! \brief Outgoing radiance of every vertex: out[v] = sum over terms of L_i * scale_i * q_vi,
  //! accumulated in float in the order of `terms` (so within terms.size() * 2^-24 * sum |L_i T_vi|
  //! of the exact sum). TBB-parallel over vertex tiles, each task owning its vertices: no races,
  //! and the result does not depend on the thread count.
  //! \param terms lighting terms (any order; an index twice counts twice)
  //! \param rgb_out 3 * vertex_count() floats
  //! \throw std::invalid_argument for a term index outside [0, 6 N^2)
  void relight(const std::vector<LightingTerm>& terms, float* rgb_out) const;

  //! What one relight() call reads: values of dense rows, (vertex, value) pairs of sparse ones.
  struct RelightWork {
    std::size_t dense_values = 0, sparse_entries = 0, bytes = 0;
  };
  //! \brief The work of relight(terms), for benchmarks (bytes of the matrix it streams).
  //! \throw std::invalid_argument for a term index outside [0, 6 N^2)
  RelightWork relight_work(const std::vector<LightingTerm>& terms) const;

  //! \brief Entries stored in row `index` (the vertices with a non-zero T_index): the work of
  //! relighting with that term.
  //! \throw std::invalid_argument for an index outside [0, 6 N^2)
  std::size_t row_entries(int index) const;

  //! \brief Stored (dequantised) wavelet-domain transfer of vertex v, 6 N^2 values.
  //! \throw std::invalid_argument for v outside [0, vertex_count())
  std::vector<double> vertex_transfer(int v) const;

  //! \brief Quantisation step of row `index`: its scale (0 for Float32 storage). Each stored
  //! value is within half a step of the value given to the builder.
  //! \throw std::invalid_argument for an index outside [0, 6 N^2)
  double quantisation_step(int index) const;

  //! \brief Writes the matrix (little-endian, no version header: the caller adds one).
  //! \throw std::runtime_error when the stream fails
  void write(std::ostream& out) const;
  //! \brief Reads what write() wrote; the stream is left after it.
  //! \throw std::runtime_error for a truncated, failing or inconsistent stream
  static SparseTransfer read(std::istream& in);

 private:
  friend class SparseTransferBuilder;
  template <class Q>
  void relight_tiles(const std::vector<LightingTerm>& terms, const Q* values, float* rgb_out) const;
  void finish_layout();  // tile_base_, local_base_, stats_.entries and stats_.bytes from the arrays

  int size_ = 0, vertex_count_ = 0, tile_ = 1024;
  TransferQuantisation quantisation_ = TransferQuantisation::Float32;
  TransferStats stats_;
  std::vector<std::uint32_t> slot_, index_;  // storage row of each wavelet index, and back
  std::vector<float> scale_;              // per storage row (1 for Float32)
  static std::vector<std::uint32_t> coarse_first_slots(int size);  // storage row of each index
  void set_order();                                // slot_ and index_ from size_
  std::size_t tile_count(std::size_t t) const;     // vertices of tile t
  double stored_value(std::size_t p, int row) const;  // dequantised value p (of row `row`)
  std::vector<std::uint32_t> offset_;        // per tile: rows + 1 value offsets from tile_base_[tile]
  std::vector<std::uint32_t> local_offset_;  // per tile: rows + 1 offsets into local_ from local_base_[tile]
  std::vector<std::uint64_t> tile_base_;     // first value of each tile, plus the total
  std::vector<std::uint64_t> local_base_;    // first vertex offset of each tile, plus the total
  std::vector<std::uint16_t> local_;         // vertex - tile * tile_vertices, per sparse entry
  std::vector<float> value_f32_;          // per stored value, one of the three by quantisation_
  std::vector<std::int16_t> value_i16_;
  std::vector<std::int8_t> value_i8_;
};

//! Collects per-vertex transfer vectors, truncates them on arrival and builds the matrix.
//! add() may be called concurrently from any threads (TBB or not; per-thread buffers), each
//! vertex at most once; vertices never added have zero transfer. Exact zeros are never stored.
class SparseTransferBuilder {
 public:
  //! \throw std::invalid_argument for a bad N, vertex_count < 0, or options out of range
  //! (relative_threshold not in [0, 1], max_terms < 0, tile_vertices not in [1, 65536])
  SparseTransferBuilder(int size, int vertex_count, const TransferOptions& options = {});
  ~SparseTransferBuilder();
  SparseTransferBuilder(const SparseTransferBuilder&) = delete;
  SparseTransferBuilder& operator=(const SparseTransferBuilder&) = delete;

  //! \brief Adds vertex v's wavelet-domain transfer (6 N^2 floats, Mallat layout), truncated by
  //! the options. Thread-safe.
  //! \throw std::invalid_argument for v out of range or added before, or a non-finite value
  void add(int v, const float* wavelet_transfer);
  //! \brief The same from the texel domain: haar_forward_cube(texel_transfer) in place, then add.
  void add_texel(int v, float* texel_transfer);

  //! \brief Quantises and lays out everything added (parallel); once per builder.
  //! \pre no add() running concurrently
  //! \throw std::logic_error when called twice (add() after build() throws it too);
  //! std::length_error when one tile would hold 2^32 entries or more (use smaller tiles)
  SparseTransfer build();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace subdiv::render
