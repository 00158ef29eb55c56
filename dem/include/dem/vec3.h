#pragma once
// A minimal 3-vector and 3x3 matrix for the DEM hot loop: plain aggregates, all inline, no
// allocation. (Eigen would do, but these compile in a fraction of the time and keep the kernels
// readable as the equations.)
#include <cmath>

namespace tuberflow::dem
{
struct Vec3
{
  double x = 0, y = 0, z = 0;

  constexpr double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr Vec3& operator+=(const Vec3& b)
  {
    x += b.x; y += b.y; z += b.z;
    return *this;
  }
  constexpr Vec3& operator-=(const Vec3& b)
  {
    x -= b.x; y -= b.y; z -= b.z;
    return *this;
  }
  constexpr Vec3& operator*=(double s)
  {
    x *= s; y *= s; z *= s;
    return *this;
  }
};

constexpr Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
constexpr Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
constexpr Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
constexpr Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
constexpr Vec3 operator*(const Vec3& a, double s) { return {s * a.x, s * a.y, s * a.z}; }
constexpr double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(const Vec3& a, const Vec3& b)
{
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
constexpr double norm2(const Vec3& a) { return dot(a, a); }
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
inline Vec3 normalized(const Vec3& a) { return (1.0 / norm(a)) * a; }

/// Row-major 3x3 matrix (rotations, inertia tensors).
struct Mat3
{
  double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

  static constexpr Mat3 identity() { return Mat3{}; }
  constexpr Vec3 operator*(const Vec3& v) const
  {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
  constexpr Mat3 operator*(const Mat3& b) const
  {
    Mat3 c;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        c.m[i][j] = m[i][0] * b.m[0][j] + m[i][1] * b.m[1][j] + m[i][2] * b.m[2][j];
    return c;
  }
  constexpr Mat3 transposed() const
  {
    Mat3 t;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        t.m[i][j] = m[j][i];
    return t;
  }
};

/// Rotation by `angle` (rad) about the unit axis `a` (Rodrigues' formula).
inline Mat3 rotation_matrix(const Vec3& a, double angle)
{
  const double c = std::cos(angle), s = std::sin(angle), C = 1.0 - c;
  Mat3 R;
  R.m[0][0] = c + a.x * a.x * C;
  R.m[0][1] = a.x * a.y * C - a.z * s;
  R.m[0][2] = a.x * a.z * C + a.y * s;
  R.m[1][0] = a.y * a.x * C + a.z * s;
  R.m[1][1] = c + a.y * a.y * C;
  R.m[1][2] = a.y * a.z * C - a.x * s;
  R.m[2][0] = a.z * a.x * C - a.y * s;
  R.m[2][1] = a.z * a.y * C + a.x * s;
  R.m[2][2] = c + a.z * a.z * C;
  return R;
}
} // namespace tuberflow::dem
