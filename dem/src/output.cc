#include "dem/output.h"

#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <numeric>
#include <stdexcept>
#include <sys/stat.h>
#include <sys/statvfs.h>

namespace tuberflow::dem
{
void commit_file(const std::string& filename)
{
  if (std::rename((filename + ".part").c_str(), filename.c_str()) != 0)
    throw std::runtime_error("cannot rename " + filename + ".part to " + filename);
}

namespace
{
/// Collective writer of row-distributed 2D datasets (each rank contributes `rows` rows).
class H5Out
{
public:
  H5Out(const std::string& filename, MPI_Comm comm) : comm_(comm), filename_(filename)
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // errors are checked and reported here
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL);
    file_ = H5Fcreate(filename.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    H5Pclose(fapl);
    if (any(file_ < 0))
      failed("cannot create");
  }
  ~H5Out()
  {
    if (file_ >= 0)
      H5Fclose(file_);
  }
  /// Closes the file (writing what HDF5 still buffers); throws if that fails (a full disk).
  void close()
  {
    const herr_t err = H5Fclose(file_);
    file_ = -1;
    if (any(err < 0))
      failed("cannot complete");
  }

  template <class T>
  void write(const char* name, const T* data, std::size_t rows, int cols, hid_t type)
  {
    unsigned long long local = rows, offset = 0, total = 0;
    MPI_Exscan(&local, &offset, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm_);
    int rank;
    MPI_Comm_rank(comm_, &rank);
    if (rank == 0)
      offset = 0;
    MPI_Allreduce(&local, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm_);
    const hsize_t gdims[2] = {total, static_cast<hsize_t>(cols)};
    const hsize_t ldims[2] = {local, static_cast<hsize_t>(cols)};
    const hsize_t start[2] = {offset, 0};
    hid_t fspace = H5Screate_simple(2, gdims, nullptr);
    hid_t dset = H5Dcreate2(file_, name, type, fspace, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    hid_t mspace = H5Screate_simple(2, ldims, nullptr);
    if (local > 0)
      H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, ldims, nullptr);
    else
    {
      H5Sselect_none(fspace);
      H5Sselect_none(mspace);
    }
    hid_t xfer = H5Pcreate(H5P_DATASET_XFER);
    H5Pset_dxpl_mpio(xfer, H5FD_MPIO_COLLECTIVE);
    static const double dummy = 0; // HDF5 rejects a null buffer even for an empty selection
    const herr_t err = total == 0 ? 0 : H5Dwrite(dset, type, mspace, fspace, xfer, data ? static_cast<const void*>(data) : &dummy);
    H5Pclose(xfer), H5Sclose(mspace), H5Dclose(dset), H5Sclose(fspace);
    if (any(err < 0))
      failed((std::string("cannot write dataset ") + name + " of").c_str());
  }

  void group(const char* name) { H5Gclose(H5Gcreate2(file_, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)); }
  void attribute(const char* name, double value) { attr(name, &value, H5T_NATIVE_DOUBLE); }
  void attribute(const char* name, long long value) { attr(name, &value, H5T_NATIVE_LLONG); }

private:
  void attr(const char* name, const void* value, hid_t type)
  {
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(file_, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, type, value);
    H5Aclose(a), H5Sclose(space);
  }
  /// Collective: whether any rank failed. A write error (a full disk) is thrown on every rank
  /// together; one rank alone would leave the others waiting in the next collective HDF5 call.
  bool any(bool failed_here) const
  {
    int f = failed_here, g = 0;
    MPI_Allreduce(&f, &g, 1, MPI_INT, MPI_MAX, comm_);
    return g != 0;
  }
  /// The error of a write. HDF5 keeps no errno worth showing (it was ENOENT after a full disk),
  /// so a nearly full file system is named as the likely reason.
  [[noreturn]] void failed(const char* what) const
  {
    const std::size_t slash = filename_.rfind('/');
    const std::string dir = slash == std::string::npos ? "." : filename_.substr(0, slash + 1);
    struct statvfs fs;
    std::string why;
    constexpr unsigned long long nearly_full = 1ull << 20; // [B]
    if (statvfs(dir.c_str(), &fs) == 0 && fs.f_bavail * fs.f_frsize < nearly_full)
      why = ": no space left on the device (" + std::to_string(fs.f_bavail * fs.f_frsize) + " bytes free)";
    throw std::runtime_error(std::string(what) + " " + filename_ + why);
  }
  MPI_Comm comm_;
  std::string filename_;
  hid_t file_;
};

/// Serial reader (every rank reads what it needs). A missing, truncated or corrupt file throws
/// std::invalid_argument naming the file and what could not be read (never a crash, and no HDF5
/// error stack on the terminal).
class H5In
{
public:
  explicit H5In(const std::string& filename) : filename_(filename)
  {
    struct stat st;
    if (stat(filename.c_str(), &st) != 0)
      throw std::invalid_argument("checkpoint file '" + filename + "' does not exist");
    file_size_ = static_cast<unsigned long long>(st.st_size);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // errors are checked and reported here
    file_ = H5Fopen(filename.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file_ < 0)
      throw std::invalid_argument("'" + filename + "' is not an HDF5 file (or it is truncated)");
  }
  ~H5In() { H5Fclose(file_); }
  H5In(const H5In&) = delete;
  H5In& operator=(const H5In&) = delete;

