#pragma once
// Runs the settings of a data set spread over MPI sub-communicators.
//
// The communicator is split (MPI_Comm_split, colour = rank mod G) into G groups; the factory
// builds one model per group on the group's communicator; setting i runs on group i mod G (all
// ranks of that group, e.g. a domain-decomposed DEM run); the outputs are then broadcast so that
// every rank holds all of them. The validation algorithms run redundantly and identically on
// every rank, calling the callback collectively; only rank 0 writes files. With G = 1 the model
// runs on (a duplicate of) the whole communicator. Results do not depend on G as long as the
// model's randomness depends on the setting, not on its position in the list.
#include "validate/validation.h"

#include <mpi.h>

namespace tuberflow::validate
{
class DistributedModel
{
public:
  /// groups in [1, size of comm]; throws InputError otherwise, or what the factory throws.
  DistributedModel(const ModelFactory& factory, const std::string& base_prm, MPI_Comm comm,
                   int groups);
  ~DistributedModel();
  DistributedModel(const DistributedModel&) = delete;
  DistributedModel& operator=(const DistributedModel&) = delete;

  /// The model of this rank's group: its built-in candidates, and the base values and value
  /// checks of declared ones.
  const Model& model() const { return model_; }
  /// The distributed callback; valid while this object lives. A failure of the model on any
  /// rank is rethrown on every rank with the message of the lowest failing rank (InputError
  /// stays InputError).
  ModelCallback callback();
  int groups() const { return groups_; }
  /// Model runs (callback calls) so far.
  int runs() const { return runs_; }

private:
  std::vector<ModelOutput> run(const std::vector<Setting>& settings, const Overrides& overrides);

  MPI_Comm comm_ = MPI_COMM_NULL, group_comm_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1, groups_ = 1, group_ = 0;
  Model model_;
  int runs_ = 0;
};

/// Serialisation of outputs for the broadcast (exposed for tests).
std::string serialize(const ModelOutput& o);
ModelOutput deserialize(const std::string& bytes);
} // namespace tuberflow::validate
