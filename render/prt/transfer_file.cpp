#include "render/prt/transfer_file.h"

#include "mesh/atomic_file.h"

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace subdiv::render {

namespace {

const char kMagic[9] = {'S', 'U', 'B', 'D', 'I', 'V', 'P', 'R', 'T'};

// Writes into a string first, so that the checksum covers exactly what is written.
class Writer {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    s_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put_bytes(const void* p, size_t n) {
    if (n) s_.append(static_cast<const char*>(p), n);
  }
  std::string& str() { return s_; }

 private:
  std::string s_;
};

class Reader {
 public:
  Reader(const std::string& data, std::string path) : d_(data), path_(std::move(path)) {}
  template <class T>
  T get() {
    T v;
    get_bytes(&v, sizeof v);
    return v;
  }
  void get_bytes(void* p, size_t n) {
    if (n > d_.size() - at_) throw std::runtime_error(path_ + ": truncated PRT transfer file");
    if (n) std::memcpy(p, d_.data() + at_, n);
    at_ += n;
  }
  size_t at() const { return at_; }
  void seek(size_t at) { at_ = at; }

 private:
  const std::string& d_;
  std::string path_;
  size_t at_ = 0;
};

std::uint64_t fnv1a(const char* p, size_t n) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(p[i])) * 0x100000001B3ull;
  return h;
}

void put_settings(Writer& w, const PrtSettings& s) {
  w.put(static_cast<std::int32_t>(s.basis));
  w.put(static_cast<std::int32_t>(s.transport));
  for (int v : {s.sh_order, s.haar_size, s.haar_terms, s.n_lights, s.samples, s.bounces, s.haar_bits})
    w.put(static_cast<std::int32_t>(v));
  w.put(s.seed);
  w.put(s.albedo);
  w.put(s.haar_threshold);
}

PrtSettings get_settings(Reader& r, const std::string& path) {
  PrtSettings s;
  const auto basis = r.get<std::int32_t>(), transport = r.get<std::int32_t>();
  if (basis < 0 || basis > 2 || transport < 0 || transport > 2)
    throw std::runtime_error(path + ": corrupted PRT transfer file (basis or transport)");
  s.basis = static_cast<PrtBasis>(basis);
  s.transport = static_cast<PrtTransport>(transport);
  int* fields[] = {&s.sh_order, &s.haar_size, &s.haar_terms, &s.n_lights, &s.samples, &s.bounces, &s.haar_bits};
  for (int* f : fields) *f = r.get<std::int32_t>();
  s.seed = r.get<std::uint64_t>();
  s.albedo = r.get<double>();
  s.haar_threshold = r.get<double>();
  return s;
}

}  // namespace

void write_transfer(const PrtTransfer& t, const std::string& path) {
  Writer w;
  w.put_bytes(kMagic, sizeof kMagic);
  w.put(kTransferFileVersion);
  w.put(t.key);
  put_settings(w, t.settings);
  w.put(static_cast<std::uint64_t>(t.n_vertices));
  w.put(static_cast<std::int32_t>(t.n_coefficients));
  w.put(static_cast<std::uint32_t>(t.light_dirs.size()));
  w.put_bytes(t.light_dirs.data(), t.light_dirs.size() * sizeof(glm::vec3));
  w.put(static_cast<std::uint64_t>(t.dense.size()));
  w.put_bytes(t.dense.data(), t.dense.size() * sizeof(float));
  if (t.settings.basis == PrtBasis::Haar) {
    std::ostringstream haar(std::ios::binary);
    t.haar.write(haar);
    const std::string bytes = haar.str();
    w.put(static_cast<std::uint64_t>(bytes.size()));
    w.put_bytes(bytes.data(), bytes.size());
  }
  w.put(t.stats.rays);
  w.put(t.stats.seconds);
  w.put(fnv1a(w.str().data(), w.str().size()));
  AtomicFile out(path, true);
  out.stream().write(w.str().data(), static_cast<std::streamsize>(w.str().size()));
  out.commit();
}

PrtTransfer read_transfer(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the PRT transfer file");
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string data = buf.str();
  if (data.size() < sizeof kMagic + 4 || std::memcmp(data.data(), kMagic, sizeof kMagic) != 0)
    throw std::runtime_error(path + ": not a PRT transfer file (written by `subdiv prt`)");
  Reader r(data, path);
  r.seek(sizeof kMagic);
  const auto version = r.get<std::uint32_t>();
  if (version != kTransferFileVersion)
    throw std::runtime_error(path + ": PRT transfer file of format version " + std::to_string(version) +
                             ", this build reads version " + std::to_string(kTransferFileVersion) + "; recompute it");
  if (data.size() < 8 || fnv1a(data.data(), data.size() - 8) != [&] {
        std::uint64_t c;
        std::memcpy(&c, data.data() + data.size() - 8, 8);
        return c;
      }())
    throw std::runtime_error(path + ": corrupted or truncated PRT transfer file (checksum)");
  PrtTransfer t;
  t.key = r.get<std::uint64_t>();
  t.settings = get_settings(r, path);
  t.n_vertices = r.get<std::uint64_t>();
  t.n_coefficients = r.get<std::int32_t>();
  const auto n_lights = r.get<std::uint32_t>();
  if (n_lights > 1024 || t.n_coefficients < 1 || t.n_coefficients > 6 * 64 * 64)
    throw std::runtime_error(path + ": corrupted PRT transfer file (counts)");
  t.light_dirs.resize(n_lights);
  r.get_bytes(t.light_dirs.data(), n_lights * sizeof(glm::vec3));
  const auto n_dense = r.get<std::uint64_t>();
  if (n_dense != 0 && n_dense != t.n_vertices * static_cast<std::uint64_t>(t.n_coefficients))
    throw std::runtime_error(path + ": corrupted PRT transfer file (transfer size)");
  if (n_dense > data.size()) throw std::runtime_error(path + ": truncated PRT transfer file");
  t.dense.resize(n_dense);
  r.get_bytes(t.dense.data(), n_dense * sizeof(float));
  if (t.settings.basis == PrtBasis::Haar) {
    const auto n = r.get<std::uint64_t>();
    if (n > data.size() - r.at()) throw std::runtime_error(path + ": truncated PRT transfer file");
    std::istringstream haar(data.substr(r.at(), n), std::ios::binary);
    try {
      t.haar = SparseTransfer::read(haar);
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ": " + e.what());
    }
    r.seek(r.at() + n);
    if (static_cast<size_t>(t.haar.vertex_count()) != t.n_vertices)
      throw std::runtime_error(path + ": corrupted PRT transfer file (Haar vertex count)");
  } else if (n_dense == 0) {
    throw std::runtime_error(path + ": corrupted PRT transfer file (no transfer)");
  }
  t.stats.rays = r.get<std::uint64_t>();
  t.stats.seconds = r.get<double>();
  return t;
}

std::string transfer_mismatch(const PrtTransfer& t, std::uint64_t key, const std::string& path) {
  if (t.key == key) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "key %016llx, expected %016llx", static_cast<unsigned long long>(t.key),
                static_cast<unsigned long long>(key));
  return path + ": transfer of another mesh or other settings (" + buf + "; it holds " + std::to_string(t.n_vertices) +
         " vertices, basis " + prt_basis_name(t.settings) + ", " + prt_transport_name(t.settings.transport) + ", " +
         std::to_string(t.settings.samples) + " samples)";
}

}  // namespace subdiv::render
