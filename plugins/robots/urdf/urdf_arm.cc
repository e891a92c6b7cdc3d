#include "robots/urdf/urdf_arm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "robots/common/parameter_checks.hpp"

namespace bis::robots {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kBig = 1e6;  // the range of position parameters
// The ranges of the reference gains.
constexpr double kMaxSwitchDistance = 1e3;
constexpr double kMaxGain = 1e9;
constexpr double kMaxKv = 1e6;

// Joins names with '|' for a choice declaration.
std::string choices_of(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : "|") + n;
  return out;
}

int index_of(const std::vector<std::string>& names, const std::string& name) {
  return static_cast<int>(std::find(names.begin(), names.end(), name) -
                          names.begin());
}

}  // namespace

double UrdfArm::chain_reach(const std::vector<UrdfJoint>& joints,
                            const std::vector<bool>& moves) {
  double reach = 0.0;
  bool started = false;
  for (size_t k = 0; k < joints.size(); ++k) {
    // Joint k's offset from its parent frame counts once a joint above it
    // moves (the first moving joint's own offset only places its axis).
    if (started) reach += joints[k].origin.translation().norm();
    started = started || moves[k];
  }
  return reach > 0.0 ? reach : 1.0;
}

UrdfArm::ReferenceGains UrdfArm::reference_gains(double reach,
                                                 double acceleration,
                                                 double speed) {
  const double r = reach / 2.0;  // the design lever arm
  const double omega = acceleration / speed;
  // Within the declared ranges (a file of extreme limits gets the nearest
  // gains the parameters allow).
  return {std::min(r * speed / omega, kMaxSwitchDistance),
          std::min(omega * omega / (r * r), kMaxGain), std::min(omega, kMaxKv),
          std::min(2.0 * omega, kMaxKv)};
}

namespace {

// The default gains of `chain` with the unlocked joints `moves` (by chain
// joint) and their limits (by unlocked joint, base to tip).
UrdfArm::ReferenceGains chain_gains(const std::vector<UrdfJoint>& chain,
                                    const std::vector<bool>& moves,
                                    const std::vector<double>& acceleration,
                                    const std::vector<double>& speed) {
  size_t slowest = 0;
  for (size_t i = 1; i < acceleration.size(); ++i)
    if (acceleration[i] / speed[i] < acceleration[slowest] / speed[slowest])
      slowest = i;
  return UrdfArm::reference_gains(UrdfArm::chain_reach(chain, moves),
                                  acceleration[slowest], speed[slowest]);
}

}  // namespace

