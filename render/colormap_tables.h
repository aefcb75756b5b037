// colormap_tables: full published colour-map tables (256 entries) for the curvature
// command's PLY colours and legend: Moreland's cool-warm (diverging, for signed fields,
// centred on zero) and matplotlib's viridis and magma (sequential, for magnitudes).
// render/colormap.h's renderer maps are looked up in these tables.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace subdiv::render {

enum class TableMap { CoolWarm, Viridis, Magma };

TableMap parse_table_map(const std::string& name);  // throws std::invalid_argument
std::string table_map_name(TableMap map);
bool table_map_diverging(TableMap map);

// Colour at t in [0, 1] (clamped), linear between the table's entries; sRGB in [0, 1].
std::array<float, 3> table_color(TableMap map, double t);
// The same as 8-bit sRGB; NaN t (undefined values) gives the neutral grey kNeutral8.
std::array<std::uint8_t, 3> table_color8(TableMap map, double t);
inline constexpr std::array<std::uint8_t, 3> kNeutral8{128, 128, 128};

}  // namespace subdiv::render