  template <class T>
  std::vector<T> read(const char* name, hid_t type, int& cols)
  {
    if (!has(name))
      throw std::invalid_argument("checkpoint '" + filename_ + "' lacks dataset " + name);
    hid_t dset = H5Dopen2(file_, name, H5P_DEFAULT);
    if (dset < 0)
      corrupt(name);
    hid_t space = H5Dget_space(dset);
    hsize_t dims[2] = {0, 1};
    const int rank = space < 0 ? -1 : H5Sget_simple_extent_ndims(space);
    // A dataset cannot hold more values than the file has bytes (no compression is used).
    if (rank < 1 || rank > 2 || H5Sget_simple_extent_dims(space, dims, nullptr) < 0 ||
        dims[1] > 64 || dims[0] > file_size_ / sizeof(T) / std::max<hsize_t>(1, dims[1]))
    {
      H5Sclose(space), H5Dclose(dset);
      corrupt(name);
    }
    // ... and its element type must be a plain number (a corrupt type can make HDF5 convert
    // through a buffer of any size).
    const hid_t ftype = H5Dget_type(dset);
    const bool number = ftype >= 0 && (H5Tget_class(ftype) == H5T_INTEGER || H5Tget_class(ftype) == H5T_FLOAT) &&
                        H5Tget_size(ftype) <= 8;
    if (ftype >= 0)
      H5Tclose(ftype);
    // The stored bytes must lie in the file and be what the shape needs (HDF5 1.10 copies
    // through unchecked buffers otherwise: a changed size field crashed it inside H5Dread).
    const unsigned long long stored = H5Dget_storage_size(dset), offset = H5Dget_offset(dset);
    const unsigned long long needed = dims[0] * (rank == 2 ? dims[1] : 1) * sizeof(T);
    const bool in_file = stored <= file_size_ && (offset == HADDR_UNDEF || offset + stored <= file_size_) &&
                         (offset == HADDR_UNDEF || stored == needed);
    if (!number || !in_file)
    {
      H5Sclose(space), H5Dclose(dset);
      corrupt(name);
    }
    if (rank == 1)
      dims[1] = 1;
    cols = static_cast<int>(dims[1]);
    std::vector<T> out(dims[0] * dims[1]);
    const herr_t err = out.empty() ? 0 : H5Dread(dset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
    H5Sclose(space), H5Dclose(dset);
    if (err < 0)
      corrupt(name);
    return out;
  }
  double attribute_double(const char* name)
  {
    double v = 0;
    attr(name, H5T_NATIVE_DOUBLE, &v);
    return v;
  }
  bool has(const char* name) const { return H5Lexists(file_, name, H5P_DEFAULT) > 0; }
  long long attribute_ll(const char* name)
  {
    long long v = 0;
    attr(name, H5T_NATIVE_LLONG, &v);
    return v;
  }

private:
  [[noreturn]] void corrupt(const char* name) const
  {
    throw std::invalid_argument("checkpoint '" + filename_ + "': dataset " + name +
                                " cannot be read (the file is truncated or corrupt)");
  }
  void attr(const char* name, hid_t type, void* value) const
  {
    const hid_t a = H5Aexists(file_, name) > 0 ? H5Aopen(file_, name, H5P_DEFAULT) : -1;
    const herr_t err = a < 0 ? -1 : H5Aread(a, type, value);
    if (a >= 0)
      H5Aclose(a);
    if (err < 0)
      throw std::invalid_argument("checkpoint '" + filename_ + "' lacks attribute " + name +
                                  " or cannot read it (the file is truncated, corrupt or not a checkpoint)");
  }
  std::string filename_;
  unsigned long long file_size_ = 0;
  hid_t file_;
};

void barrier_and_commit(const std::string& filename, MPI_Comm comm)
{
  MPI_Barrier(comm);
  int rank;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0)
    commit_file(filename);
  MPI_Barrier(comm);
}

const double* flat(const std::vector<Vec3>& v) { return reinterpret_cast<const double*>(v.data()); }
} // namespace

