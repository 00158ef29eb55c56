#pragma once
// Machine geometry seen by the particles: analytic primitives (half-space plane, finite plate,
// finite cylinder for rods, box) and triangle meshes (STL, or vertices set from outside each step,
// e.g. by the FEM coupling). Each wall has a material, a prescribed motion and its own contact
// history (tangential springs) for the particles touching it.
#include "dem/kinematics.h"
#include "dem/particles.h"
#include "dem/vec3.h"

#include <mpi.h>

#include <array>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace tuberflow::dem
{
/// Result of a closest-point query of a sphere against a wall.
struct WallHit
{
  Vec3 point;         ///< closest point on the wall surface [m]
  Vec3 normal;        ///< unit normal from the wall to the particle centre
  double distance = 0; ///< signed distance of the centre from the surface along `normal` [m]
  std::int32_t element = 0; ///< triangle index for meshes, face index for boxes, 0 otherwise
  Vec3 bary;          ///< meshes: barycentric coordinates of `point` on the triangle
  bool face = true;   ///< meshes: closest point in the triangle interior (not edge/vertex)
  Vec3 velocity;      ///< rod belts: velocity of the wall material at `point` [m/s]
  Vec3 omega;         ///< rod belts: angular velocity of the touched rod [rad/s]
};

/// One contact of an owned particle with a mesh triangle in the last force evaluation, recorded
/// when Wall::record_mesh_hits is set (the DEM-FEM coupling maps each contact's force onto the
/// finite-element nodes of the face the triangle belongs to).
struct MeshHit
{
  std::uint32_t particle = 0; ///< owned local index
  std::int32_t triangle = 0;
  Vec3 bary;                  ///< barycentric coordinates of the contact point on the triangle
  Vec3 force;                 ///< force the particle exerts on the wall [N]
};

/// Half-space bounded by the plane through `point` with unit `normal` (particles on the normal side).
struct PlaneGeometry
{
  Vec3 point, normal{0, 0, 1};
  bool closest(const Vec3& p, double reach, WallHit& h) const;
};

/// Two-sided finite rectangle: centre, unit normal, unit in-plane axis u, half-widths along u and
/// v = normal x u.
struct PlateGeometry
{
  Vec3 centre, normal{0, 0, 1}, u_axis{1, 0, 0};
  double half_u = 0, half_v = 0;
  bool closest(const Vec3& p, double reach, WallHit& h) const;
};

/// Solid finite cylinder (rods, shafts) touched from outside: centre, unit axis, radius,
/// half-length; the flat end caps are part of the surface.
struct CylinderGeometry
{
  Vec3 centre, axis{0, 1, 0};
  double radius = 0, half_length = 0;
  bool closest(const Vec3& p, double reach, WallHit& h) const;
};

/// Axis-aligned box (in body coordinates): `inside` = container walls (particles inside), else a
/// solid block touched from outside.
struct BoxGeometry
{
  Vec3 lo, hi;
  bool inside = true;
  /// Box interiors can touch up to three faces at once: fills up to 6 hits, returns their count.
  int closest_all(const Vec3& p, double reach, WallHit* hits) const;
};

/// Rod conveyor belt (the rod chain of a harvester's sieve or picking belt): `n_rods` solid
/// cylinders of radius `rod_radius` and half-length `half_width`, axes along path.plane_normal,
/// centres equally spaced (pitch = path length / n_rods) on the closed chain path and carried along
/// it at path.speed from `start_time` on. On the strands a rod translates; on a sprocket arc it
/// turns with the sprocket, omega = -(speed / R) plane_normal. Works in world coordinates (its
/// wall's kinematics must be static). The rods near a point are found from the point's arc-length
/// position on the path, so a query costs O(1), independent of the number of rods.
struct RodBeltGeometry
{
  ChainPath path;           ///< path of the rod centres (pitch line); path.phase = position of rod 0
  double rod_radius = 0;    ///< [m]
  double half_width = 0;    ///< half the rod length, about the path plane [m]
  int n_rods = 0;
  double start_time = 0;    ///< the belt moves from this time on [s]
  double offset = 0;        ///< arc length travelled since start_time (set by Wall::move_to) [m]
  bool moving = false;      ///< t >= start_time (set by Wall::move_to)
  /// path.frame(), set by Wall::move_to with `offset` (a query would otherwise compute it for
  /// every sphere); unset (framed = false) the queries compute it themselves.
  ChainPath::Frame frame{};
  bool framed = false;

  /// Compliant belt: the rods ride on deformable straps, mesh walls of the same solver (indices
  /// in `carriers`, typically coupled FEM surfaces that touch no particle themselves, see
  /// Wall::collides). DemSolver::carry_rods() moves, every step, each rod of the upper strand
  /// whose rigid centre lies within `carrier_reach` of a carrier's rest (placed, undeformed)
  /// extent across and normal to the strand, normal to the strand by
  /// the strap's deflection at the rod's station: the height of the deformed strap's top surface
  /// there (Eulerian: the chain keeps setting the rod's place along the strand, so a stretched
  /// strap is no axial offset), and with its rate along the moving rod. The rod lies across the
  /// strap's whole width: its height is the 3-point Gauss average of the strap's top across the
  /// width, and its contact forces are handed to the carrier as a uniform line load across it
  /// (mesh hits at those Gauss points, Wall::record_mesh_hits). Empty: the rigid chain of the
  /// other members.
  std::vector<int> carriers;
  double carrier_reach = 0; ///< largest distance of a carried rigid rod centre from its strap at rest [m]
  /// Bound on |offset| [m], checked by carry_rods (an error, never a missed contact): it widens
  /// the wall's bounding box (the sphere candidates kept between neighbour rebuilds).
  double offset_bound = 0;
  std::string offset_bound_key; ///< the input key that sets offset_bound, named by its error
  double max_offset = 0; ///< largest |offset| now (carry_rods): widens the rod window of a query [m]
  std::vector<Vec3> rod_offset, rod_offset_velocity; ///< per rod [m], [m/s]; empty: rigid
  /// Stations across the strap's width under a rod: Gauss-Legendre, xi = 0, -+sqrt(3/5) of the
  /// half width, weights 8/18, 5/18, 5/18 (exact for a quadratic variation across, the Q2 strap).
  static constexpr int carrier_stations = 3;
  /// Where rod k lies on its carrier (wall < 0: not carried this step): per station the
  /// triangle and barycentric coordinates in it.
  struct CarrierPoint
  {
    int wall = -1;
    std::array<std::int32_t, carrier_stations> triangle{};
    std::array<Vec3, carrier_stations> bary{};
  };
  std::vector<CarrierPoint> rod_carrier;
  /// Per carrier: its rest box and, every step, its deformed triangles projected onto the strand
  /// plane (station sigma along the strand from path.c1, eta across, height w along "up"),
  /// binned by sigma (carry_rods).
  struct CarrierIndex
  {
    Vec3 lo, hi;                       ///< rest extent (y: eta, z: w), widened by carrier_reach [m]
    double eta_mid = 0, half_width = 0; ///< rest extent across, not widened [m]
    std::vector<double> sigma, eta, w; ///< per vertex [m]
    /// The triangles facing up (rest normal . up > 0): the top face the rods sit on; side and
    /// bottom faces are never the highest, so only these are binned.
    std::vector<std::int32_t> facing;
    double sigma0 = 0, bin = 0;        ///< first bin's start and bin width [m]
    std::vector<std::uint32_t> start;  ///< CSR over bins
    std::vector<std::int32_t> tri;
    /// Per entry of `tri`: its projection's box (sigma_lo, sigma_hi, eta_lo, eta_hi), widened by
    /// box_margin of its extent, so that locate() skips the triangles that cannot contain the
    /// station before the barycentric test (most of a bin's: two triangles of ~8 can) [m]
    std::vector<double> box;
    std::vector<std::uint32_t> fill;   ///< scratch
  };
  std::vector<CarrierIndex> carrier_index;

  double pitch() const { return path.length() / n_rods; }
  /// Centre, velocity and angular velocity of rod k at the current offset.
  void rod_state(int k, Vec3& centre, Vec3& velocity, Vec3& omega) const
  {
    rod_state(current_frame(), k, centre, velocity, omega);
  }
  /// `frame` when Wall::move_to has set it, else computed (the same bits either way).
  ChainPath::Frame current_frame() const { return framed ? frame : path.frame(); }
  void rod_state(const ChainPath::Frame& f, int k, Vec3& centre, Vec3& velocity, Vec3& omega) const;
  /// Fills up to `max_hits` hits (element = rod index) for rods closer than `reach`.
  int closest_all(const Vec3& p, double reach, WallHit* hits, int max_hits) const;
};

/// Triangle mesh with per-vertex positions and velocities in world coordinates.
struct MeshGeometry
{
  std::vector<Vec3> body_vertices;               ///< as read (body frame)
  std::vector<std::array<std::int32_t, 3>> triangles;
  std::vector<Vec3> vertices;                    ///< current world positions
  std::vector<Vec3> vertex_velocities;           ///< current world velocities
  std::vector<Vec3> vertex_forces;               ///< force received from this rank's particles
  bool externally_driven = false;                ///< vertices set by set_vertices(), not by motion

  /// Closest point on triangle `t` to p (Ericson 2005, Real-Time Collision Detection, 5.1.5).
  WallHit closest_on_triangle(const Vec3& p, std::int32_t t) const;
  /// Bounding box of the current vertices (of `vertices`; empty mesh: a point at the origin).
  void bounds(Vec3& lo, Vec3& hi) const;
  /// Whether a sphere (centre x, radius r) overlaps the mesh now: some triangle closer than r.
  /// `lo`, `hi`: bounds() (a box test first, for callers asking for many spheres).
  bool touches(const Vec3& x, double r, const Vec3& lo, const Vec3& hi) const;
};

/// Reads an STL file (ASCII or binary), merging coincident vertices. Throws InputError-style
/// std::invalid_argument naming the file on failure.
MeshGeometry read_stl(const std::string& filename, double scale = 1.0);

using WallGeometry = std::variant<PlaneGeometry, PlateGeometry, CylinderGeometry, BoxGeometry,
                                  MeshGeometry, RodBeltGeometry>;

/// Contact history of one wall: entries sorted by (owner local index, element), rebuilt every
/// step from the previous one (so only touching particles cost memory).
struct WallHistory
{
  int width = 0;
  std::vector<std::uint32_t> owner;
  std::vector<std::int32_t> element;
  std::vector<double> data;

  void clear() { owner.clear(), element.clear(), data.clear(); }
  std::size_t size() const { return owner.size(); }
};

class Wall
{
public:
  Wall(std::string name, WallGeometry geometry, int material, Kinematics motion);

  const std::string& name() const { return name_; }
  int material() const { return material_; }
  const WallGeometry& geometry() const { return geometry_; }
  WallGeometry& geometry() { return geometry_; } ///< the force loop writes mesh vertex forces
  const Kinematics& motion() const { return motion_; }
  bool is_mesh() const { return std::holds_alternative<MeshGeometry>(geometry_); }
  MeshGeometry& mesh() { return std::get<MeshGeometry>(geometry_); }
  const MeshGeometry& mesh() const { return std::get<MeshGeometry>(geometry_); }

  /// Moves the wall to time t (mesh vertices follow the motion unless externally driven).
  void move_to(double t);
  /// False when a sphere of radius r at x certainly cannot touch the wall: x lies farther than r
  /// outside the wall's world bounding box (set by move_to; unbounded for half-space planes and
  /// meshes, which have their own candidate lists). A cheap test before the closest-point query.
  bool may_touch(const Vec3& x, double r) const
  {
    return x.x > bound_lo_.x - r && x.x < bound_hi_.x + r && x.y > bound_lo_.y - r &&
           x.y < bound_hi_.y + r && x.z > bound_lo_.z - r && x.z < bound_hi_.z + r;
  }
  const Pose& pose() const { return pose_; }
  Vec3 velocity_at(const Vec3& xw) const { return motion_.velocity(pose_, xw); }

  /// FEM coupling entry point: sets the world positions and velocities of all mesh vertices
  /// (the mesh then ignores its own motion). Sizes must match the mesh.
  void set_vertices(const std::vector<Vec3>& x, const std::vector<Vec3>& v);
  /// Sums the per-vertex forces over all ranks (collective); returns the global per-vertex forces.
  std::vector<Vec3> reduce_vertex_forces(MPI_Comm comm) const;

  /// Largest displacement of any wall point since the last call to mark_reference() (meshes),
  /// used to decide when the particle–triangle candidate lists must be rebuilt. For a mesh whose
  /// driver states its step bounds (add_vertex_step_bound) an upper bound of it: their sum.
  double max_displacement_since_reference() const;
  void mark_reference();
  /// An externally driven mesh's driver knows how far its vertices moved in this step: `d` [m]
  /// >= max_k |x_k(now) - x_k(previous step)|. Once called, it must be called every step (after
  /// the vertices are set); max_displacement_since_reference() is then the sum of the bounds
  /// since mark_reference() (the triangle inequality), not a scan of every vertex against its
  /// reference. A bound can only make the candidate rebuilds come earlier, never later.
  void add_vertex_step_bound(double d)
  {
    has_step_bound_ = true;
    step_bound_sum_ += d;
  }

  // Sensors: force and torque (about the pose centre) this rank's particles exert on the wall in
  // the last force evaluation, and their sums over all ranks (set by DemSolver::stats() from the
  // exact fixed-point copies below: bitwise the same at any rank count).
  Vec3 force, torque;
  Vec3 total_force, total_torque;
  /// Sensors: the same force as `force`, accumulated per contact in fixed point (units of
  /// 1 / force_fixed_scale N, each contact's force rounded once). Integer sums are associative, so
  /// the sum over ranks is bitwise the same at any rank count and decomposition: the input of
  /// controllers that steer a wall from its force (dem/servo.h), whose motion must not depend on
  /// the partition. Resolution 2^-32 N ~ 2.3e-10 N; range +-2^31 N per wall and rank.
  static constexpr double force_fixed_scale = 4294967296.0; ///< 2^32 [1/N]
  std::array<std::int64_t, 3> force_fixed{};
  /// The torque the same way (units of 1 / force_fixed_scale N m; range +-2^31 N m per wall and
  /// rank): the exact total_torque.
  std::array<std::int64_t, 3> torque_fixed{};

  /// Analytic walls moved from outside every step by changing their geometry (e.g. a servo
  /// plane, dem/servo.h): the velocity of the wall material [m/s], added to that of its motion in
  /// the contact laws. Zero for walls that only follow their Kinematics.
  Vec3 driven_velocity;

  /// Sensors: when set, `touched` lists the owned particles (local indices, ascending) that
  /// touched this wall in the last force evaluation (e.g. tubers hitting an impact plate).
  bool record_touches = false;
  std::vector<std::uint32_t> touched;

  /// False: the wall touches no particle (a carrier of a rod belt's rods, RodBeltGeometry::
  /// carriers); its mesh hits are the rods' contacts handed on.
  bool collides = true;

  /// Meshes (DEM-FEM coupling): when set, `mesh_hits` lists every contact of this rank's owned
  /// particles in the last force evaluation (rod belts with carriers: `triangle` = the rod), in the order of the force loop (ascending particle,
  /// then the wall loop's hit order). Cleared by each force evaluation, capacity kept (no
  /// allocation per contact once warmed up).
  bool record_mesh_hits = false;
  std::vector<MeshHit> mesh_hits;

  WallHistory history, history_next;
  /// Meshes: candidate triangles per owned particle (CSR), rebuilt when needed.
  std::vector<std::uint32_t> cand_start;
  std::vector<std::int32_t> cand_tri;

  /// Bounded primitives (plates, cylinders, outside boxes, rod belts): the owned spheres (local
  /// indices, ascending) that may touch the wall before the next neighbour rebuild, i.e. those
  /// with may_touch(x, r + margin) at the rebuild, where margin bounds every sphere's motion until
  /// then (skin / 2). The force loop visits only these while the wall's bounding box is the one
  /// they were found for; a moved box (a wall in motion) or a changed particle count makes the
  /// loop visit every sphere, as it does for unbounded walls (planes, containers).
  void set_sphere_candidates(const std::vector<Vec3>& x, const std::vector<double>& radius,
                             std::size_t n_owned, double margin);
  /// The list for `n_owned` owned spheres, or nullptr when every sphere must be visited.
  const std::vector<std::uint32_t>* sphere_candidates(std::size_t n_owned) const
  {
    const bool same_box = bound_lo_.x == cand_lo_.x && bound_lo_.y == cand_lo_.y && bound_lo_.z == cand_lo_.z &&
                          bound_hi_.x == cand_hi_.x && bound_hi_.y == cand_hi_.y && bound_hi_.z == cand_hi_.z;
    return cand_sphere_valid_ && same_box && n_owned == cand_n_owned_ ? &cand_sphere_ : nullptr;
  }
  void drop_sphere_candidates() { cand_sphere_valid_ = false; }

private:
  std::string name_;
  WallGeometry geometry_;
  int material_;
  Kinematics motion_;
  Pose pose_;
  Vec3 bound_lo_, bound_hi_; ///< world bounding box of the surface (may_touch)
  bool bounded_ = false;     ///< the box is finite (plates, cylinders, outside boxes, rod belts)
  std::vector<std::uint32_t> cand_sphere_; ///< set_sphere_candidates()
  Vec3 cand_lo_, cand_hi_;                 ///< the bounding box they were found for
  std::size_t cand_n_owned_ = 0;
  bool cand_sphere_valid_ = false;
  void update_bounds();
  std::vector<Vec3> ref_vertices_;
  Pose ref_pose_;
  bool has_step_bound_ = false; ///< add_vertex_step_bound() is used
  double step_bound_sum_ = 0;   ///< sum of its bounds since mark_reference() [m]
  /// A static (Motion type fixed) mesh's vertices are placed once: its pose never changes.
  bool static_mesh_placed_ = false;
  bool static_mesh() const { return motion_.type == Kinematics::Type::fixed && !mesh().externally_driven; }
};
} // namespace tuberflow::dem