void UrdfArm::declare_params(
    const UrdfFile& urdf, std::vector<bis_param_decl>* decls,
    std::vector<std::unique_ptr<std::string>>* strings) {
  const UrdfFileInfo& file = urdf.info();
  auto keep = [&](std::string s) {
    strings->push_back(std::make_unique<std::string>(std::move(s)));
    return strings->back()->c_str();
  };
  if (file.movable_joints.size() > static_cast<size_t>(kMaxJoints))
    throw UrdfError(file.file + ": the chain '" + file.root_link + "' to '" +
                    file.default_tip + "' has " +
                    std::to_string(file.movable_joints.size()) +
                    " movable joints; a URDF robot has at most " +
                    std::to_string(kMaxJoints) +
                    " (bis's state capacity and its 64 parameters)");
  for (size_t i = 0; i < file.movable_joints.size(); ++i)
    for (size_t k = 0; k < i; ++k)
      if (file.movable_joints[i].param == file.movable_joints[k].param)
        throw UrdfError(file.file + ": joints '" + file.movable_joints[k].name +
                        "' and '" + file.movable_joints[i].name +
                        "' have the same parameter name '" +
                        file.movable_joints[i].param + "'");
  // The default reference gains: the rule's at the default chain and limits.
  UrdfArm::ReferenceGains gains{};
  {
    const UrdfChain chain = urdf.chain(file.root_link, file.default_tip);
    std::vector<bool> moves;
    for (const UrdfJoint& j : chain.joints) moves.push_back(j.movable());
    std::vector<double> acceleration, speed;
    for (const UrdfJoint& j : file.movable_joints) {
      acceleration.push_back(j.default_acceleration);
      speed.push_back(j.velocity);
    }
    gains = chain_gains(chain.joints, moves, acceleration, speed);
  }
  const int links = static_cast<int>(file.links.size());
  const char* link_choices = keep(choices_of(file.links));
  auto& d = *decls;
  d.push_back(real_param("base_x", 0.0, -1e3, 1e3,
                         "World x of the base link's origin (m)."));
  d.push_back(real_param("base_y", 0.0, -1e3, 1e3,
                         "World y of the base link's origin (m)."));
  d.push_back(real_param("base_z", 0.0, -1e3, 1e3,
                         "World z of the base link's origin (m)."));
  d.push_back(choice_param("base_link", index_of(file.links, file.root_link),
                           links, link_choices,
                           "First link of the chain (default: the root)."));
  d.push_back(choice_param("tip_link", index_of(file.links, file.default_tip),
                           links, link_choices,
                           "Last link of the chain, whose origin is the end "
                           "effector (default: the deepest leaf)."));
  const int movable = static_cast<int>(file.movable_joints.size());
  d.push_back(integer_param("locked_joints", 0, 0, (1 << movable) - 1,
                            "Bit i: the chain's i-th movable joint is held at "
                            "its initial position."));
  d.push_back(real_param("max_end_effector_speed", 1.5, 1e-3, 1e3,
                         "Bound on the end-effector speed, kept by "
                         "project_state (m/s)."));
  d.push_back(real_param("speed_scale_factor", 0.9, 0.01, 0.99,
                         "Factor applied to the joint rates per step of the "
                         "speed projection."));
  d.push_back(real_param("clearance", 0.0, 0.0, 10.0,
                         "Added to every collision body's radius (m)."));
  d.push_back(real_param("min_base_offset", 0.0, 0.0, 1e2,
                         "Least distance of a body-0 material point from its "
                         "segment's first end (m)."));
  d.push_back(real_param("reference_switch_distance", gains.switch_distance,
                         0.0, kMaxSwitchDistance,
                         "Goal distance beyond which u0 uses the far gains "
                         "(m; default: from the reach and limits)."));
  d.push_back(real_param("reference_far_gain", gains.gain, 0.0, kMaxGain,
                         "Gain k on J^T dp while far from the goal "
                         "(1/(m^2 s^2); default: from the reach and limits)."));
  d.push_back(real_param("reference_far_kv", gains.far_kv, 0.0, kMaxKv,
                         "Damping gain on the joint rates while far from the "
                         "goal (1/s; default: from the limits)."));
  d.push_back(real_param("reference_near_gain", gains.gain, 0.0, kMaxGain,
                         "Gain k on J^T dp near the goal (1/(m^2 s^2); "
                         "default: from the reach and limits)."));
  d.push_back(real_param("reference_near_kv", gains.near_kv, 0.0, kMaxKv,
                         "Damping gain on the joint rates near the goal "
                         "(1/s; default: from the limits)."));
  for (const UrdfJoint& j : file.movable_joints) {
    const double lo = std::isfinite(j.lower) ? j.lower : -kBig;
    const double hi = std::isfinite(j.upper) ? j.upper : kBig;
    const double q0 = std::clamp(0.0, lo, hi);
    d.push_back(real_param(
        keep("initial_" + j.param), q0, -kBig, kBig,
        keep("Initial position of joint " + j.name + " (rad or m).")));
    d.push_back(real_param(
        keep(j.param + "_min"), lo, -kBig, kBig,
        keep("Lower limit of joint " + j.name + " (the file's; -1e6: none).")));
    d.push_back(real_param(
        keep(j.param + "_max"), hi, -kBig, kBig,
        keep("Upper limit of joint " + j.name + " (the file's; 1e6: none).")));
    d.push_back(real_param(keep(j.param + "_max_speed"), j.velocity, 1e-6, 1e3,
                           keep("Bound on the rate of joint " + j.name +
                                " (the file's velocity limit).")));
    d.push_back(real_param(keep(j.param + "_max_acceleration"),
                           j.default_acceleration, 1e-6, 1e7,
                           keep("Bound on the acceleration of joint " + j.name +
                                " (default: its effort over M_ii at the "
                                "default initial positions).")));
  }
}