void write_snapshot(const DemSolver& s, const std::string& filename)
{
  const ParticleStore& p = s.particles();
  const std::size_t n = p.n_owned;
  {
    H5Out out(filename + ".part", s.comm());
    out.write("position", flat(p.x), n, 3, H5T_NATIVE_DOUBLE);
    out.write("velocity", flat(p.v), n, 3, H5T_NATIVE_DOUBLE);
    out.write("angular_velocity", flat(p.w), n, 3, H5T_NATIVE_DOUBLE);
    out.write("radius", p.radius.data(), n, 1, H5T_NATIVE_DOUBLE);
    out.write("id", p.gid.data(), n, 1, H5T_NATIVE_INT64);
    out.write("material", p.material.data(), n, 1, H5T_NATIVE_INT);
    out.attribute("time", s.time());
    out.attribute("step", static_cast<long long>(s.step_count()));
    out.close();
  }
  barrier_and_commit(filename, s.comm());
}

void XdmfIndex::add(double time, const std::string& h5, long n)
{
  entries_.push_back({time, h5, n});
}

void XdmfIndex::write() const
{
  {
    std::ofstream x(filename_ + ".part");
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
         "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const auto& e : entries_)
    {
      // The shortest text that reads back as the same double (a restart continuing the index
      // tells the snapshots before it apart by their times).
      char t[32];
      *std::to_chars(t, t + sizeof t - 1, e.time).ptr = '\0';
      x << "   <Grid Name=\"t\" GridType=\"Uniform\">\n    <Time Value=\"" << t << "\"/>\n"
        << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << e.n << "\"/>\n"
        << "    <Geometry GeometryType=\"XYZ\"><DataItem Dimensions=\"" << e.n
        << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << e.file
        << ":/position</DataItem></Geometry>\n";
      const char* vec[][2] = {{"velocity", "velocity"}, {"angular_velocity", "angular_velocity"}};
      for (const auto& a : vec)
        x << "    <Attribute Name=\"" << a[0] << "\" AttributeType=\"Vector\" Center=\"Node\"><DataItem Dimensions=\""
          << e.n << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << e.file << ":/" << a[1]
          << "</DataItem></Attribute>\n";
      x << "    <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\"><DataItem Dimensions=\""
        << e.n << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << e.file
        << ":/radius</DataItem></Attribute>\n"
        << "    <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\"><DataItem Dimensions=\""
        << e.n << "\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" << e.file
        << ":/id</DataItem></Attribute>\n"
        << "    <Attribute Name=\"material\" AttributeType=\"Scalar\" Center=\"Node\"><DataItem Dimensions=\""
        << e.n << "\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">" << e.file
        << ":/material</DataItem></Attribute>\n   </Grid>\n";
    }
    x << "  </Grid>\n </Domain>\n</Xdmf>\n";
    x.close();
    if (!x)
      throw std::runtime_error("cannot write " + filename_ + ".part: " + std::strerror(errno));
  }
  commit_file(filename_);
}

