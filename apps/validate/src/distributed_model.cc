#include "validate/distributed_model.h"

#include "util/command.h"
#include "util/input_error.h"

#include <functional>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace tuberflow::validate
{
namespace
{
enum ErrorCode : int
{
  ok = 0,
  runtime_failure = 1,
  input_failure = 2,
  interrupted = 3 ///< a model run stopped by a signal (util/command.h RunInterrupted)
};

void put(std::string& b, const void* p, std::size_t n)
{
  b.append(static_cast<const char*>(p), n);
}
void put_u64(std::string& b, std::uint64_t v)
{
  put(b, &v, sizeof v);
}
void put_str(std::string& b, const std::string& s)
{
  put_u64(b, s.size());
  b += s;
}

class Reader
{
public:
  explicit Reader(const std::string& b) : b_(b) {}
  void get(void* p, std::size_t n)
  {
    if (pos_ + n > b_.size())
      throw std::runtime_error("deserialize: truncated model output");
    if (n == 0) // an empty sample list: p is its data(), null, and memcpy's pointers must not be
      return;
    std::memcpy(p, b_.data() + pos_, n);
    pos_ += n;
  }
  std::uint64_t u64()
  {
    std::uint64_t v;
    get(&v, sizeof v);
    return v;
  }
  double real()
  {
    double v;
    get(&v, sizeof v);
    return v;
  }
  std::string str()
  {
    const auto n = u64();
    if (pos_ + n > b_.size())
      throw std::runtime_error("deserialize: truncated model output");
    std::string s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }

private:
  const std::string& b_;
  std::size_t pos_ = 0;
};

void bcast_string(std::string& s, int root, MPI_Comm comm)
{
  unsigned long long n = s.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, root, comm);
  s.resize(n);
  if (n)
    MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, root, comm);
}
} // namespace

std::string serialize(const ModelOutput& o)
{
  std::string b;
  put_u64(b, o.scalars.size());
  for (const auto& [name, s] : o.scalars)
  {
    put_str(b, name);
    put(b, &s.value, sizeof s.value);
    put(b, &s.standard_error, sizeof s.standard_error);
  }
  put_u64(b, o.samples.size());
  for (const auto& [name, list] : o.samples)
  {
    put_str(b, name);
    put_u64(b, list.size());
    put(b, list.data(), list.size() * sizeof(double));
  }
  return b;
}

ModelOutput deserialize(const std::string& bytes)
{
  Reader r(bytes);
  ModelOutput o;
  for (auto n = r.u64(); n > 0; --n)
  {
    const std::string name = r.str();
    ScalarOutput s;
    s.value = r.real();
    s.standard_error = r.real();
    o.scalars[name] = s;
  }
  for (auto n = r.u64(); n > 0; --n)
  {
    const std::string name = r.str();
    std::vector<double>& list = o.samples[name];
    list.resize(r.u64());
    r.get(list.data(), list.size() * sizeof(double));
  }
  return o;
}

/// Collective: runs `work` on every rank; if it threw anywhere, every rank calls `cleanup` and
/// throws the error of the lowest failing rank (InputError for bad input, RunInterrupted for a
/// signal, else apps::CollectiveFailure), so
/// no rank is left waiting in a collective the others never reach.
static void collective_try(MPI_Comm comm, int rank, int size, const std::function<void()>& work,
                           const std::function<void()>& cleanup = {})
{
  int code = ok;
  std::string message;
  try
  {
    work();
  }
  catch (const std::invalid_argument& e)
  {
    code = input_failure, message = e.what();
  }
  catch (const apps::RunInterrupted& e)
  {
    code = interrupted, message = e.what();
  }
  catch (const std::exception& e)
  {
    code = runtime_failure, message = e.what();
  }
  int failing = code != ok ? rank : size, first = size;
  MPI_Allreduce(&failing, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == size)
    return;
  MPI_Bcast(&code, 1, MPI_INT, first, comm);
  bcast_string(message, first, comm);
  if (cleanup)
    cleanup();
  if (code == input_failure)
    throw InputError(message);
  if (code == interrupted)
    throw apps::RunInterrupted(message);
  throw apps::CollectiveFailure(message); // every rank throws it: no abort needed
}

DistributedModel::DistributedModel(const ModelFactory& factory, const std::string& base_prm,
                                   MPI_Comm comm, int groups)
{
  MPI_Comm_rank(comm, &rank_);
  MPI_Comm_size(comm, &size_);
  if (groups < 1 || groups > size_)
    throw InputError("--groups " + std::to_string(groups) + ": must lie in [1, " +
                     std::to_string(size_) + "] (the number of MPI ranks)");
  MPI_Comm_dup(comm, &comm_);
  groups_ = groups;
  group_ = rank_ % groups_;
  MPI_Comm_split(comm_, group_, rank_, &group_comm_);
  // every rank must learn whether any group's factory failed (e.g. a bad .prm)
  collective_try(
      comm_, rank_, size_, [&] { model_ = factory(base_prm, group_comm_); },
      [&] {
        MPI_Comm_free(&group_comm_);
        MPI_Comm_free(&comm_);
      });
}

DistributedModel::~DistributedModel()
{
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalized)
    return;
  if (group_comm_ != MPI_COMM_NULL)
    MPI_Comm_free(&group_comm_);
  if (comm_ != MPI_COMM_NULL)
    MPI_Comm_free(&comm_);
}

ModelCallback DistributedModel::callback()
{
  return [this](const std::vector<Setting>& s, const Overrides& o) { return run(s, o); };
}

std::vector<ModelOutput> DistributedModel::run(const std::vector<Setting>& settings,
                                               const Overrides& overrides)
{
  ++runs_;
  std::vector<Setting> mine;
  for (std::size_t i = static_cast<std::size_t>(group_); i < settings.size();
       i += static_cast<std::size_t>(groups_))
    mine.push_back(settings[i]);
  std::vector<ModelOutput> local;
  collective_try(comm_, rank_, size_, [&] {
    if (!mine.empty())
      local = model_.evaluate(mine, overrides);
    if (local.size() != mine.size())
      throw std::runtime_error("the model returned " + std::to_string(local.size()) +
                               " outputs for " + std::to_string(mine.size()) + " settings");
  });

  std::vector<ModelOutput> all(settings.size());
  if (groups_ == 1 && size_ == 1)
    return local;
  for (std::size_t i = 0; i < settings.size(); ++i)
  {
    // group g's rank 0 is world rank g (colour = rank mod G, ordered by rank)
    const int root = static_cast<int>(i % static_cast<std::size_t>(groups_));
    std::string bytes;
    if (rank_ == root)
      bytes = serialize(local[i / static_cast<std::size_t>(groups_)]);
    bcast_string(bytes, root, comm_);
    all[i] = deserialize(bytes);
  }
  return all;
}
} // namespace tuberflow::validate
