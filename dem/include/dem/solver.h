#pragma once
// The DEM time loop: velocity Verlet over owned particles, neighbour-list rebuilds with migration,
// ghost exchange and load balancing, contact forces between particles and with walls.
//
//   step():  half kick + drift -> [observers: before_wall_update] -> move walls -> (rebuild if
//            the skin is exceeded | update ghosts) -> pair forces (contacts + bonds) -> wall
//            forces -> gravity -> [observers: after_forces] -> half kick -> [observers: end_of_step]
//   (dem/step_observer.h: where sensors, servos, externally driven meshes and the coupling act)
//
// Bonds (dem/bonds.h): with SolverParameters::bonds set, every pair's history carries
// bond_slot::count more doubles after the contact law's; form_bonds() bonds the pairs that are
// close enough at that moment. The bond state then lives with the pair exactly like contact
// history: saved as records keyed by (owner gid, partner gid) at every rebuild, migrated with its
// owner, restored into the new list, written to checkpoints. Bonded pairs stay listed up to the
// bond reach beyond contact (neighbor_list.h), and the ghost layer is widened by the same reach.
// Broken bonds whose pair has left the list are kept as "dormant" records (migrating with their
// owner, checkpointed), so that a broken bond is never re-formed unless asked; at the rebuild
// where a partner leaves the run (out of the box, a sink, its clump gone) the records keyed by it
// go (the ids of the particles that left are gathered then, one MPI_Allgatherv, only if any left).
#include "dem/bodies.h"
#include "dem/bonds.h"
#include "dem/contact_law.h"
#include "dem/domain.h"
#include "dem/halo.h"
#include "dem/history.h"
#include "dem/material.h"
#include "dem/neighbor_list.h"
#include "dem/particles.h"
#include "dem/step_observer.h"
#include "dem/walls.h"

#include <mpi.h>

#include <cstdint>
#include <functional>
#include <vector>

namespace tuberflow::dem
{
struct SolverParameters
{
  double time_step = 0;           ///< dt [s] (> 0)
  Vec3 gravity{0, 0, -9.81};      ///< [m/s^2], any direction
  double skin = 1e-3;             ///< Verlet skin [m]
  NormalModel normal_model = NormalModel::hertz;
  RollingModel rolling_model = RollingModel::none;
  ContactOptions contact;         ///< contact.dt is set from time_step
  int balance_interval = 1000;    ///< steps between load-balance checks (0: never)
  double balance_tolerance = 1.1; ///< rebalance when max/mean rank load exceeds this [-]
  enum class BalanceWeight
  {
    particles, ///< every particle costs 1
    contacts   ///< a particle costs 1 + its number of contacts (measured cost of the force loop)
  } balance_weight = BalanceWeight::particles;
  BondParameters bonds; ///< parallel bonds (none unless classes are given)
  /// Sinks: a free sphere whose centre is in one no longer counts for the rebuild criterion and
  /// is removed from the run at the next neighbour-list rebuild (whatever triggers it), counted
  /// per sink (DemSolver::sunk). Each sink is the intersection of half-spaces {x : (x - point) .
  /// normal < 0}: e.g. "fallen through a sieve". Particles that can no longer matter then stop
  /// driving the rebuilds (a falling sphere crosses the skin in a few steps) and costing force
  /// work. Until it leaves, a sunk sphere moves on with stale lists (its contacts may be missed:
  /// place sinks where nothing that matters is touched). It leaves through a non-periodic face of
  /// the box, so a domain periodic in all three directions takes no sinks; every sink needs at
  /// least one half-space with a finite non-zero normal (the constructor checks both).
  struct HalfSpace
  {
    Vec3 point, normal;
  };
  std::vector<std::vector<HalfSpace>> sinks;
};

/// Global diagnostics (collective to compute).
struct SolverStats
{
  std::int64_t particles = 0;      ///< free spheres + clumps (a clump counts once)
  std::int64_t contacts = 0;      ///< particle–particle contacts
  std::int64_t wall_contacts = 0;
  double kinetic_translational = 0; ///< [J]
  double kinetic_rotational = 0;    ///< [J]
  double max_overlap_ratio = 0;     ///< max delta / R_min of any contact [-]
  BondCounts bonds;                 ///< per bond class (empty without bonds)
};

/// In-memory state: a DemSolver is copyable, and a copy is its complete state (particles, clumps,
/// contact and bond histories, neighbour lists, ghosts, decomposition, walls, counters: every
/// member, so state added later is included automatically) without its observers. Save a state
/// with `DemSolver saved(solver)` (or `saved = solver`, which reuses the storage) and restore it
/// with `solver = saved`: the solver keeps its own observers and continues bitwise as it did from
/// the saved step. The copy works on the same communicator (collective use: every rank copies).
/// Used by the iterated DEM-FEM coupling (coupling/coupling_observer.h) to repeat a window.
class DemSolver
{
public:
  DemSolver(MPI_Comm comm, const SolverParameters& params, const DomainParameters& domain,
            MaterialTable materials, std::vector<Wall> walls);