void write_checkpoint(const DemSolver& s, const std::string& filename,
                      const std::vector<CheckpointTable>& extra)
{
  const ParticleStore& p = s.particles();
  const std::size_t n = p.n_owned;
  HistoryRecords pairs, walls;
  s.collect_history(pairs, walls);
  // Global bond counters per class (formed, broken), one row per class, written by rank 0.
  const BondCounts bonds = s.bond_counts();
  int rank = 0;
  MPI_Comm_rank(s.comm(), &rank);
  std::vector<long long> bond_counters;
  for (std::size_t c = 0; c < bonds.formed.size(); ++c)
    bond_counters.push_back(bonds.formed[c]), bond_counters.push_back(bonds.broken[c]);
  {
    H5Out out(filename + ".part", s.comm());
    out.write("id", p.gid.data(), n, 1, H5T_NATIVE_INT64);
    out.write("material", p.material.data(), n, 1, H5T_NATIVE_INT);
    out.write("radius", p.radius.data(), n, 1, H5T_NATIVE_DOUBLE);
    out.write("mass", p.mass.data(), n, 1, H5T_NATIVE_DOUBLE);
    out.write("inv_mass", p.inv_mass.data(), n, 1, H5T_NATIVE_DOUBLE);
    out.write("inv_inertia", p.inv_inertia.data(), n, 1, H5T_NATIVE_DOUBLE);
    out.write("position", flat(p.x), n, 3, H5T_NATIVE_DOUBLE);
    out.write("velocity", flat(p.v), n, 3, H5T_NATIVE_DOUBLE);
    out.write("angular_velocity", flat(p.w), n, 3, H5T_NATIVE_DOUBLE);
    out.write("force", flat(p.f), n, 3, H5T_NATIVE_DOUBLE);
    out.write("torque", flat(p.t), n, 3, H5T_NATIVE_DOUBLE);
    out.write("clump", p.clump.data(), n, 1, H5T_NATIVE_INT64);
    out.write("body_offset", flat(p.body_offset), n, 3, H5T_NATIVE_DOUBLE);
    const BodyStore& b = s.bodies();
    const std::size_t nb = b.size();
    std::vector<double> bq(4 * nb);
    for (std::size_t k = 0; k < nb; ++k)
      bq[4 * k] = b.q[k].w, bq[4 * k + 1] = b.q[k].x, bq[4 * k + 2] = b.q[k].y, bq[4 * k + 3] = b.q[k].z;
    out.write("body_id", b.gid.data(), nb, 1, H5T_NATIVE_INT64);
    out.write("body_mass", b.mass.data(), nb, 1, H5T_NATIVE_DOUBLE);
    out.write("body_inertia", flat(b.inertia), nb, 3, H5T_NATIVE_DOUBLE);
    out.write("body_position", flat(b.X), nb, 3, H5T_NATIVE_DOUBLE);
    out.write("body_velocity", flat(b.V), nb, 3, H5T_NATIVE_DOUBLE);
    out.write("body_orientation", bq.data(), nb, 4, H5T_NATIVE_DOUBLE);
    out.write("body_angular_momentum", flat(b.L), nb, 3, H5T_NATIVE_DOUBLE);
    out.write("body_force", flat(b.F), nb, 3, H5T_NATIVE_DOUBLE);
    out.write("body_torque", flat(b.T), nb, 3, H5T_NATIVE_DOUBLE);
    out.write("body_flags", b.flags.data(), nb, 1, H5T_NATIVE_UINT32);
    const int W = std::max(1, pairs.width);
    out.write("pair_owner", pairs.owner.data(), pairs.size(), 1, H5T_NATIVE_INT64);
    out.write("pair_key", pairs.key.data(), pairs.size(), 1, H5T_NATIVE_INT64);
    out.write("pair_data", pairs.data.data(), pairs.size(), W, H5T_NATIVE_DOUBLE);
    out.write("wall_owner", walls.owner.data(), walls.size(), 1, H5T_NATIVE_INT64);
    out.write("wall_key", walls.key.data(), walls.size(), 1, H5T_NATIVE_INT64);
    out.write("wall_data", walls.data.data(), walls.size(), std::max(1, walls.width), H5T_NATIVE_DOUBLE);
    out.attribute("step", static_cast<long long>(s.step_count()));
    out.attribute("time", s.time());
    out.attribute("time_step", s.parameters().time_step);
    out.attribute("dropped", static_cast<long long>(s.dropped()));
    out.write("bond_counters", bond_counters.data(), rank == 0 ? bonds.formed.size() : 0, 2, H5T_NATIVE_LLONG);
    out.attribute("history_width", static_cast<long long>(pairs.width));
    const std::vector<std::int64_t>& sunk = s.sunk();
    out.write("sunk", sunk.data(), rank == 0 ? sunk.size() : 0, 1, H5T_NATIVE_INT64);
    if (!extra.empty())
      out.group("state");
    for (const CheckpointTable& t : extra)
      out.write(("state/" + t.name).c_str(), t.rows.data(), t.rows.size() / std::max(1, t.cols),
                std::max(1, t.cols), H5T_NATIVE_DOUBLE);
    out.close();
  }
  barrier_and_commit(filename, s.comm());
}