UrdfArm::UrdfArm(const UrdfFile& file, const Params& params)
    : base_(params.real("base_x"), params.real("base_y"),
            params.real("base_z")),
      max_end_effector_speed_(params.real("max_end_effector_speed")),
      speed_scale_factor_(params.real("speed_scale_factor")),
      min_base_offset_(params.real("min_base_offset")),
      switch_distance_(params.real("reference_switch_distance")),
      far_gain_(params.real("reference_far_gain")),
      far_kv_(params.real("reference_far_kv")),
      near_gain_(params.real("reference_near_gain")),
      near_kv_(params.real("reference_near_kv")) {
  const UrdfFileInfo& info = file.info();
  const std::string base = info.links.at(params.choice("base_link"));
  const std::string tip = info.links.at(params.choice("tip_link"));
  UrdfChain chain;
  try {
    chain = file.chain(base, tip);
  } catch (const UrdfError& e) {
    throw Error(BIS_STATUS_INVALID_ARGUMENT, e.what());
  }
  if (chain.joints.size() > static_cast<size_t>(kMaxChainJoints))
    throw Error(BIS_STATUS_INVALID_ARGUMENT,
                info.file + ": the chain has more than " +
                    std::to_string(kMaxChainJoints) + " joints");
  const int locked = params.integer("locked_joints");
  std::vector<const UrdfJoint*> state_joints;
  int movable = 0;
  for (const UrdfJoint& j : chain.joints) {
    Step step{j.origin, j.axis, -1, j.type == UrdfJoint::Type::kPrismatic};
    for (int k = 0; k < 3; ++k)
      if (std::abs(j.axis[k]) == 1.0) step.coordinate_axis = k;
    if (j.movable()) {
      bool declared = false;
      for (const UrdfJoint& d : info.movable_joints)
        declared = declared || d.name == j.name;
      if (!declared)
        throw Error(BIS_STATUS_INVALID_ARGUMENT,
                    info.file + ": joint '" + j.name +
                        "' is not on the default chain ('" + info.root_link +
                        "' to '" + info.default_tip +
                        "'), so it has no parameters");
      const double q0 = params.real("initial_" + j.param);
      if ((locked >> movable++) & 1) {
        require(q0 >= params.real(j.param + "_min") &&
                    q0 <= params.real(j.param + "_max"),
                info.file + ": initial_" + j.param +
                    " (a locked joint) is outside its joint limits");
        step.locked = q0;
      } else {
        step.index = static_cast<int>(state_joints.size());
        state_joints.push_back(&j);
      }
    }
    steps_.push_back(step);
  }
  n_ = static_cast<int>(state_joints.size());
  require(n_ >= 1, info.file + ": the chain '" + base + "' to '" + tip +
                       "' has no unlocked movable joint");
  require(2 * n_ <= kMaxDim, info.file + ": more than " +
                                 std::to_string(kMaxDim / 2) +
                                 " unlocked joints");
  initial_state_ = State::Zero(2 * n_);
  x_min_.resize(2 * n_);
  x_max_.resize(2 * n_);
  u_min_.resize(n_);
  u_max_.resize(n_);
  for (int i = 0; i < n_; ++i) {
    const UrdfJoint& j = *state_joints[i];
    const double lo = params.real(j.param + "_min");
    const double hi = params.real(j.param + "_max");
    const double speed = params.real(j.param + "_max_speed");
    const double accel = params.real(j.param + "_max_acceleration");
    require(lo <= hi,
            info.file + ": " + j.param + "_min exceeds " + j.param + "_max");
    x_min_[i] = lo <= -kBig ? -kInf : lo;
    x_max_[i] = hi >= kBig ? kInf : hi;
    x_min_[n_ + i] = -speed;
    x_max_[n_ + i] = speed;
    u_min_[i] = -accel;
    u_max_[i] = accel;
    initial_state_[i] = params.real("initial_" + j.param);
    require(
        initial_state_[i] >= x_min_[i] && initial_state_[i] <= x_max_[i],
        info.file + ": initial_" + j.param + " is outside its joint limits");
  }
  // Reference gains left at their defaults follow the chain as chosen
  // (base, tip, locked joints) and its limits as given.
  {
    std::vector<bool> moves;
    for (const Step& s : steps_) moves.push_back(s.index >= 0);
    std::vector<double> acceleration(n_), speed(n_);
    for (int i = 0; i < n_; ++i) {
      acceleration[i] = u_max_[i];
      speed[i] = x_max_[n_ + i];
    }
    const ReferenceGains g =
        chain_gains(chain.joints, moves, acceleration, speed);
    if (!params.given("reference_switch_distance"))
      switch_distance_ = g.switch_distance;
    if (!params.given("reference_far_gain")) far_gain_ = g.gain;
    if (!params.given("reference_far_kv")) far_kv_ = g.far_kv;
    if (!params.given("reference_near_gain")) near_gain_ = g.gain;
    if (!params.given("reference_near_kv")) near_kv_ = g.near_kv;
  }
  const double clearance = params.real("clearance");
  for (const UrdfBody& b : chain.bodies)
    bodies_.push_back({b.link_index, b.sphere, b.a, b.b, b.radius + clearance});
}

