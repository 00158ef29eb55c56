#include "coupling/coupling_output.h"

#include <algorithm>
#include <charconv>
#include <stdexcept>
#include <type_traits>
#include <cmath>

namespace tuberflow::coupling
{
void write_series_header(std::ostream& out)
{
  out << "window,time_s,fem_force_x_N,fem_force_y_N,fem_force_z_N,"
         "impulse_to_fem_x_Ns,impulse_to_fem_y_Ns,impulse_to_fem_z_Ns,"
         "impulse_on_particles_x_Ns,impulse_on_particles_y_Ns,impulse_on_particles_z_Ns,"
         "max_deflection_m,contacts,coupling_iterations,fem_iterations,fem_s,dem_s,map_s,exchange_"
         "s,"
         "replay_difference_N,fem_kinetic_J,fem_strain_J,max_deformation_m\n";
}

void write_series_row(std::ostream& out, const WindowRecord& r)
{
  // One row per window: std::to_chars (general format, 12 significant digits: the bytes of an
  // ostream at precision 12, i.e. printf's %.12g) into one buffer, a fifth of the ostream's cost.
  constexpr int fields = 23, widest = 24; // "-1.23456789012e-308," is 20 characters
  char buf[fields * widest];
  char* p = buf;
  char* const end = buf + sizeof(buf);
  const auto put = [&](auto v, char after) {
    const std::to_chars_result c =
        [&] {
          if constexpr (std::is_floating_point_v<decltype(v)>)
            return std::to_chars(p, end - 1, v, std::chars_format::general, 12);
          else
            return std::to_chars(p, end - 1, v);
        }();
    if (c.ec != std::errc())
      throw std::logic_error("write_series_row: the row buffer is too small");
    p = c.ptr;
    *p++ = after;
  };
  put(r.window, ',');
  put(r.time, ',');
  for (const auto* v : {&r.fem_force, &r.impulse_to_fem, &r.impulse_on_particles})
    for (double c : *v)
      put(c, ',');
  put(r.max_deflection, ',');
  put(r.contacts, ',');
  put(r.coupling_iterations, ',');
  put(r.fem_iterations, ',');
  for (double v : {r.fem_seconds, r.dem_seconds, r.map_seconds, r.exchange_seconds,
                   r.replay_difference, r.fem_kinetic, r.fem_strain})
    put(v, ',');
  put(r.max_deformation, '\n');
  out.write(buf, p - buf);
}

void pack(const WindowRecord& r, std::vector<double>& out)
{
  out.insert(out.end(), {static_cast<double>(r.window), r.time});
  for (const auto* v : {&r.fem_force, &r.impulse_to_fem, &r.impulse_on_particles})
    out.insert(out.end(), v->begin(), v->end());
  out.insert(out.end(), {r.max_deflection, r.contacts, static_cast<double>(r.coupling_iterations),
                         static_cast<double>(r.fem_iterations), r.fem_seconds, r.dem_seconds,
                         r.map_seconds, r.exchange_seconds, r.replay_difference, r.fem_kinetic,
                         r.fem_strain, r.max_deformation});
}

WindowRecord unpack_record(const double*& p)
{
  WindowRecord r;
  r.window = static_cast<long long>(*p++);
  r.time = *p++;
  for (auto* v : {&r.fem_force, &r.impulse_to_fem, &r.impulse_on_particles})
    for (double& c : *v)
      c = *p++;
  r.max_deflection = *p++;
  r.contacts = *p++;
  r.coupling_iterations = static_cast<int>(*p++);
  r.fem_iterations = static_cast<unsigned long long>(*p++);
  for (double* x : {&r.fem_seconds, &r.dem_seconds, &r.map_seconds, &r.exchange_seconds,
                    &r.replay_difference, &r.fem_kinetic, &r.fem_strain, &r.max_deformation})
    *x = *p++;
  return r;
}

void SeriesWriter::add(const WindowRecord& r)
{
  if (!due(r.time))
    return;
  if (out_)
  {
    if (!any_)
      write_series_header(*out_);
    write_series_row(*out_, r);
  }
  last_ = r.time;
  any_ = true;
}

void CouplingSummary::add(const WindowRecord& r)
{
  ++windows_;
  iterations_ += r.coupling_iterations;
  max_iterations_ = std::max(max_iterations_, r.coupling_iterations);
  max_deflection_ = std::max(max_deflection_, r.max_deflection);
  max_deformation_ = std::max(max_deformation_, r.max_deformation);
  peak_force_ = std::max(peak_force_, std::hypot(r.fem_force[0], r.fem_force[1], r.fem_force[2]));
  fem_ += r.fem_seconds, dem_ += r.dem_seconds, map_ += r.map_seconds,
      exchange_ += r.exchange_seconds;
  last_ = r;
}

void CouplingSummary::pack(std::vector<double>& out) const
{
  out.insert(out.end(), {static_cast<double>(windows_), static_cast<double>(iterations_),
                         static_cast<double>(max_iterations_), max_deflection_, max_deformation_,
                         peak_force_, fem_, dem_, map_, exchange_});
  coupling::pack(last_, out);
}

void CouplingSummary::unpack(const double*& p)
{
  windows_ = static_cast<long long>(*p++);
  iterations_ = static_cast<long long>(*p++);
  max_iterations_ = static_cast<int>(*p++);
  for (double* x : {&max_deflection_, &max_deformation_, &peak_force_, &fem_, &dem_, &map_,
                    &exchange_})
    *x = *p++;
  last_ = unpack_record(p);
}

std::vector<std::pair<std::string, double>> CouplingSummary::entries() const
{
  const double w = windows_ > 0 ? static_cast<double>(windows_) : 1.0;
  const auto& a = last_.impulse_to_fem;
  const auto& b = last_.impulse_on_particles;
  const double jf = std::hypot(a[0], a[1], a[2]), jp = std::hypot(b[0], b[1], b[2]);
  return {{"coupling_windows", static_cast<double>(windows_)},
          {"coupling_iterations_mean", static_cast<double>(iterations_) / w},
          {"coupling_iterations_max", static_cast<double>(max_iterations_)},
          {"coupling_max_deflection_m", max_deflection_},
          {"coupling_max_deformation_m", max_deformation_},
          {"coupling_peak_force_N", peak_force_},
          {"coupling_impulse_to_fem_Ns", jf},
          {"coupling_impulse_on_particles_Ns", jp},
          {"coupling_impulse_pending_Ns", std::hypot(a[0] + b[0], a[1] + b[1], a[2] + b[2])},
          {"coupling_fem_s", fem_},
          {"coupling_dem_s", dem_},
          {"coupling_map_s", map_},
          {"coupling_exchange_s", exchange_},
          {"coupling_fem_s_per_window", fem_ / w},
          {"coupling_dem_s_per_window", dem_ / w}};
}
} // namespace tuberflow::coupling