namespace
{
/// The per-particle and per-clump datasets of a checkpoint as read (row-major, 3 or 4 values
/// per row for vectors and quaternions).
struct CheckpointData
{
  std::vector<long long> id, clump, b_id;
  std::vector<int> mat;
  std::vector<double> radius, mass, inv_mass, inv_inertia, x, v, w, f, t, offset;
  std::vector<double> b_mass, b_I, b_X, b_V, b_q, b_L, b_F, b_T;
  std::vector<std::uint32_t> b_flags;
};

CheckpointData read_data(H5In& in)
{
  CheckpointData d;
  int c = 0;
  d.id = in.read<long long>("id", H5T_NATIVE_LLONG, c);
  d.mat = in.read<int>("material", H5T_NATIVE_INT, c);
  d.radius = in.read<double>("radius", H5T_NATIVE_DOUBLE, c);
  d.mass = in.read<double>("mass", H5T_NATIVE_DOUBLE, c);
  d.inv_mass = in.read<double>("inv_mass", H5T_NATIVE_DOUBLE, c);
  d.inv_inertia = in.read<double>("inv_inertia", H5T_NATIVE_DOUBLE, c);
  d.x = in.read<double>("position", H5T_NATIVE_DOUBLE, c);
  d.v = in.read<double>("velocity", H5T_NATIVE_DOUBLE, c);
  d.w = in.read<double>("angular_velocity", H5T_NATIVE_DOUBLE, c);
  d.f = in.read<double>("force", H5T_NATIVE_DOUBLE, c);
  d.t = in.read<double>("torque", H5T_NATIVE_DOUBLE, c);
  d.clump = in.read<long long>("clump", H5T_NATIVE_LLONG, c);
  d.offset = in.read<double>("body_offset", H5T_NATIVE_DOUBLE, c);
  d.b_id = in.read<long long>("body_id", H5T_NATIVE_LLONG, c);
  d.b_mass = in.read<double>("body_mass", H5T_NATIVE_DOUBLE, c);
  d.b_I = in.read<double>("body_inertia", H5T_NATIVE_DOUBLE, c);
  d.b_X = in.read<double>("body_position", H5T_NATIVE_DOUBLE, c);
  d.b_V = in.read<double>("body_velocity", H5T_NATIVE_DOUBLE, c);
  d.b_q = in.read<double>("body_orientation", H5T_NATIVE_DOUBLE, c);
  d.b_L = in.read<double>("body_angular_momentum", H5T_NATIVE_DOUBLE, c);
  d.b_F = in.read<double>("body_force", H5T_NATIVE_DOUBLE, c);
  d.b_T = in.read<double>("body_torque", H5T_NATIVE_DOUBLE, c);
  d.b_flags = in.read<std::uint32_t>("body_flags", H5T_NATIVE_UINT32, c);
  return d;
}

/// Throws unless each named dataset holds n x cols values.
void check_rows(const std::string& filename, std::size_t n, int cols,
                std::initializer_list<std::pair<const char*, std::size_t>> sets)
{
  for (const auto& [name, size] : sets)
    if (size != n * static_cast<std::size_t>(cols))
      throw std::invalid_argument("checkpoint '" + filename + "': dataset " + name + " holds " +
                                  std::to_string(size) + " values, " + std::to_string(n) + " x " +
                                  std::to_string(cols) + " expected (the file is corrupt)");
}

/// A corrupt file may hold datasets of inconsistent lengths: checked before any is indexed.
void check_lengths(const CheckpointData& d, const std::string& filename)
{
  const std::size_t np = d.id.size(), nb = d.b_id.size();
  check_rows(filename, np, 1, {{"material", d.mat.size()}, {"radius", d.radius.size()}, {"mass", d.mass.size()},
               {"inv_mass", d.inv_mass.size()}, {"inv_inertia", d.inv_inertia.size()}, {"clump", d.clump.size()}});
  check_rows(filename, np, 3, {{"position", d.x.size()}, {"velocity", d.v.size()}, {"angular_velocity", d.w.size()},
               {"force", d.f.size()}, {"torque", d.t.size()}, {"body_offset", d.offset.size()}});
  check_rows(filename, nb, 1, {{"body_mass", d.b_mass.size()}, {"body_flags", d.b_flags.size()}});
  check_rows(filename, nb, 3, {{"body_inertia", d.b_I.size()}, {"body_position", d.b_X.size()}, {"body_velocity", d.b_V.size()},
               {"body_angular_momentum", d.b_L.size()}, {"body_force", d.b_F.size()}, {"body_torque", d.b_T.size()}});
  check_rows(filename, nb, 4, {{"body_orientation", d.b_q.size()}});
}

/// Values no run can have (a changed byte); every rank checks all, so all throw alike. Positions
/// must lie within a box length of the domain (a run's are, up to a skin; Domain::wrap and the
/// cell lists assume it).
void check_values(const CheckpointData& d, const std::string& filename, const Box& box)
{
  const std::size_t np = d.id.size(), nb = d.b_id.size();
  auto values = [&](const char* what, long long gid, std::initializer_list<double> positive,
                    std::initializer_list<double> finite) {
    bool ok = true;
    for (const double a : positive)
      ok = ok && std::isfinite(a) && a > 0;
    for (const double a : finite)
      ok = ok && std::isfinite(a);
    if (!ok)
      throw std::invalid_argument("checkpoint '" + filename + "': " + what + " " + std::to_string(gid) +
                                  " has a non-finite, or a non-positive size or mass (the file is corrupt)");
  };
  for (std::size_t i = 0; i < np; ++i)
    values("particle", d.id[i], {d.radius[i], d.mass[i]},
           {d.inv_mass[i], d.inv_inertia[i], d.x[3 * i], d.x[3 * i + 1], d.x[3 * i + 2], d.v[3 * i], d.v[3 * i + 1],
            d.v[3 * i + 2], d.w[3 * i], d.w[3 * i + 1], d.w[3 * i + 2], d.f[3 * i], d.f[3 * i + 1], d.f[3 * i + 2],
            d.t[3 * i], d.t[3 * i + 1], d.t[3 * i + 2], d.offset[3 * i], d.offset[3 * i + 1], d.offset[3 * i + 2]});
  for (std::size_t k = 0; k < nb; ++k)
    values("clump", d.b_id[k], {d.b_mass[k]},
           {d.b_I[3 * k], d.b_I[3 * k + 1], d.b_I[3 * k + 2], d.b_X[3 * k], d.b_X[3 * k + 1], d.b_X[3 * k + 2],
            d.b_V[3 * k], d.b_V[3 * k + 1], d.b_V[3 * k + 2], d.b_q[4 * k], d.b_q[4 * k + 1], d.b_q[4 * k + 2],
            d.b_q[4 * k + 3], d.b_L[3 * k], d.b_L[3 * k + 1], d.b_L[3 * k + 2], d.b_F[3 * k], d.b_F[3 * k + 1],
            d.b_F[3 * k + 2], d.b_T[3 * k], d.b_T[3 * k + 1], d.b_T[3 * k + 2]});
  auto near_box = [&](const char* what, long long gid, const double* X) {
    for (int a = 0; a < 3; ++a)
    {
      const double L = box.hi[a] - box.lo[a];
      if (!(X[a] >= box.lo[a] - L && X[a] <= box.hi[a] + L))
        throw std::invalid_argument("checkpoint '" + filename + "': " + what + " " + std::to_string(gid) +
                                    " lies far outside the domain (the file is corrupt or of another case)");
    }
  };
  for (std::size_t i = 0; i < np; ++i)
    near_box("particle", d.id[i], &d.x[3 * i]);
  for (std::size_t k = 0; k < nb; ++k)
    near_box("clump", d.b_id[k], &d.b_X[3 * k]);
}

/// The history records (pairs or walls: datasets PREFIX_owner, _key, _data) of the particles
/// this rank keeps (`kept`, sorted).
HistoryRecords owned_records(H5In& in, const std::string& filename, const std::string& prefix,
                             int record_width, const std::vector<GlobalId>& kept)
{
  const std::string owner = prefix + "_owner", key = prefix + "_key", data = prefix + "_data";
  HistoryRecords r;
  r.width = record_width;
  int cc = 0, cw = 0;
  const auto o = in.read<long long>(owner.c_str(), H5T_NATIVE_LLONG, cc);
  const auto k = in.read<long long>(key.c_str(), H5T_NATIVE_LLONG, cc);
  const auto d = in.read<double>(data.c_str(), H5T_NATIVE_DOUBLE, cw);
  check_rows(filename, o.size(), 1, {{key.c_str(), k.size()}});
  check_rows(filename, o.size(), cw, {{data.c_str(), d.size()}});
  if (!o.empty() && cw < record_width)
    throw std::invalid_argument("checkpoint '" + filename + "': dataset " + data + " has " +
                                std::to_string(cw) + " columns, " + std::to_string(record_width) + " expected");
  for (std::size_t i = 0; i < o.size(); ++i)
    if (std::binary_search(kept.begin(), kept.end(), static_cast<GlobalId>(o[i])))
      r.push_back(o[i], k[i], d.data() + i * cw);
  return r;
}

/// The global counters: bonds formed and broken per class, removed spheres per sink (a
/// continuation only).
void restore_counters(DemSolver& s, H5In& in, const ImportOptions& options)
{
  int c = 0;
  if (s.parameters().bonds.enabled())
  {
    std::vector<std::int64_t> formed, broken;
    if (in.has("bond_counters"))
    {
      const auto bc = in.read<long long>("bond_counters", H5T_NATIVE_LLONG, c);
      for (std::size_t k = 0; k + 1 < bc.size(); k += 2)
        formed.push_back(bc[k]), broken.push_back(bc[k + 1]);
    }
    s.restore_bond_counters(formed, broken);
  }
  if (!options.reset_time && in.has("sunk"))
  {
    const auto sunk = in.read<long long>("sunk", H5T_NATIVE_LLONG, c);
    s.restore_sunk(std::vector<std::int64_t>(sunk.begin(), sunk.end()));
  }
}

} // namespace