void UrdfArm::bodies(bis_body* out) const {
  for (size_t k = 0; k < bodies_.size(); ++k)
    out[k] = {bodies_[k].sphere ? BIS_SHAPE_SPHERE : BIS_SHAPE_CAPSULE,
              bodies_[k].radius};
}

void UrdfArm::limits(State& x_min, State& x_max, Control& u_min,
                     Control& u_max) const {
  x_min = x_min_;
  x_max = x_max_;
  u_min = u_min_;
  u_max = u_max_;
}

void UrdfArm::dynamics(const State& x, Eigen::Ref<Eigen::VectorXd> f,
                       Eigen::Ref<Eigen::MatrixXd> g) const {
  f.head(n_) = x.tail(n_);
  f.tail(n_).setZero();
  g.setZero();
  g.bottomRows(n_).diagonal().setOnes();
}

void UrdfArm::dynamics_jacobian(const State&, const Control&,
                                Eigen::Ref<Eigen::MatrixXd> a) const {
  a.setZero();
  a.topRightCorner(n_, n_).diagonal().setOnes();
}

const UrdfArm::Pose& UrdfArm::pose(const State& x) const {
  for (const Pose& p : cache_) {
    if (p.valid && std::memcmp(p.q.data(), x.data(), sizeof(double) * n_) == 0)
      return p;
  }
  Pose& p = cache_[next_];
  next_ = 1 - next_;
  p.q = x.head(n_);
  p.valid = true;
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.translation() = base_;
  p.link[0] = frame;
  for (size_t k = 0; k < steps_.size(); ++k) {
    const Step& s = steps_[k];
    frame = frame * s.origin;
    p.axis[k] = frame.linear() * s.axis;
    p.origin[k] = frame.translation();
    const double q = s.index >= 0 ? x[s.index] : s.locked;
    if (s.index >= 0 || s.locked != 0.0) {
      if (s.prismatic) {
        frame.translation() += q * p.axis[k];
      } else if (s.coordinate_axis >= 0) {
        // R Rot(+-e_k, q): columns i, j (the next two after k) turn by the
        // signed angle; column k stays.
        const int i = (s.coordinate_axis + 1) % 3,
                  j = (s.coordinate_axis + 2) % 3;
        const double angle = s.axis[s.coordinate_axis] > 0 ? q : -q;
        const double c = std::cos(angle), sn = std::sin(angle);
        const Vec3 ci = frame.linear().col(i), cj = frame.linear().col(j);
        frame.linear().col(i) = c * ci + sn * cj;
        frame.linear().col(j) = c * cj - sn * ci;
      } else {
        frame.linear() =
            frame.linear() * Eigen::AngleAxisd(q, s.axis).toRotationMatrix();
      }
    }
    p.link[k + 1] = frame;
  }
  return p;
}