  /// Adds particles (call on every rank with the same list, before setup(); each rank keeps the
  /// ones inside its box). Global ids must be unique.
  void add_particles(const ParticleStore& fresh);

  /// Adds rigid clumps with their member spheres (members: `clump` = the clump's id, `body_offset`
  /// set; ids unique among all spheres). Same list on every rank, before setup().
  void add_clumps(const BodyStore& bodies, const ParticleStore& members);

  /// Collective, before setup() only: the owned free spheres (not clump members) for which
  /// remove(x, r) holds leave the run at setup()'s rebuild, as spheres leaving the box do (their
  /// contacts and bonds with them). Returns how many, over all ranks.
  std::int64_t remove_free_spheres_before_setup(const std::function<bool(const Vec3& x, double r)>& remove);
  /// Decomposes, builds ghosts and lists; computes the forces at t = 0 unless restarted.
  void setup();
  void step();
  /// Collective, between steps: a neighbour-list rebuild now (migration, sinks, ghosts, lists),
  /// the forces kept. A checkpoint is written where a continuation from it rebuilds in setup();
  /// with sinks, whose spheres leave at a rebuild, the run that wrote it must rebuild there too,
  /// or the continuation deletes sunk spheres earlier than it would and is no longer bitwise.
  void rebuild_now() { rebuild(false); }

  /// Adds an observer of the step (dem/step_observer.h), called after those added before it.
  /// Not owned; it must outlive the solver or be removed. Adding the same observer twice throws.
  void add_observer(StepObserver& observer);
  /// Removes an observer (no-op if it was not added).
  void remove_observer(const StepObserver& observer);

  double time() const { return static_cast<double>(step_) * params_.time_step; }
  std::int64_t step_count() const { return step_; }
  const SolverParameters& parameters() const { return params_; }
  const Domain& domain() const { return domain_; }
  const Decomposition& decomposition() const { return dec_; }
  const MaterialTable& materials() const { return materials_; }
  MPI_Comm comm() const { return comm_; }

  ParticleStore& particles() { return p_; }
  const ParticleStore& particles() const { return p_; }
  const BodyStore& bodies() const { return bodies_; }
  /// For sensors, which keep their per-body state in BodyStore::flags; nothing else may change.
  BodyStore& bodies() { return bodies_; }
  std::vector<Wall>& walls() { return walls_; }
  const std::vector<Wall>& walls() const { return walls_; }

  /// Collective. Wall forces are summed over ranks into each wall's force/torque.
  SolverStats stats();
  std::int64_t rebuilds() const { return rebuilds_; }
  /// The step count at the last neighbour-list rebuild (during step() it is the new count).
  std::int64_t last_rebuild_step() const { return last_rebuild_step_; }
  std::int64_t dropped() const { return dropped_; } ///< removed free spheres + clumps
  /// Free spheres removed by the sinks so far, per sink (global; included in dropped()).
  const std::vector<std::int64_t>& sunk() const { return sunk_; }
  std::int64_t rebalances() const { return rebalances_; }
  /// The ghost exchange (its traffic counters and peers, for the scaling benchmarks).
  const Halo& halo() const { return halo_; }
  /// Pairs in this rank's neighbour list (contact candidates).
  std::size_t listed_pairs() const { return nlist_.size(); }