void read_checkpoint(DemSolver& s, const std::string& filename)
{
  ImportOptions continuation;
  continuation.reset_time = false;
  continuation.drop_wall_history = false;
  continuation.check_time_step = true;
  read_checkpoint(s, filename, continuation);
}

void read_checkpoint(DemSolver& s, const std::string& filename, const ImportOptions& options)
{
  H5In in(filename);
  const CheckpointData cp = read_data(in);
  check_lengths(cp, filename);
  const long long width = in.attribute_ll("history_width");
  if (width != s.history_width())
    throw std::invalid_argument("checkpoint '" + filename + "' holds " + std::to_string(width) +
                                " history values per contact, the input's contact model and bonds need " +
                                std::to_string(s.history_width()) +
                                " (Contact model or Bonds/enable differ from the run that wrote it)");
  check_values(cp, filename, s.domain().box());
  const long long step = in.attribute_ll("step"), dropped = in.attribute_ll("dropped");
  if (step < 0 || dropped < 0 || static_cast<double>(step) > 1e15)
    throw std::invalid_argument("checkpoint '" + filename + "': step " + std::to_string(step) + " or removed count " +
                                std::to_string(dropped) + " out of range (the file is corrupt)");
  const double dt = in.attribute_double("time_step");
  if (options.check_time_step && dt != s.parameters().time_step)
    throw std::invalid_argument("checkpoint '" + filename + "' was written with time step " +
                                std::to_string(dt) + " s, the input asks for " +
                                std::to_string(s.parameters().time_step) + " s");
  int rank;
  MPI_Comm_rank(s.comm(), &rank);
  // Clumps go to the owner of their centre of mass, their members with them.
  auto v3 = [](const std::vector<double>& a, std::size_t i) { return Vec3{a[3 * i], a[3 * i + 1], a[3 * i + 2]}; };
  // Import: every particle and clump centre moves by the same rigid shift; it must land inside.
  auto inside = [&](const Vec3& X, const char* what, long long gid) {
    if (s.domain().outside(X))
      throw std::invalid_argument("checkpoint '" + filename + "': " + what + " " + std::to_string(gid) +
                                  " lies outside the domain after the shift (" + std::to_string(X.x) + ", " +
                                  std::to_string(X.y) + ", " + std::to_string(X.z) + ") m");
  };
  BodyStore bodies;
  for (std::size_t k = 0; k < cp.b_id.size(); ++k)
  {
    const Vec3 X = v3(cp.b_X, k) + options.shift;
    inside(X, "clump", cp.b_id[k]);
    if (s.decomposition().owner(s.domain().wrap(X)) != rank)
      continue;
    bodies.push_back(cp.b_id[k], cp.b_mass[k], v3(cp.b_I, k), X, v3(cp.b_V, k) + options.velocity,
                     {cp.b_q[4 * k], cp.b_q[4 * k + 1], cp.b_q[4 * k + 2], cp.b_q[4 * k + 3]}, v3(cp.b_L, k));
    bodies.F.back() = v3(cp.b_F, k), bodies.T.back() = v3(cp.b_T, k);
    bodies.flags.back() = cp.b_flags[k];
  }
  bodies.sort_by_id();
  ParticleStore p;
  std::vector<GlobalId> kept;
  for (std::size_t i = 0; i < cp.id.size(); ++i)
  {
    const Vec3 xi = Vec3{cp.x[3 * i], cp.x[3 * i + 1], cp.x[3 * i + 2]} + options.shift;
    if (cp.clump[i] == 0)
      inside(xi, "particle", cp.id[i]);
    if (cp.clump[i] != 0 ? bodies.find(cp.clump[i]) < 0 : s.decomposition().owner(s.domain().wrap(xi)) != rank)
      continue;
    p.gid.push_back(cp.id[i]), p.material.push_back(cp.mat[i]), p.radius.push_back(cp.radius[i]);
    p.mass.push_back(cp.mass[i]), p.inv_mass.push_back(cp.inv_mass[i]), p.inv_inertia.push_back(cp.inv_inertia[i]);
    p.x.push_back(xi), p.v.push_back(Vec3{cp.v[3 * i], cp.v[3 * i + 1], cp.v[3 * i + 2]} + options.velocity);
    p.w.push_back({cp.w[3 * i], cp.w[3 * i + 1], cp.w[3 * i + 2]});
    p.f.push_back({cp.f[3 * i], cp.f[3 * i + 1], cp.f[3 * i + 2]});
    p.t.push_back({cp.t[3 * i], cp.t[3 * i + 1], cp.t[3 * i + 2]});
    p.shift.push_back({}), p.image.push_back(13);
    p.clump.push_back(cp.clump[i]), p.body_offset.push_back({cp.offset[3 * i], cp.offset[3 * i + 1], cp.offset[3 * i + 2]});
    kept.push_back(cp.id[i]);
  }
  std::sort(kept.begin(), kept.end());
  HistoryRecords pairs = owned_records(in, filename, "pair", static_cast<int>(width), kept);
  HistoryRecords walls = owned_records(in, filename, "wall", s.wall_history_width(), kept);
  if (options.drop_wall_history)
    walls.clear();
  s.restore(options.reset_time ? 0 : step, options.reset_time ? 0 : dropped,
            std::move(p), std::move(bodies), std::move(pairs), std::move(walls));
  restore_counters(s, in, options);
}

