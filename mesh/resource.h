// resource: the memory a run may use, checked size arithmetic, and the disk space an output
// may take. Every size a command computes from user input (levels, grids, sample counts) goes
// through the saturating helpers, so an absurd option gives a refusal with its estimate, never
// an overflowed (small, or negative) size and never an out-of-memory kill.
#pragma once

#include <cstdint>
#include <string>

namespace subdiv {

// Sizes saturate at kSizeCap (2^60 bytes or elements): products and sums of sizes stay far
// from signed overflow even after a further multiplication by a small constant.
inline constexpr std::int64_t kSizeCap = std::int64_t(1) << 60;
std::int64_t sat_add(std::int64_t a, std::int64_t b);  // both >= 0
std::int64_t sat_mul(std::int64_t a, std::int64_t b);  // both >= 0

// MemAvailable from /proc/meminfo, lowered to the cgroup (v2 or v1) memory limit when one is
// set; -1 when neither can be read.
std::int64_t available_memory_bytes();

// The memory a run may use: the --max-memory override when one was set (> 0), else
// available_memory_bytes(). set_memory_budget(0) clears the override.
void set_memory_budget(std::int64_t bytes);
std::int64_t memory_budget();
// Where the budget comes from, for messages: "--max-memory" or "MemAvailable".
std::string memory_budget_source();

// Free bytes on the file system that holds PATH's directory (-1 if unknown).
std::int64_t free_disk_bytes(const std::string& path);

// "512 MiB", "2.50 GiB", ... (binary units); about_bytes: "about 2.50 GiB" or "more than 2^60 bytes".
std::string format_bytes(std::int64_t bytes);
std::string about_bytes(std::int64_t bytes);
// "4096", "512K", "1.5G", "2GiB", "8M" (binary units, case-insensitive) -> bytes; -1 when the
// text is not a size of at least 1 MiB and at most 2^50 bytes.
std::int64_t parse_byte_size(const std::string& text);

// Throws std::runtime_error "WHAT needs about X but only Y is available (SOURCE)" when
// NEED > memory_budget() (and the budget is known).
void check_memory(std::int64_t need, const std::string& what);
// Throws std::runtime_error "PATH: the output would take about X but only Y is free on its
// file system" when NEED is larger than the free space where PATH would be written.
void check_output_size(std::int64_t need, const std::string& path);

}  // namespace subdiv
