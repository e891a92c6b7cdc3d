// The ball2d frame of hand_example_test.cc, whose arithmetic is worked out
// there: ball at p = (0, 0), v = (1, 0), u0 = (1, 0.5), a static obstacle at
// (obstacle_x, 0).
#ifndef BIS_TESTS_CONTROLLERS_HAND_FRAME_HPP_
#define BIS_TESTS_CONTROLLERS_HAND_FRAME_HPP_

#include "robots/ball2d/ball2d.hpp"
#include "support/control_input_storage.hpp"
#include "support/pair_builder.hpp"

namespace bis::testing {

inline void build_hand_frame(ControlInputStorage& s, double obstacle_x) {
  const Params params(robots::Ball2d::kParams);
  const robots::Ball2d model(params);
  robots::Ball2d::State x(0, 0, 1, 0);
  fill_dynamics(model, x, robots::Ball2d::Control(1, 0.5), s);
  add_model_pair(model, x, Vec3(obstacle_x, 0, 0), Vec3::Zero(), Vec3::Zero(),
                 s);
}

}  // namespace bis::testing

#endif  // BIS_TESTS_CONTROLLERS_HAND_FRAME_HPP_