CheckpointTable read_checkpoint_table(const std::string& filename, const std::string& name, int cols)
{
  H5In in(filename);
  const std::string path = "state/" + name;
  if (!in.has("state") || !in.has(path.c_str()))
    throw std::invalid_argument("checkpoint '" + filename + "' lacks the state '" + name +
                                "' of this case (it was written by another case or an older tuberflow)");
  CheckpointTable t;
  t.name = name;
  t.rows = in.read<double>(path.c_str(), H5T_NATIVE_DOUBLE, t.cols);
  if (t.cols != cols)
    throw std::invalid_argument("checkpoint '" + filename + "': state '" + name + "' has " +
                                std::to_string(t.cols) + " columns, this case needs " + std::to_string(cols));
  return t;
}

StateTable read_state(const std::string& filename)
{
  H5In in(filename);
  int c = 0;
  const auto id = in.read<long long>("id", H5T_NATIVE_LLONG, c);
  const auto x = in.read<double>("position", H5T_NATIVE_DOUBLE, c);
  const auto v = in.read<double>("velocity", H5T_NATIVE_DOUBLE, c);
  const auto w = in.read<double>("angular_velocity", H5T_NATIVE_DOUBLE, c);
  for (const auto* a : {&x, &v, &w})
    if (a->size() != 3 * id.size())
      throw std::invalid_argument("checkpoint '" + filename + "': " + std::to_string(id.size()) +
                                  " ids but " + std::to_string(a->size()) +
                                  " position, velocity or angular velocity values (the file is corrupt)");
  std::vector<std::size_t> order(id.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return id[a] < id[b]; });
  StateTable s;
  s.step = in.attribute_ll("step");
  for (std::size_t i : order)
  {
    s.gid.push_back(id[i]);
    for (int k = 0; k < 3; ++k)
      s.x.push_back(x[3 * i + k]), s.v.push_back(v[3 * i + k]), s.w.push_back(w[3 * i + k]);
  }
  return s;
}
} // namespace tuberflow::dem
