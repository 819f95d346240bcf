#include "render/colour_map.hpp"

#include <cmath>

namespace tubeswarm {

namespace {

struct Stop {
  double at;
  double r, g, b;  // sRGB, 0..1
};

// Control points chosen so that lightness rises monotonically (Density) or falls then rises
// symmetrically about white (Error); between them the table interpolates in sRGB.
const std::vector<Stop>& stops(ColourMap map) {
  static const std::vector<Stop> density = {
      {0.00, 0.050, 0.040, 0.160}, {0.20, 0.230, 0.070, 0.420}, {0.40, 0.520, 0.120, 0.450},
      {0.60, 0.820, 0.260, 0.330}, {0.80, 0.980, 0.560, 0.180}, {1.00, 0.990, 0.960, 0.620}};
  static const std::vector<Stop> error = {
      {0.00, 0.050, 0.190, 0.420}, {0.25, 0.300, 0.560, 0.780}, {0.50, 0.970, 0.970, 0.970},
      {0.75, 0.890, 0.430, 0.340}, {1.00, 0.500, 0.030, 0.120}};
  return map == ColourMap::Density ? density : error;
}

}  // namespace

std::vector<Rgba> colour_table(ColourMap map, int entries) {
  const std::vector<Stop>& s = stops(map);
  std::vector<Rgba> table(static_cast<size_t>(entries));
  for (int i = 0; i < entries; ++i) {
    const double v = entries == 1 ? 0.0 : static_cast<double>(i) / (entries - 1);
    size_t k = 1;
    while (k + 1 < s.size() && s[k].at < v) ++k;
    const double f = (v - s[k - 1].at) / (s[k].at - s[k - 1].at);
    auto channel = [&](double a, double b) {
      return static_cast<std::uint8_t>(std::lround(255.0 * (a + f * (b - a))));
    };
    table[static_cast<size_t>(i)] = {channel(s[k - 1].r, s[k].r), channel(s[k - 1].g, s[k].g),
                                     channel(s[k - 1].b, s[k].b), 255};
  }
  return table;
}

double luminance(const Rgba& c) {
  auto linear = [](std::uint8_t v) {
    const double x = v / 255.0;
    return x <= 0.04045 ? x / 12.92 : std::pow((x + 0.055) / 1.055, 2.4);
  };
  return 0.2126 * linear(c[0]) + 0.7152 * linear(c[1]) + 0.0722 * linear(c[2]);
}

}  // namespace tubeswarm
