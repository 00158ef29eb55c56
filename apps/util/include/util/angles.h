#pragma once
// pi and the degree-to-radian conversion, shared by the machines (geometry in degrees as the
// papers give it) and the statistics.
namespace tuberflow::util
{
inline constexpr double pi = 3.14159265358979323846;

/// An angle in degrees, in radians.
constexpr double rad(double deg)
{
  return deg * pi / 180.0;
}
} // namespace tuberflow::util
