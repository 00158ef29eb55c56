#include "dem/rigid_body.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace tuberflow::dem
{
namespace
{
constexpr double pi = 3.14159265358979323846;
}

Mat3 Quaternion::matrix() const
{
  Mat3 R;
  R.m[0][0] = 1 - 2 * (y * y + z * z), R.m[0][1] = 2 * (x * y - w * z), R.m[0][2] = 2 * (x * z + w * y);
  R.m[1][0] = 2 * (x * y + w * z), R.m[1][1] = 1 - 2 * (x * x + z * z), R.m[1][2] = 2 * (y * z - w * x);
  R.m[2][0] = 2 * (x * z - w * y), R.m[2][1] = 2 * (y * z + w * x), R.m[2][2] = 1 - 2 * (x * x + y * y);
  return R;
}

void Quaternion::normalize()
{
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  w /= n, x /= n, y /= n, z /= n;
}

Quaternion Quaternion::about(const Vec3& a, double angle)
{
  const double s = std::sin(0.5 * angle);
  return {std::cos(0.5 * angle), s * a.x, s * a.y, s * a.z};
}

double two_sphere_union_volume(double r1, double r2, double d)
{
  const double v1 = 4.0 / 3.0 * pi * r1 * r1 * r1, v2 = 4.0 / 3.0 * pi * r2 * r2 * r2;
  if (d >= r1 + r2)
    return v1 + v2;
  if (d <= std::abs(r1 - r2))
    return std::max(v1, v2);
  // Lens volume of two intersecting spheres (e.g. Weisstein, "Sphere-Sphere Intersection").
  const double lens = pi * (r1 + r2 - d) * (r1 + r2 - d) *
                      (d * d + 2 * d * r2 - 3 * r2 * r2 + 2 * d * r1 + 6 * r1 * r2 - 3 * r1 * r1) /
                      (12 * d);
  return v1 + v2 - lens;
}

namespace
{
struct Moments
{
  double V = 0;
  Vec3 S;          // first moments
  double J[3][3]{}; // second moments int x_i x_j dV
};

Moments integrate(const std::vector<Vec3>& c, const std::vector<double>& r, int n)
{
  Vec3 lo = c[0] - Vec3{r[0], r[0], r[0]}, hi = c[0] + Vec3{r[0], r[0], r[0]};
  for (std::size_t k = 0; k < c.size(); ++k)
    for (int d = 0; d < 3; ++d)
      lo[d] = std::min(lo[d], c[k][d] - r[k]), hi[d] = std::max(hi[d], c[k][d] + r[k]);
  const double hy = (hi.y - lo.y) / n, hz = (hi.z - lo.z) / n;
  Moments m;
  std::vector<std::pair<double, double>> iv;
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < n; ++k)
    {
      const double y = lo.y + (j + 0.5) * hy, z = lo.z + (k + 0.5) * hz;
      iv.clear();
      for (std::size_t s = 0; s < c.size(); ++s)
      {
        const double rho2 = (y - c[s].y) * (y - c[s].y) + (z - c[s].z) * (z - c[s].z);
        if (rho2 < r[s] * r[s])
        {
          const double h = std::sqrt(r[s] * r[s] - rho2);
          iv.push_back({c[s].x - h, c[s].x + h});
        }
      }
      if (iv.empty())
        continue;
      std::sort(iv.begin(), iv.end());
      // Merge the chords and integrate 1, x, x^2 exactly along each merged interval.
      double a = iv[0].first, b = iv[0].second;
      auto add = [&](double x0, double x1) {
        const double l0 = x1 - x0, l1 = 0.5 * (x1 * x1 - x0 * x0), l2 = (x1 * x1 * x1 - x0 * x0 * x0) / 3.0;
        const double w = hy * hz;
        m.V += w * l0;
        m.S += w * Vec3{l1, y * l0, z * l0};
        m.J[0][0] += w * l2;
        m.J[0][1] += w * y * l1, m.J[0][2] += w * z * l1;
        m.J[1][1] += w * y * y * l0, m.J[2][2] += w * z * z * l0, m.J[1][2] += w * y * z * l0;
      };
      for (std::size_t s = 1; s < iv.size(); ++s)
      {
        if (iv[s].first <= b)
          b = std::max(b, iv[s].second);
        else
        {
          add(a, b);
          a = iv[s].first, b = iv[s].second;
        }
      }
      add(a, b);
    }
  m.J[1][0] = m.J[0][1], m.J[2][0] = m.J[0][2], m.J[2][1] = m.J[1][2];
  return m;
}

/// Jacobi eigenvalue iteration for a symmetric 3x3 matrix: A = V diag(e) V^T, columns of V the
/// eigenvectors; eigenvalues sorted ascending.
void eigen_symmetric(double A[3][3], double e[3], double V[3][3])
{
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      V[i][j] = i == j;
  for (int sweep = 0; sweep < 50; ++sweep)
  {
    const double off = A[0][1] * A[0][1] + A[0][2] * A[0][2] + A[1][2] * A[1][2];
    if (off < 1e-30 * (A[0][0] * A[0][0] + A[1][1] * A[1][1] + A[2][2] * A[2][2]) || off == 0)
      break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q)
      {
        if (A[p][q] == 0)
          continue;
        const double theta = (A[q][q] - A[p][p]) / (2 * A[p][q]);
        const double t = (theta >= 0 ? 1 : -1) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double cs = 1 / std::sqrt(t * t + 1), sn = t * cs;
        for (int k = 0; k < 3; ++k)
        {
          const double akp = A[k][p], akq = A[k][q];
          A[k][p] = cs * akp - sn * akq;
          A[k][q] = sn * akp + cs * akq;
        }
        for (int k = 0; k < 3; ++k)
        {
          const double apk = A[p][k], aqk = A[q][k];
          A[p][k] = cs * apk - sn * aqk;
          A[q][k] = sn * apk + cs * aqk;
        }
        for (int k = 0; k < 3; ++k)
        {
          const double vkp = V[k][p], vkq = V[k][q];
          V[k][p] = cs * vkp - sn * vkq;
          V[k][q] = sn * vkp + cs * vkq;
        }
      }
  }
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int a, int b) { return A[a][a] < A[b][b]; });
  double Vs[3][3];
  for (int k = 0; k < 3; ++k)
  {
    e[k] = A[order[k]][order[k]];
    for (int i = 0; i < 3; ++i)
      Vs[i][k] = V[i][order[k]];
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      V[i][j] = Vs[i][j];
}