  /// Collective (after setup()): bonds every pair of bondable materials (BondParameters::
  /// class_of) whose centre distance is below BondParameters::formation_distance, skipping pairs
  /// already bonded and, unless `reform_broken`, pairs whose bond broke. Each pair decides from
  /// its own (bitwise rank-independent) geometry, so the same bonds form at any rank count.
  /// New bonds are stress free. Returns the number formed now per class (global).
  std::vector<std::int64_t> form_bonds(bool reform_broken = false);
  /// Decides whether a pair within the formation distance bonds: (gid a, gid b (a < b), bond
  /// class, surface gap [m]). Called once per candidate pair by form_bonds(reform, accept).
  using BondFilter = std::function<bool(std::int64_t, std::int64_t, int, double)>;
  /// form_bonds restricted to the pairs `accept` admits (it must decide from its arguments only,
  /// so that the same bonds form at any rank count).
  std::vector<std::int64_t> form_bonds(bool reform_broken, const BondFilter& accept);
  /// A listed pair, seen by the rank that owns its lower-gid member (local_pairs).
  struct PairGap
  {
    std::int64_t a = 0, b = 0;       ///< global ids, a < b
    int material_a = 0, material_b = 0;
    double R_a = 0, R_b = 0;         ///< radii [m]
    double gap = 0;                  ///< |x_b - x_a| - R_a - R_b [m] (negative: overlap)
  };
  /// The listed pairs with gap < max_gap whose lower-gid member this rank owns (not collective;
  /// pairs beyond contact + skin are listed only if bonded).
  std::vector<PairGap> local_pairs(double max_gap) const;
  /// Collective: formed, intact and broken bonds per class.
  BondCounts bond_counts() const;
  /// The bonds (intact and broken-in-range) whose lower-gid member this rank owns.
  std::vector<BondView> local_bonds() const;
  /// Doubles of state per pair (contact law + bond slots).
  int history_width() const { return nlist_.history_width; }
  /// Doubles of state per wall contact (the contact law's history).
  int wall_history_width() const { return contact_width_; }

  // Checkpoint support (see output.h): the complete state that a continuation needs.
  void collect_history(HistoryRecords& pairs, HistoryRecords& walls) const;
  void restore(std::int64_t step, std::int64_t dropped, ParticleStore owned, BodyStore bodies,
               HistoryRecords pairs, HistoryRecords walls);
  /// Global bond counters of a checkpoint (formed, broken per class).
  void restore_bond_counters(const std::vector<std::int64_t>& formed,
                             const std::vector<std::int64_t>& broken);
  /// Dormant broken-bond records on this rank (broken bonds whose pair is not listed; pruned when
  /// the partner leaves the run).
  std::size_t dormant_bond_records() const { return dormant_.size(); }
  /// Removed spheres per sink of a checkpoint (global totals).
  void restore_sunk(const std::vector<std::int64_t>& sunk);

private:
  /// `bond_formation`: list every pair within the bond reach (form_bonds()).
  void rebuild(bool force_balance, bool bond_formation = false);
  // the phases of rebuild()
  void balance_load(bool force_balance);
  void remove_sunk();
  /// Migrates particles and their history records; returns the ids of the particles that left
  /// the run (with bonds: gathered from all ranks and sorted, since they are the partners of
  /// dormant records anywhere).
  std::vector<GlobalId> migrate(HistoryRecords& pairs, HistoryRecords& wrec);
  /// The neighbour list over the owned particles and ghosts, histories restored (with bonds:
  /// the dormant records kept, those of partners in `gone` dropped).
  void build_pair_list(HistoryRecords& pairs, bool bond_formation, const std::vector<GlobalId>& gone);
  void restore_wall_histories(const HistoryRecords& wrec);
  /// Moves clumps to their owners; returns how many left the domain (removed).
  std::int64_t migrate_clumps(std::vector<int>& member_dest);
  void link_members();
  void place_members(bool positions);
  void build_mesh_candidates(Wall& w);
  /// Whether a neighbour rebuild is due this step (collective: an all-reduce of the criterion).
  bool rebuild_due();
  void compute_forces();
  /// Compliant rod belts (RodBeltGeometry::carriers): each rod's offset and velocity from its
  /// carrier's displacement at the rod's station (dem/src/rod_carriers.cc), after the walls move.
  void carry_rods();
  /// Their rods' contact forces, recorded as the belt's mesh hits, handed to the carriers.
  void hand_rod_hits_to_carriers();
  double ghost_cutoff();
  void notify_after_forces();

