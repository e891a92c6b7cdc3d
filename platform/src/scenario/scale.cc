#include "scenario/scale.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace bis::host {
namespace {

void scale_vec(bis::v1::Vec3* v, double f) {
  v->set_x(v->x() * f);
  v->set_y(v->y() * f);
  v->set_z(v->z() * f);
}

void scale_point_state(bis::v1::PointState* s, double f) {
  if (s->has_position()) scale_vec(s->mutable_position(), f);
  if (s->has_velocity()) scale_vec(s->mutable_velocity(), f);
  if (s->has_acceleration()) scale_vec(s->mutable_acceleration(), f);
}

void scale_agent(bis::v1::Agent* agent, double f) {
  for (auto& goal : *agent->mutable_goals()) {
    if (goal.has_position()) scale_vec(goal.mutable_position(), f);
    if (goal.has_velocity()) scale_vec(goal.mutable_velocity(), f);
  }
  for (auto& row : *agent->mutable_recorded()) scale_point_state(&row, f);
  if (agent->has_initial()) scale_point_state(agent->mutable_initial(), f);
  if (agent->has_previous()) scale_point_state(agent->mutable_previous(), f);
  // A robot's whole state mixes lengths, angles and rates in its model's
  // order, which only the model knows.
  if (agent->initial_state_size() > 0)
    throw std::invalid_argument(
        "--scale: agent '" + agent->id() +
        "' has an initial_state (the robot model's state, whose units bis "
        "cannot scale); scale a scenario without one");
  agent->set_radius(agent->radius() * f);
}

void scale_shape(bis::v1::Shape* shape, double f) {
  switch (shape->kind_case()) {
    case bis::v1::Shape::kSphere:
      shape->mutable_sphere()->set_radius(shape->sphere().radius() * f);
      break;
    case bis::v1::Shape::kCapsule: {
      auto* capsule = shape->mutable_capsule();
      capsule->set_radius(capsule->radius() * f);
      if (capsule->has_half_axis()) scale_vec(capsule->mutable_half_axis(), f);
      break;
    }
    case bis::v1::Shape::kBox: {
      auto* box = shape->mutable_box();
      if (box->has_half_extents()) scale_vec(box->mutable_half_extents(), f);
      break;
    }
    case bis::v1::Shape::KIND_NOT_SET:
      break;
  }
}

void scale_obstacle(bis::v1::Obstacle* obstacle, double f) {
  if (obstacle->has_shape()) scale_shape(obstacle->mutable_shape(), f);
  if (obstacle->has_position()) scale_vec(obstacle->mutable_position(), f);
  if (obstacle->has_path())
    for (auto& w : *obstacle->mutable_path()->mutable_waypoints())
      if (w.has_position()) scale_vec(w.mutable_position(), f);
}

}  // namespace

void check_scale_factor(double factor) {
  if (!(factor > 0) || !std::isfinite(factor))
    throw std::invalid_argument("--scale: expected a finite number > 0, got " +
                                format_scale_factor(factor));
}

std::string format_scale_factor(double factor) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), factor);
  if (r.ec != std::errc()) return "?";
  return std::string(buf, r.ptr);
}

void scale_scenario(bis::v1::Scenario* scenario, double factor) {
  check_scale_factor(factor);
  if (factor == 1) return;
  for (auto& agent : *scenario->mutable_agents()) scale_agent(&agent, factor);
  for (auto& obstacle : *scenario->mutable_obstacles())
    scale_obstacle(&obstacle, factor);
  if (scenario->has_noise())
    scenario->mutable_noise()->set_measurement_sigma(
        scenario->noise().measurement_sigma() * factor);
  // The benchmark's own lengths (goal tolerance, collision distance, d_s)
  // follow the world: 0 (unset) reads as 1.
  const double scale = scenario->length_scale();
  scenario->set_length_scale((scale == 0 ? 1 : scale) * factor);
  std::string source = scenario->source();
  if (!source.empty()) source += "; ";
  source += "lengths scaled by " + format_scale_factor(factor) +
            " about the world origin";
  scenario->set_source(source);
}

}  // namespace bis::host