Quaternion from_matrix(const double R[3][3])
{
  // Shepperd's method.
  Quaternion q;
  const double tr = R[0][0] + R[1][1] + R[2][2];
  if (tr > 0)
  {
    const double s = 2 * std::sqrt(1 + tr);
    q = {0.25 * s, (R[2][1] - R[1][2]) / s, (R[0][2] - R[2][0]) / s, (R[1][0] - R[0][1]) / s};
  }
  else if (R[0][0] > R[1][1] && R[0][0] > R[2][2])
  {
    const double s = 2 * std::sqrt(1 + R[0][0] - R[1][1] - R[2][2]);
    q = {(R[2][1] - R[1][2]) / s, 0.25 * s, (R[0][1] + R[1][0]) / s, (R[0][2] + R[2][0]) / s};
  }
  else if (R[1][1] > R[2][2])
  {
    const double s = 2 * std::sqrt(1 + R[1][1] - R[0][0] - R[2][2]);
    q = {(R[0][2] - R[2][0]) / s, (R[0][1] + R[1][0]) / s, 0.25 * s, (R[1][2] + R[2][1]) / s};
  }
  else
  {
    const double s = 2 * std::sqrt(1 + R[2][2] - R[0][0] - R[1][1]);
    q = {(R[1][0] - R[0][1]) / s, (R[0][2] + R[2][0]) / s, (R[1][2] + R[2][1]) / s, 0.25 * s};
  }
  q.normalize();
  return q;
}
} // namespace

ClumpShape clump_mass_properties(const std::vector<Vec3>& centres, const std::vector<double>& radii,
                                 double density, double tolerance)
{
  if (centres.empty() || centres.size() != radii.size())
    throw std::invalid_argument("clump_mass_properties: need one radius per sphere");
  ClumpShape shape;
  Moments prev;
  double prev_I[3] = {0, 0, 0};
  double I[3] = {0, 0, 0}, V[3][3];
  Moments m;
  Vec3 com;
  for (int n = 64; n <= 8192; n *= 2)
  {
    m = integrate(centres, radii, n);
    com = (1.0 / m.V) * m.S;
    // Inertia about the centre of mass: I = rho (tr(J') 1 - J'), J' = J - V c c^T.
    double Jc[3][3], T[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        Jc[i][j] = m.J[i][j] - m.V * com[i] * com[j];
    const double tr = Jc[0][0] + Jc[1][1] + Jc[2][2];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        T[i][j] = density * ((i == j ? tr : 0.0) - Jc[i][j]);
    eigen_symmetric(T, I, V);
    shape.resolution = n;
    bool converged = prev.V > 0 && std::abs(m.V - prev.V) < tolerance * m.V;
    for (int k = 0; k < 3; ++k)
      converged = converged && std::abs(I[k] - prev_I[k]) < tolerance * I[2];
    prev = m;
    std::copy(I, I + 3, prev_I);
    if (converged)
      break;
  }
  shape.volume = m.V;
  shape.mass = density * m.V;
  shape.inertia = {I[0], I[1], I[2]};
  shape.centre_of_mass = com;
  // Right-handed principal frame.
  const Vec3 c0{V[0][0], V[1][0], V[2][0]}, c1{V[0][1], V[1][1], V[2][1]};
  const Vec3 c2 = cross(c0, c1);
  const double R[3][3] = {{c0.x, c1.x, c2.x}, {c0.y, c1.y, c2.y}, {c0.z, c1.z, c2.z}};
  shape.orientation = from_matrix(R);
  shape.radii = radii;
  for (const Vec3& c : centres)
    shape.offsets.push_back(shape.orientation.unrotate(c - com));
  return shape;
}

void rotate_free(Quaternion& q, Vec3& L, const Vec3& I, double dt)
{
  // Exact rotation about principal axis k by phi = h L_k / I_k: the body angular momentum turns
  // by -phi about e_k (it is fixed in space while the body turns by +phi), q <- q * rot_k(phi).
  auto sub = [&](int k, double h) {
    const double phi = h * L[k] / I[k];
    const double c = std::cos(phi), s = std::sin(phi);
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    const double La = L[a], Lb = L[b];
    L[a] = c * La + s * Lb;
    L[b] = -s * La + c * Lb;
    Vec3 axis;
    axis[k] = 1;
    q = q * Quaternion::about(axis, phi);
  };
  sub(0, 0.5 * dt);
  sub(1, 0.5 * dt);
  sub(2, dt);
  sub(1, 0.5 * dt);
  sub(0, 0.5 * dt);
  q.normalize();
}
} // namespace tuberflow::dem