  MPI_Comm comm_;
  int rank_ = 0, n_ranks_ = 1;
  SolverParameters params_;
  Domain domain_;
  Decomposition dec_;
  MaterialTable materials_;
  ContactModel model_;
  std::vector<Wall> walls_;
  ParticleStore p_;
  BodyStore bodies_;
  std::vector<std::int32_t> body_of_; ///< per owned sphere: local index of its clump, -1 if free
  std::vector<Vec3> body_omega_;      ///< scratch: angular velocity per clump
  /// Per owned clump member: q r_i of its clump, from the last place_members(true); valid until
  /// the owned particles are reordered (rebuild, link_members), so that the velocity pass after
  /// the second half kick (q unchanged) does not rotate every offset again.
  std::vector<Vec3> member_arm_;
  bool member_arm_valid_ = false;
  Halo halo_;
  NeighborList nlist_;
  std::vector<Vec3> x_ref_;
  /// Scratch of build_mesh_candidates(): a mesh's triangles binned on a uniform grid, compressed
  /// rows (start per cell, triangle indices; cursor for the fill), reused between calls.
  /// A mesh wall's triangles binned on a uniform grid over its reach-expanded bounding box
  /// (build_mesh_candidates): per cell the triangles whose reach-expanded boxes touch it.
  struct MeshBins
  {
    std::vector<std::uint32_t> start, cursor;
    std::vector<std::int32_t> tri;
    std::vector<Vec3> tri_lo, tri_hi; ///< each triangle's bounding box now (not expanded)
    std::vector<Vec3> vertices;       ///< a moving mesh's vertices at binning
    Box box;                          ///< the grid's box (mesh box + reach + margin)
    int dims[3] = {1, 1, 1};
    double h[3] = {1, 1, 1};
    double reach = -1; ///< the reach they were binned for; < 0: not binned
    double margin = 0; ///< how far a vertex may move before they must be binned again [m]
  };
  /// The triangles' bounding boxes into bins.tri_lo, tri_hi.
  static void triangle_boxes(const MeshGeometry& m, MeshBins& bins);
  /// Bins `m` for `reach` and `margin` into `bins` (storage kept between calls).
  static void bin_mesh(const MeshGeometry& m, double reach, double margin, MeshBins& bins);
  /// Whether `bins` still hold for mesh wall `w` and `reach` (no vertex moved beyond the margin).
  static bool bins_valid(const Wall& w, double reach, const MeshBins& bins);
  std::vector<MeshBins> mesh_bins_; ///< per wall (meshes only); a static mesh keeps its bins
  std::vector<std::uint16_t> contacts_of_; ///< per owned particle, for cost-weighted balancing
  HistoryRecords pending_pairs_, pending_walls_;
  ObserverList observers_; ///< in the order added (fixed: part of the case); not copied
  std::int64_t step_ = 0, rebuilds_ = 0, last_rebuild_step_ = -1, dropped_ = 0, rebalances_ = 0, last_balance_ = 0;
  std::vector<std::int64_t> sunk_; ///< per sink, global (SolverParameters::sinks)
  /// Index of the sink holding x, or -1.
  int sink_of(const Vec3& x) const;
  bool restarted_ = false, set_up_ = false;
  // local tallies of the last force evaluation
  std::int64_t local_contacts_ = 0, local_wall_contacts_ = 0;
  double local_max_overlap_ratio_ = 0;
  // bonds
  int contact_width_ = 0;   ///< contact law's history doubles (a wall contact's state)
  int bond_slot0_ = -1;     ///< first bond slot in a pair's history (-1: no bonds)
  double bond_reach_ = 0;   ///< extra list/ghost reach of bonded pairs [m] (set by ghost_cutoff)
  std::vector<std::int64_t> bonds_formed_; ///< global totals per class
  std::vector<std::int64_t> bonds_broken_; ///< break events counted on this rank (+ restored totals on rank 0)
  HistoryRecords dormant_;  ///< broken bonds of owned particles whose pair is not listed
};
} // namespace tuberflow::dem
