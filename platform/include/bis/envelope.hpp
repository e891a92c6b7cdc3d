/// \file
/// The plausibility envelope of a radical human (docs/worst-case.md, "The
/// plausibility envelope"): per axis |v_i| <= 2 m/s and |a_i| <= 4 m/s^2,
/// both times the scenario's length_scale, with the acceleration held over
/// a frame. Shared by the agents that must stay inside it (the attacker)
/// and the host, which clips an adversarial human's command to it.
#ifndef BIS_ENVELOPE_HPP_
#define BIS_ENVELOPE_HPP_

#include <algorithm>

#include "bis/types.hpp"

namespace bis {

/// The envelope's speed bound per axis at length_scale 1 (m/s).
inline constexpr double kEnvelopeSpeed = 2.0;
/// The envelope's acceleration bound per axis at length_scale 1 (m/s^2).
inline constexpr double kEnvelopeAcceleration = 4.0;

/// `a` clipped, axis by axis, to the accelerations a ball at velocity `v`
/// may hold for one frame of `dt` seconds inside the envelope scaled by
/// `length_scale`: |a_i| <= A and |v_i + a_i dt| <= V (A = 4 s, V = 2 s).
/// When v_i is already beyond V and no acceleration within A brings it
/// back in one frame, the result brakes with A. Components beyond `dim`
/// are set to 0.
inline Vec3 clip_to_envelope(const Vec3& a, const Vec3& v, double dt,
                             double length_scale, int dim) {
  const double big_a = kEnvelopeAcceleration * length_scale;
  const double big_v = kEnvelopeSpeed * length_scale;
  Vec3 out = Vec3::Zero();
  for (int i = 0; i < dim && i < 3; ++i) {
    // The speed bound's interval, then intersected with the acceleration
    // bound's; if they do not meet, the end of [-A, A] nearer to it wins.
    const double lo_v = (-big_v - v[i]) / dt;
    const double hi_v = (big_v - v[i]) / dt;
    const double lo = std::max(-big_a, std::min(lo_v, big_a));
    const double hi = std::min(big_a, std::max(hi_v, -big_a));
    out[i] = std::clamp(a[i], lo, std::max(lo, hi));
  }
  return out;
}

}  // namespace bis

#endif  // BIS_ENVELOPE_HPP_
