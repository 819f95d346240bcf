// The colour maps of the density layers, as 256-entry RGBA8 tables for a 1D texture.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace tubeswarm {

enum class ColourMap {
  Density,  // sequential, dark indigo at 0 rising in lightness to pale yellow: brighter is denser
  Error,    // diverging, blue (sparser than rho_d) through white (0) to red (denser than rho_d)
};

using Rgba = std::array<std::uint8_t, 4>;

// `entries` colours, evenly spaced from value 0 to 1, interpolated between the map's control points.
std::vector<Rgba> colour_table(ColourMap map, int entries = 256);

// Relative luminance of an sRGB colour, 0..1 (ITU-R BT.709 weights on linearised channels).
double luminance(const Rgba& c);

}  // namespace tubeswarm
