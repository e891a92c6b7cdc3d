#include "sim/disturbances.h"

#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "loader/nearest_name.h"
#include "loader/params.h"

namespace bis::host {
namespace {

// The largest delay in frames: a guard against a typo that would keep a
// history of millions of frames (episodes are a few thousand frames long).
constexpr double kMaxDelayFrames = 100000;
constexpr double kInf = std::numeric_limits<double>::infinity();

// One disturbance: its name, its range and where it lives in the struct.
struct Field {
  const char* name;
  double lo, hi;
  bool integer;
  const char* expected;  // the range in words, for errors
  double Disturbances::*real;
  int Disturbances::*count;
};

const Field kFields[] = {
    {"measurement_noise_scale", 0, kInf, false, "a finite number >= 0",
     &Disturbances::measurement_noise_scale, nullptr},
    {"measurement_delay_frames", 0, kMaxDelayFrames, true,
     "an integer from 0 to 100000", nullptr,
     &Disturbances::measurement_delay_frames},
    {"dropout_probability", 0, 1, false, "a number from 0 to 1",
     &Disturbances::dropout_probability, nullptr},
    {"measurement_bias", -kInf, kInf, false, "a finite number",
     &Disturbances::measurement_bias, nullptr},
    {"control_delay_frames", 0, kMaxDelayFrames, true,
     "an integer from 0 to 100000", nullptr,
     &Disturbances::control_delay_frames},
    {"actuator_lag", 0, kInf, false, "a finite number of seconds >= 0",
     &Disturbances::actuator_lag, nullptr},
    {"control_noise_sigma", 0, kInf, false, "a finite number >= 0",
     &Disturbances::control_noise_sigma, nullptr},
    {"model_mismatch_g_scale", 0, kInf, false, "a finite number >= 0",
     &Disturbances::model_mismatch_g_scale, nullptr},
    {"human_speed_factor", 0, kInf, false, "a finite number >= 0",
     &Disturbances::human_speed_factor, nullptr},
};

const Field* find_field(const std::string& name) {
  for (const Field& f : kFields)
    if (name == f.name) return &f;
  return nullptr;
}

double get(const Disturbances& d, const Field& f) {
  return f.real != nullptr ? d.*f.real : d.*f.count;
}

}  // namespace

bool Disturbances::any() const { return *this != Disturbances{}; }

const std::vector<std::string>& disturbance_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Field& f : kFields) out.push_back(f.name);
    return out;
  }();
  return names;
}

void set_disturbance(Disturbances* d, const std::string& name, double value,
                     const std::string& where) {
  const Field* f = find_field(name);
  if (f == nullptr) {
    const std::string near = nearest_name(name, disturbance_names());
    throw std::invalid_argument(
        where + ": unknown disturbance '" + printable(name) + "'" +
        (near.empty() ? std::string(" (see bis.v1.Disturbances)")
                      : "; did you mean '" + near + "'?"));
  }
  const bool ok = std::isfinite(value) && value >= f->lo && value <= f->hi &&
                  (!f->integer || value == std::floor(value));
  if (!ok)
    throw std::invalid_argument(where + ": " + f->name + ": expected " +
                                f->expected + ", got " + format_number(value));
  if (f->real != nullptr) {
    d->*f->real = value;
  } else {
    d->*f->count = static_cast<int>(value);
  }
}

double disturbance_value(const Disturbances& d, const std::string& name) {
  const Field* f = find_field(name);
  if (f == nullptr)
    throw std::invalid_argument("unknown disturbance '" + printable(name) +
                                "'");
  return get(d, *f);
}

std::vector<double> disturbance_values(const bis::v1::Disturbances& m) {
  std::vector<double> values = {
      m.measurement_noise_scale(),
      static_cast<double>(m.measurement_delay_frames()),
      m.dropout_probability(),
      m.measurement_bias(),
      static_cast<double>(m.control_delay_frames()),
      m.actuator_lag(),
      m.control_noise_sigma(),
      m.model_mismatch_g_scale(),
      m.human_speed_factor()};
  assert(values.size() == std::size(kFields));
  return values;
}

Disturbances disturbances_from(const bis::v1::Disturbances& m,
                               const std::string& where) {
  Disturbances d;
  const std::vector<double> values = disturbance_values(m);
  for (size_t i = 0; i < std::size(kFields); ++i)
    set_disturbance(&d, kFields[i].name, values[i], where);
  return d;
}

