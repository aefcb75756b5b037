// transfer_file: the versioned binary cache of a PRT precompute.
//
// Layout (little-endian): the magic "SUBDIVPRT", a format version (kTransferFileVersion), the
// key (transfer_key: a hash of the mesh and of every setting that changes the transfer), the
// settings, the vertex and coefficient counts, the light directions, the transfer (dense
// rows, or the sparse Haar matrix), the precompute's ray count and time, and an FNV-1a
// checksum of everything before it. Files are written through AtomicFile (a temporary, then
// a rename): an interrupted write leaves no partial cache and the earlier file intact.
#pragma once

#include "render/prt/transfer.h"

#include <cstdint>
#include <string>

namespace subdiv::render {

inline constexpr std::uint32_t kTransferFileVersion = 2;  // 2: rows dense or sparse per tile

//! \brief Writes `t` to `path` atomically. \throw subdiv::MeshError naming the file.
void write_transfer(const PrtTransfer& t, const std::string& path);

//! \brief Reads a transfer file.
//! \throw std::runtime_error "PATH: ..." for a missing file, another format, another version,
//! a truncated or corrupted file.
PrtTransfer read_transfer(const std::string& path);

//! \brief Why `t` (read from `path`) cannot be used for a mesh and settings of key `key`, or ""
//! when it can: "PATH: transfer of another mesh or other settings (key K1, expected K2; it
//! was computed with ...)".
std::string transfer_mismatch(const PrtTransfer& t, std::uint64_t key, const std::string& path);

}  // namespace subdiv::render