void UrdfArm::segment(const Pose& p, int body, Vec3& a, Vec3& b) const {
  const Body& bd = bodies_[body];
  a = p.link[bd.link] * bd.a;
  b = bd.sphere ? a : Vec3(p.link[bd.link] * bd.b);
}

void UrdfArm::body_poses(const State& x, bis_segment* poses) const {
  const Pose& p = pose(x);
  for (int k = 0; k < body_count(); ++k) {
    Vec3 a, b;
    segment(p, k, a, b);
    for (int i = 0; i < 3; ++i) {
      poses[k].a[i] = a[i];
      poses[k].b[i] = b[i];
    }
  }
}

void UrdfArm::point_rates(
    const Pose& p, int link, const Vec3& c,
    Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxDim>& w) const {
  w.setZero(3, n_);
  for (int k = 0; k < link; ++k) {
    const Step& s = steps_[k];
    if (s.index < 0) continue;
    w.col(s.index) = s.prismatic ? p.axis[k] : p.axis[k].cross(c - p.origin[k]);
  }
}

void UrdfArm::point_jacobian(const State& x, int body, const Vec3& world_point,
                             Vec3& velocity,
                             Eigen::Ref<Eigen::MatrixXd> jacobian) const {
  const Pose& p = pose(x);
  Vec3 a, b;
  segment(p, body, a, b);
  double s = segment_parameter(a, b, world_point);
  if (body == 0) s = first_link_parameter(s, (b - a).norm(), min_base_offset_);
  const Vec3 c = a + s * (b - a);
  const int link = bodies_[body].link;
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxDim> w;
  point_rates(p, link, c, w);
  const auto rates = x.tail(n_);
  velocity = w * rates;
  jacobian.setZero();
  jacobian.topLeftCorner(3, n_) = w;
  jacobian.bottomRightCorner(3, n_) = w;
  // d v / d q (see the header): S_i by a pass from the tip, Omega_i from
  // the base.
  Vec3 tail = velocity;  // S_i: the rates of joints i and below
  Vec3 omega = Vec3::Zero();
  for (int k = 0; k < link; ++k) {
    const Step& st = steps_[k];
    if (st.index < 0) continue;
    const int i = st.index;
    Vec3 d = omega.cross(w.col(i));
    if (!st.prismatic) d += p.axis[k].cross(tail);
    jacobian.block<3, 1>(3, i) = d;
    tail -= rates[i] * w.col(i);
    if (!st.prismatic) omega += rates[i] * p.axis[k];
  }
}

Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxDim>
UrdfArm::end_effector_jacobian(const State& x) const {
  const Pose& p = pose(x);
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxDim> w;
  point_rates(p, static_cast<int>(steps_.size()),
              p.link[steps_.size()].translation(), w);
  return w;
}

void UrdfArm::end_effector(const State& x, Vec3& position,
                           Vec3& velocity) const {
  position = pose(x).link[steps_.size()].translation();
  velocity = end_effector_jacobian(x) * x.tail(n_);
}

void UrdfArm::project_state(State& x) const {
  for (int i = 0; i < 10000; ++i) {
    if (!((end_effector_jacobian(x) * x.tail(n_)).norm() >
          max_end_effector_speed_))
      break;
    x.tail(n_) *= speed_scale_factor_;
  }
}

void UrdfArm::control_metric(const State& x, Metric& metric) const {
  const auto j = end_effector_jacobian(x);
  metric.resize(n_, n_);
  for (int i = 0; i < n_; ++i) {  // exactly symmetric
    for (int k = 0; k <= i; ++k)
      metric(i, k) = metric(k, i) = j.col(i).dot(j.col(k));
  }
}

UrdfArm::Control UrdfArm::reference_control(const State& x,
                                            const Vec3& goal_position,
                                            const Vec3&) const {
  const auto j = end_effector_jacobian(x);
  const Vec3 dp = goal_position - pose(x).link[steps_.size()].translation();
  const bool far = dp.norm() > switch_distance_;
  const double k = far ? far_gain_ : near_gain_;
  const double kv = far ? far_kv_ : near_kv_;
  return k * j.transpose() * dp - kv * x.tail(n_);
}

}  // namespace bis::robots