bis::v1::Disturbances to_proto(const Disturbances& d) {
  bis::v1::Disturbances m;
  m.set_measurement_noise_scale(d.measurement_noise_scale);
  m.set_measurement_delay_frames(
      static_cast<uint32_t>(d.measurement_delay_frames));
  m.set_dropout_probability(d.dropout_probability);
  m.set_measurement_bias(d.measurement_bias);
  m.set_control_delay_frames(static_cast<uint32_t>(d.control_delay_frames));
  m.set_actuator_lag(d.actuator_lag);
  m.set_control_noise_sigma(d.control_noise_sigma);
  m.set_model_mismatch_g_scale(d.model_mismatch_g_scale);
  m.set_human_speed_factor(d.human_speed_factor);
  return m;
}

std::string to_string(const Disturbances& d) {
  std::string out;
  for (const Field& f : kFields) {
    const double v = get(d, f);
    if (v == 0) continue;
    if (!out.empty()) out += ',';
    out += std::string(f.name) + "=" + format_number(v);
  }
  return out;
}

ParamSet with_scaled_param(const Plugin& plugin, const ParamSet& params,
                           const std::string& name, double factor,
                           const std::string& who) {
  const bis_param_decl* decl = nullptr;
  for (uint32_t i = 0; i < plugin.info->param_count; ++i)
    if (name == plugin.info->params[i].name) decl = &plugin.info->params[i];
  if (decl == nullptr)
    throw std::invalid_argument(who + ": disturbances.human_speed_factor: '" +
                                std::string(plugin.name()) + "' declares no " +
                                name + " to scale");
  ParamSet out;
  bool given = false;
  for (const auto& e : params.entries()) {
    ParamSet::Entry copy = e;
    if (e.name == name) {
      copy.value *= factor;
      given = true;
    }
    out.add(copy);
  }
  if (!given) out.add({name, decl->default_value * factor, ""});
  return out;
}

uint64_t disturbance_seed(uint64_t episode_seed, uint64_t tag) {
  // "disturb" in the tag's high bytes (entity_seed's tag is "entity").
  return mix64(episode_seed ^ mix64(0x6469737475726200ull + tag));
}

SensingFaults::SensingFaults(const Disturbances& d, uint64_t episode_seed,
                             std::vector<bool> humans)
    : bias_(d.measurement_bias),
      dropout_(d.dropout_probability),
      delay_(static_cast<size_t>(d.measurement_delay_frames)),
      humans_(std::move(humans)),
      dropout_rng_(disturbance_seed(episode_seed, kDropoutStream)) {}

const ViewFrame& SensingFaults::filter(int t, const VecN& x_view,
                                       const VecN& x_ref,
                                       const std::vector<PairTarget>& targets) {
  // The observation of this frame, biased, joins the history; the one of
  // delay_ frames ago (the oldest before that many frames) is what arrives.
  if (history_.size() == delay_ + 1) history_.pop_front();
  history_.push_back({x_view, x_ref, targets});
  ViewFrame& now = history_.back();
  for (size_t k = 0; k < now.targets.size(); ++k) {
    if (!humans_[k]) continue;
    now.targets[k].center.array() += bias_;
  }
  // A lost frame keeps what was delivered last; frame 0 always arrives
  // (there is nothing to hold yet).
  const bool lost = dropout_rng_.uniform(0.0, 1.0) < dropout_ && t > 0;
  if (!lost) delivered_ = history_.front();
  return delivered_;
}

ActuationFaults::ActuationFaults(const Disturbances& d, uint64_t episode_seed,
                                 double dt, int control_dim)
    : delay_(static_cast<size_t>(d.control_delay_frames)),
      // A first-order lag tau x' = u - x with u held over a frame moves x
      // by this fraction of u - x (exact, not an Euler step).
      alpha_(d.actuator_lag > 0 ? -std::expm1(-dt / d.actuator_lag) : 1.0),
      sigma_(d.control_noise_sigma),
      noise_rng_(disturbance_seed(episode_seed, kControlNoiseStream)),
      actuated_(VecN::Zero(control_dim)) {}

const VecN& ActuationFaults::actuate(const VecN& command) {
  // Before the first command arrives the actuators hold zero.
  queue_.push_back(command);
  VecN arrived = VecN::Zero(command.size());
  if (queue_.size() > delay_) {
    arrived = queue_.front();
    queue_.pop_front();
  }
  if (alpha_ == 1.0) {
    actuated_ = arrived;
  } else {
    actuated_ += alpha_ * (arrived - actuated_);
  }
  // The noise is drawn on the lagged command, not kept in the lag's state:
  // it is the actuators' own, frame by frame.
  noise_out_ = actuated_;
  for (int i = 0; i < noise_out_.size(); ++i)
    noise_out_[i] += noise_rng_.normal(sigma_);
  return noise_out_;
}

}  // namespace bis::host
