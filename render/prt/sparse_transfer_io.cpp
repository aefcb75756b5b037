// Serialisation of SparseTransfer (sparse_transfer.h: write / read), apart from its layout and
// relighting: the transfer file's sparse section (render/prt/transfer_file.h has the header).
#include "render/prt/sparse_transfer.h"

#include <algorithm>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace subdiv::render {

// ---------------------------------------------------------------------------------------------
// Serialisation: little-endian; raw array copies on little-endian hosts, byte swaps otherwise.

namespace {

template <class Q>
std::size_t count_nonzero(const std::vector<Q>& values) {
  return static_cast<std::size_t>(std::count_if(values.begin(), values.end(), [](Q x) { return x != Q(0); }));
}

bool little_endian_host() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

template <class T>
void swap_bytes(T* p, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, p + i, sizeof(T));
    std::reverse(b, b + sizeof(T));
    std::memcpy(p + i, b, sizeof(T));
  }
}

template <class T>
void write_array(std::ostream& out, const T* p, std::size_t n) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (little_endian_host()) {
    out.write(reinterpret_cast<const char*>(p), static_cast<std::streamsize>(n * sizeof(T)));
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      T x = p[i];
      swap_bytes(&x, 1);
      out.write(reinterpret_cast<const char*>(&x), sizeof(T));
    }
  }
}

[[noreturn]] void bad_stream(const std::string& why) { throw std::runtime_error("SparseTransfer::read: " + why); }

// Reads n values in chunks, so that a corrupt count fails at the end of the data, not in malloc.
template <class T>
void read_array(std::istream& in, std::vector<T>& v, std::size_t n, const char* what) {
  v.clear();
  constexpr std::size_t kChunk = std::size_t(1) << 20;
  for (std::size_t done = 0; done < n;) {
    const std::size_t m = std::min(kChunk, n - done);
    if (v.capacity() < done + m) v.reserve(std::max(2 * v.capacity(), done + m));
    v.resize(done + m);
    in.read(reinterpret_cast<char*>(v.data() + done), static_cast<std::streamsize>(m * sizeof(T)));
    if (static_cast<std::size_t>(in.gcount()) != m * sizeof(T)) bad_stream(std::string("the stream ends in ") + what);
    if (!little_endian_host()) swap_bytes(v.data() + done, m);
    done += m;
  }
}

}  // namespace

void SparseTransfer::write(std::ostream& out) const {
  const std::int32_t header[4] = {size_, vertex_count_, tile_, static_cast<std::int32_t>(quantisation_)};
  const double errors[3] = {stats_.truncation_error, stats_.quantisation_error, stats_.total_error};
  const std::uint64_t entries = stats_.entries;
  write_array(out, header, 4);
  write_array(out, errors, 3);
  write_array(out, &entries, 1);
  write_array(out, scale_.data(), scale_.size());
  write_array(out, offset_.data(), offset_.size());
  write_array(out, local_offset_.data(), local_offset_.size());
  write_array(out, local_.data(), local_.size());
  write_array(out, value_f32_.data(), value_f32_.size());
  write_array(out, value_i16_.data(), value_i16_.size());
  write_array(out, value_i8_.data(), value_i8_.size());
  if (!out) throw std::runtime_error("SparseTransfer::write: the stream failed");
}

SparseTransfer SparseTransfer::read(std::istream& in) {
  SparseTransfer t;
  std::vector<std::int32_t> header;
  std::vector<double> errors;
  std::vector<std::uint64_t> entry_count;
  read_array(in, header, 4, "the header");
  read_array(in, errors, 3, "the header");
  read_array(in, entry_count, 1, "the header");
  const std::uint64_t entries = entry_count[0];
  if (header[0] < kHaarMinSize || header[0] > kHaarMaxSize || (header[0] & (header[0] - 1)) || header[1] < 0 ||
      header[2] < 1 || header[2] > 65536 || header[3] < 0 || header[3] > 2)
    bad_stream("bad header");
  t.size_ = header[0], t.vertex_count_ = header[1], t.tile_ = header[2];
  t.quantisation_ = static_cast<TransferQuantisation>(header[3]);
  t.set_order();
  t.stats_.truncation_error = errors[0], t.stats_.quantisation_error = errors[1], t.stats_.total_error = errors[2];
  const std::size_t rows = haar_cube_coefficients(t.size_), tile = t.tile_;
  const std::size_t tiles = (static_cast<std::size_t>(t.vertex_count_) + tile - 1) / tile;
  read_array(in, t.scale_, rows, "the scales");
  read_array(in, t.offset_, tiles * (rows + 1), "the offsets");
  read_array(in, t.local_offset_, tiles * (rows + 1), "the offsets");
  for (std::size_t i = 0; i < t.offset_.size(); ++i) {
    if (i % (rows + 1) == 0 ? t.offset_[i] != 0 || t.local_offset_[i] != 0
                            : t.offset_[i] < t.offset_[i - 1] || t.local_offset_[i] < t.local_offset_[i - 1])
      bad_stream("bad offsets");
  }
  for (std::size_t k = 0; k < tiles; ++k) {  // each row sparse (as many vertices as values) or dense
    const std::size_t count = t.tile_count(k);
    const std::uint32_t* off = &t.offset_[k * (rows + 1)];
    const std::uint32_t* loff = &t.local_offset_[k * (rows + 1)];
    for (std::size_t r = 0; r < rows; ++r) {
      const std::size_t values = off[r + 1] - off[r], vertices = loff[r + 1] - loff[r];
      if (values != vertices && !(vertices == 0 && values == count)) bad_stream("bad offsets");
    }
  }
  t.finish_layout();
  read_array(in, t.local_, t.local_base_.back(), "the vertices");
  const std::size_t stored = t.tile_base_.back();
  if (t.quantisation_ == TransferQuantisation::Float32) read_array(in, t.value_f32_, stored, "the values");
  if (t.quantisation_ == TransferQuantisation::Int16) read_array(in, t.value_i16_, stored, "the values");
  if (t.quantisation_ == TransferQuantisation::Int8) read_array(in, t.value_i8_, stored, "the values");
  for (float s : t.scale_)
    if (!(s >= 0.0f && std::isfinite(s))) bad_stream("bad scale");
  for (float x : t.value_f32_)
    if (!std::isfinite(x)) bad_stream("non-finite value");
  t.stats_.entries = count_nonzero(t.value_f32_) + count_nonzero(t.value_i16_) + count_nonzero(t.value_i8_);
  if (t.stats_.entries != entries) bad_stream("the values do not add up to the entry count");
  for (std::size_t k = 0; k < tiles; ++k) {  // sparse rows: vertices in range and strictly increasing
    const std::size_t count = t.tile_count(k);
    const std::uint16_t* local = t.local_.data() + t.local_base_[k];
    const std::uint32_t* loff = &t.local_offset_[k * (rows + 1)];
    for (std::size_t r = 0; r < rows; ++r)
      for (std::uint32_t p = loff[r]; p < loff[r + 1]; ++p)
        if (local[p] >= count || (p > loff[r] && local[p] <= local[p - 1])) bad_stream("bad vertex index");
  }
  return t;
}

}  // namespace subdiv::render
