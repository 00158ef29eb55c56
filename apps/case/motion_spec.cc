#include "case/motion_spec.h"

#include <cmath>
#include <limits>

namespace tuberflow::apps
{
namespace
{
using Seg = dem::MotionSegment;

void declare_segment(prm::ParameterHandler& prm, const std::string& name)
{
  namespace Patterns = prm::Patterns;
  prm.enter_subsection(name);
  prm.declare_entry("type", "rest", Patterns::Selection("rest|translate|rotate"), "Segment kind.");
  prm.declare_entry("duration", "", Patterns::Anything(),
                    "Duration [s] (> 0), or inf for the last segment (required)");
  declare_required_vec(prm, "velocity", "translate: velocity [m/s]");
  declare_required_vec(prm, "axis point", "rotate: point on the axis, body coordinates [m]");
  declare_required_vec(prm, "axis direction", "rotate: axis direction, body coordinates");
  prm.declare_entry("angular speed", "", Required(Patterns::Double()),
                    "rotate: angular speed [rad/s] (required)");
  prm.leave_subsection();
}

/// The segments of a `sequence` (subsections named by `segments`).
void parse_sequence(Section& s, dem::Kinematics& k)
{
  k.type = dem::Kinematics::Type::sequence;
  k.cyclic = s.boolean("cyclic");
  const auto segs = prm::split_string_list(s.text("segments"));
  if (segs.empty())
    throw InputError(s.path("segments") + " is empty: a sequence needs at least one segment");
  for (const auto& name : segs)
  {
    s.enter(name);
    Seg seg;
    const std::string st = s.text("type");
    seg.type = st == "rest"        ? Seg::Type::rest
               : st == "translate" ? Seg::Type::translate
                                   : Seg::Type::rotate;
    const std::string d = s.text("duration");
    seg.duration = d == "inf" ? std::numeric_limits<double>::infinity()
                              : s.required_in_range("duration", 0, inf, true, true);
    if (k.cyclic && !std::isfinite(seg.duration))
      throw InputError(s.path("duration") + " = inf is not allowed in a cyclic sequence");
    if (seg.type == Seg::Type::translate)
      seg.velocity = s.vec("velocity");
    if (seg.type == Seg::Type::rotate)
    {
      seg.axis_point = s.vec("axis point");
      seg.axis = s.unit_vec("axis direction");
      seg.angular_speed = s.real("angular speed");
    }
    k.segments.push_back(seg);
    s.leave();
  }
}

void parse_chain(Section& s, dem::Kinematics& k)
{
  k.type = dem::Kinematics::Type::chain;
  k.chain.c1 = s.vec("sprocket centre 1");
  k.chain.c2 = s.vec("sprocket centre 2");
  k.chain.plane_normal = s.unit_vec("chain plane normal");
  k.chain.radius = s.positive("sprocket radius");
  k.chain.speed = s.real("chain speed");
  k.chain.phase = s.real("phase");
  if (dem::norm(k.chain.c2 - k.chain.c1) <= 0)
    throw InputError(s.path("sprocket centre 2") + " must differ from sprocket centre 1");
}
} // namespace

void MotionSpec::declare_parameters(prm::ParameterHandler& prm,
                                    const std::vector<std::string>& segments)
{
  namespace Patterns = prm::Patterns;
  prm.enter_subsection("Motion");
  prm.declare_entry("type", "static",
                    Patterns::Selection("static|translation|rotation|sequence|chain"),
                    "Prescribed motion: static; translation (constant velocity); rotation (about a "
                    "fixed axis); sequence (the named segments one after another, e.g. rotate "
                    "then translate); chain (carried along a closed sprocket chain path).");
  prm.declare_entry("start time", "0", Patterns::Double(0), "Time the motion starts [s].");
  declare_required_vec(prm, "velocity", "translation: velocity [m/s]");
  declare_required_vec(prm, "axis point", "rotation: a point on the rotation axis [m]");
  declare_required_vec(prm, "axis direction", "rotation: direction of the axis (normalised)");
  prm.declare_entry("angular speed", "", Required(Patterns::Double()),
                    "rotation: angular speed, right-handed about the axis [rad/s] (required)");
  declare_vec(prm, "surface velocity", "0, 0, 0",
              "conveyor: tangential velocity of the wall surface, added to the motion [m/s]");
  prm.declare_entry("segments", "", Patterns::List(Patterns::Anything()),
                    "sequence: names of the motion segments, applied in this order");
  prm.declare_entry("cyclic", "false", Patterns::Bool(), "sequence: repeat the segments forever");
  declare_required_vec(prm, "sprocket centre 1", "chain: centre of the first sprocket [m]");
  declare_required_vec(prm, "sprocket centre 2", "chain: centre of the second sprocket [m]");
  declare_required_vec(prm, "chain plane normal", "chain: normal of the plane of the chain");
  prm.declare_entry("sprocket radius", "", Required(Patterns::Double(0)),
                    "chain: pitch radius [m] (required)");
  prm.declare_entry("chain speed", "", Required(Patterns::Double()),
                    "chain: speed along the path [m/s] (required)");
  prm.declare_entry("phase", "0", Patterns::Double(),
                    "chain: arc length of the part's position on the path at the start [m]; the "
                    "geometry is given relative to that point");
  for (const auto& s : segments)
    declare_segment(prm, s);
  prm.leave_subsection();
}

dem::Kinematics MotionSpec::parse_parameters(Section& s)
{
  s.enter("Motion");
  dem::Kinematics k;
  const std::string mt = s.text("type");
  k.start_time = s.real("start time");
  k.surface_velocity = s.vec("surface velocity");
  if (mt == "static")
    k.type = dem::Kinematics::Type::fixed;
  else if (mt == "translation" || mt == "rotation")
  {
    k.type = dem::Kinematics::Type::sequence;
    Seg seg;
    seg.duration = std::numeric_limits<double>::infinity();
    if (mt == "translation")
    {
      seg.type = Seg::Type::translate;
      seg.velocity = s.vec("velocity");
    }
    else
    {
      seg.type = Seg::Type::rotate;
      seg.axis_point = s.vec("axis point");
      seg.axis = s.unit_vec("axis direction");
      seg.angular_speed = s.real("angular speed");
    }
    k.segments.push_back(seg);
  }
  else if (mt == "sequence")
    parse_sequence(s, k);
  else
    parse_chain(s, k);
  s.leave();
  return k;
}
} // namespace tuberflow::apps
