#pragma once
// Extension points of the DEM step: outside code (sensors, servos, externally driven mesh walls,
// the DEM-FEM coupling, output writers) acts on the solver at fixed points of DemSolver::step()
// through observers, instead of writing its own time loop around it.
//
//   step():  half kick + drift (x at t+dt)
//            -> before_wall_update(t+dt)    set wall geometry / vertices / driven velocities
//            -> walls move to t+dt, neighbour lists and ghosts
//            -> forces at t+dt (pairs, bonds, walls, gravity, clump reduction)
//            -> after_forces()              read or add forces (wall loads, coupling impulses)
//            -> second half kick (v at t+dt)
//            -> end_of_step()               sensors, output, stop conditions
//
// after_forces() is also called once at the end of DemSolver::setup() for the forces at the
// initial time of a fresh (not restarted) run, so that an observer that integrates wall forces
// over time (the coupling's impulses, with the velocity-Verlet weights dt/2, dt, ..., dt, dt/2)
// sees every force evaluation the particles see.
//
// Observers are called in the order they were added (DemSolver::add_observer), on every rank;
// hooks may be collective (every rank calls them at the same point of the same step). The order
// is part of the case's definition, so results stay bitwise reproducible at any rank count.
// Observers are not owned by the solver and must outlive it (or be removed first).
#include <vector>

namespace tuberflow::dem
{
class DemSolver;
class StepObserver;

/// The observers of a solver. They are not part of its state: a copy of a solver has none, and
/// assigning one solver's state to another keeps the target's observers (DemSolver's in-memory
/// save/restore, used by the iterated DEM-FEM coupling, copies solvers). Moves move them.
class ObserverList : public std::vector<StepObserver*>
{
public:
  ObserverList() = default;
  ObserverList(const ObserverList&) : std::vector<StepObserver*>() {}
  ObserverList& operator=(const ObserverList&) { return *this; }
  ObserverList(ObserverList&&) = default;
  ObserverList& operator=(ObserverList&&) = default;
  ~ObserverList() = default;
};

class StepObserver
{
public:
  virtual ~StepObserver() = default;

  /// Positions are at t_new = time() + dt (particles drifted), walls still at time(). Set the
  /// geometry of externally moved walls here (Wall::set_vertices, servo planes,
  /// Wall::driven_velocity); the solver then calls Wall::move_to(t_new) for every wall.
  virtual void before_wall_update(DemSolver& solver, double t_new)
  {
    (void)solver, (void)t_new;
  }

  /// All forces of the current time are summed (particles, clumps, walls' force / force_fixed /
  /// vertex forces); velocities are still half a step behind (or at t = 0 after setup()).
  /// Observers may add forces to owned particles and clumps here (they then enter the kick).
  virtual void after_forces(DemSolver& solver) { (void)solver; }

  /// The step is complete: positions, velocities and forces at time().
  virtual void end_of_step(DemSolver& solver) { (void)solver; }
};
} // namespace tuberflow::dem
