/// \file
/// The adapters between a plugin class and the ABI's tables: internal to
/// the SDK (bis/plugin.hpp and bis/library.hpp use them); plugins never name
/// anything here.
#ifndef BIS_DETAIL_ADAPTERS_HPP_
#define BIS_DETAIL_ADAPTERS_HPP_

#include <Eigen/Core>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <iterator>
#include <string>

#include "bis/agent.hpp"
#include "bis/control.hpp"
#include "bis/params.hpp"
#include "bis/plugin_abi.h"
#include "bis/robot_model.hpp"
#include "bis/types.hpp"

namespace bis {
namespace detail {

inline void write_message(bis_message* message, const char* text) {
  if (message == nullptr || message->text == nullptr || message->capacity == 0)
    return;
  std::snprintf(message->text, message->capacity, "%s", text);
}

// Runs fn, turning every exception into a status and message.
template <class Fn>
bis_status guarded(bis_message* message, Fn&& fn) noexcept {
  try {
    fn();
    return BIS_STATUS_OK;
  } catch (const Error& e) {
    write_message(message, e.what());
    return e.status();
  } catch (const std::exception& e) {
    write_message(message, e.what());
    return BIS_STATUS_INTERNAL;
  } catch (...) {
    write_message(message, "unknown exception");
    return BIS_STATUS_INTERNAL;
  }
}

// T's declarations: a ParamList, a C array or none at all.
template <class T>
const bis_param_decl* param_data() {
  if constexpr (requires { T::kParams; }) {
    return std::data(T::kParams);
  } else {
    return nullptr;
  }
}
template <class T>
constexpr uint32_t param_count() {
  if constexpr (requires { T::kParams; }) {
    static_assert(std::size(T::kParams) <= BIS_MAX_PARAMS,
                  "at most BIS_MAX_PARAMS parameters");
    return static_cast<uint32_t>(std::size(T::kParams));
  } else {
    return 0;
  }
}

template <class T>
bis_status create(const bis_param_value* values, uint32_t value_count,
                  void** instance, bis_message* message) noexcept {
  return guarded(message, [&] {
    Params params(param_data<T>(), param_count<T>(), values, value_count);
    *instance = new T(params);
  });
}

// The context of a plugin made at load time: the model's or class's own
// context and the declarations its Params are read against.
template <class Context>
struct BoundContext {
  const Context* context = nullptr;
  const bis_param_decl* decls = nullptr;
  uint32_t decl_count = 0;
};

template <class T, class Context>
bis_status create_in_context(const void* context, const bis_param_value* values,
                             uint32_t value_count, void** instance,
                             bis_message* message) noexcept {
  return guarded(message, [&] {
    const auto& bound = *static_cast<const BoundContext<Context>*>(context);
    Params params(bound.decls, bound.decl_count, values, value_count);
    *instance = new T(*bound.context, params);
  });
}

// The head's create of a plugin that needs its context: a host before 1.2
// calls it.
inline bis_status create_needs_context(const bis_param_value*, uint32_t,
                                       void** instance,
                                       bis_message* message) noexcept {
  *instance = nullptr;
  write_message(message,
                "this plugin is made from its library's configuration and "
                "needs a host of plugin ABI 1.2 or later");
  return BIS_STATUS_INVALID_ARGUMENT;
}

template <class T>
void destroy(void* instance) noexcept {
  delete static_cast<T*>(instance);
}

template <class T>
bis_plugin_info info(bis_kind kind, uint32_t struct_size) {
  return {BIS_ABI_MAJOR,    BIS_ABI_MINOR, struct_size, kind,
          T::kName,         T::kVersion,   T::kSummary, param_data<T>(),
          param_count<T>(), &create<T>,    &destroy<T>};
}

// The Eigen types of a robot model class T, with views of the host's
// buffers (the sizes are checked for fixed types).
template <class T>
struct RobotTypesOf : RobotTypes<T::kStateDim, T::kControlDim> {
  static constexpr int NX = T::kStateDim;
  static constexpr int NU = T::kControlDim;
  template <int R, int C>
  using View = Eigen::Map<Eigen::Matrix<double, R, C>>;
  template <int R, int C>
  using ConstView = Eigen::Map<const Eigen::Matrix<double, R, C>>;
};

template <class T>
struct RobotAdapter {
  using Ty = RobotTypesOf<T>;
  using State = typename Ty::State;
  using Control = typename Ty::Control;
  static constexpr int NX = Ty::NX;
  static constexpr int NU = Ty::NU;
  static T& self(void* p) { return *static_cast<T*>(p); }
  static int nx(void* p) {
    if constexpr (Ty::kDynamic) return self(p).state_dim();
    return NX;
  }
  static int nu(void* p) {
    if constexpr (Ty::kDynamic) return self(p).control_dim();
    return NU;
  }
  // An output of rows x cols (the dimensions matter for dynamic types only).
  template <class M>
  static M make(int rows, int cols) {
    if constexpr (M::SizeAtCompileTime == Eigen::Dynamic) {
      return M(rows, cols);
    } else {
      return M();
    }
  }
  static State state(void* p, const double* x) {
    return typename Ty::template ConstView<NX, 1>(x, nx(p));
  }

  static bis_status describe(void* p, bis_robot_description* out,
                             bis_message* m) noexcept {
    return guarded(m, [&] {
      out->state_dim = static_cast<uint32_t>(nx(p));
      out->control_dim = static_cast<uint32_t>(nu(p));
      out->workspace_dim = static_cast<uint32_t>(self(p).workspace_dim());
      out->body_count = static_cast<uint32_t>(self(p).body_count());
      out->angular_states = 0;
      if constexpr (requires { T::kAngularStates; }) {
        out->angular_states = T::kAngularStates;
      }
    });
  }
  static bis_status initial_state(void* p, double* x, bis_message* m) noexcept {
    return guarded(m, [&] {
      typename Ty::template View<NX, 1>(x, nx(p)) = self(p).initial_state();
    });
  }
  static bis_status limits(void* p, double* x_min, double* x_max, double* u_min,
                           double* u_max, bis_message* m) noexcept {
    return guarded(m, [&] {
      State xl = make<State>(nx(p), 1), xh = make<State>(nx(p), 1);
      Control ul = make<Control>(nu(p), 1), uh = make<Control>(nu(p), 1);
      self(p).limits(xl, xh, ul, uh);
      typename Ty::template View<NX, 1>(x_min, nx(p)) = xl;
      typename Ty::template View<NX, 1>(x_max, nx(p)) = xh;
      typename Ty::template View<NU, 1>(u_min, nu(p)) = ul;
      typename Ty::template View<NU, 1>(u_max, nu(p)) = uh;
    });
  }
  static bis_status dynamics(void* p, const double* x, double* f, double* g,
                             bis_message* m) noexcept {
    return guarded(m, [&] {
      typename Ty::template View<NX, 1> f_out(f, nx(p));
      typename Ty::template View<NX, NU> g_out(g, nx(p), nu(p));
      if constexpr (Ty::kDynamic) {  // straight into the host's buffers
        self(p).dynamics(state(p, x), f_out, g_out);
      } else {
        State fx;
        typename Ty::InputMatrix gx;
        self(p).dynamics(state(p, x), fx, gx);
        f_out = fx;
        g_out = gx;
      }
    });
  }
  static bis_status dynamics_jacobian(void* p, const double* x, const double* u,
                                      double* jac, bis_message* m) noexcept {
    return guarded(m, [&] {
      typename Ty::template View<NX, NX> out(jac, nx(p), nx(p));
      const Control control = typename Ty::template ConstView<NU, 1>(u, nu(p));
      if constexpr (Ty::kDynamic) {
        self(p).dynamics_jacobian(state(p, x), control, out);
      } else {
        typename Ty::StateMatrix a;
        self(p).dynamics_jacobian(state(p, x), control, a);
        out = a;
      }
    });
  }
  static bis_status project_state(void* p, double* x, bis_message* m) noexcept {
    return guarded(m, [&] {
      State s = state(p, x);
      self(p).project_state(s);
      typename Ty::template View<NX, 1>(x, nx(p)) = s;
    });
  }
  static bis_status bodies(void* p, bis_body* out, bis_message* m) noexcept {
    return guarded(m, [&] { self(p).bodies(out); });
  }
  static bis_status body_poses(void* p, const double* x, bis_segment* poses,
                               bis_message* m) noexcept {
    return guarded(m, [&] { self(p).body_poses(state(p, x), poses); });
  }
  static bis_status point_jacobian(void* p, const double* x, uint32_t body,
                                   const double* point, double* velocity,
                                   double* jac, bis_message* m) noexcept {
    return guarded(m, [&] {
      if (body >= static_cast<uint32_t>(self(p).body_count()))
        throw Error(BIS_STATUS_INVALID_ARGUMENT, "body index out of range");
      Vec3 v;
      typename Ty::template View<6, NX> out(jac, 6, nx(p));
      if constexpr (Ty::kDynamic) {
        self(p).point_jacobian(state(p, x), static_cast<int>(body),
                               Eigen::Map<const Vec3>(point), v, out);
      } else {
        typename Ty::PointJacobian j;
        self(p).point_jacobian(state(p, x), static_cast<int>(body),
                               Eigen::Map<const Vec3>(point), v, j);
        out = j;
      }
      Eigen::Map<Vec3>{velocity} = v;
    });
  }
  static bis_status end_effector(void* p, const double* x, double* position,
                                 double* velocity, bis_message* m) noexcept {
    return guarded(m, [&] {
      Vec3 pos, vel;
      self(p).end_effector(state(p, x), pos, vel);
      Eigen::Map<Vec3>{position} = pos;
      Eigen::Map<Vec3>{velocity} = vel;
    });
  }
  static bis_status control_metric(void* p, const double* x, double* q,
                                   bis_message* m) noexcept {
    return guarded(m, [&] {
      auto metric = make<typename Ty::Metric>(nu(p), nu(p));
      self(p).control_metric(state(p, x), metric);
      typename Ty::template View<NU, NU>(q, nu(p), nu(p)) = metric;
    });
  }
  static bis_status body_frames(void* p, const double* x, bis_frame* frames,
                                bis_message* m) noexcept {
    return guarded(m, [&] { self(p).body_frames(state(p, x), frames); });
  }
  static bis_status body_mesh(void* p, uint32_t body, bis_mesh* mesh,
                              bis_message* m) noexcept {
    return guarded(m, [&] {
      if (body >= static_cast<uint32_t>(self(p).body_count()))
        throw Error(BIS_STATUS_INVALID_ARGUMENT, "body index out of range");
      self(p).body_mesh(static_cast<int>(body), mesh);
    });
  }
  static bis_status reference_control(void* p, const double* x,
                                      const double* goal_position,
                                      const double* goal_velocity, double* u0,
                                      bis_message* m) noexcept {
    return guarded(m, [&] {
      typename Ty::template View<NU, 1>(u0, nu(p)) = self(p).reference_control(
          state(p, x), Eigen::Map<const Vec3>(goal_position),
          Eigen::Map<const Vec3>(goal_velocity));
    });
  }
};

// The robot table of T with the given head: every function but create and
// destroy (which the head holds) comes from RobotAdapter<T>.
template <class T>
bis_robot_plugin robot_table(const bis_plugin_info& head) {
  using A = RobotAdapter<T>;
  using Metric = typename RobotTypesOf<T>::Metric;
  using MetricFn = bis_status (*)(void*, const double*, double*, bis_message*);
  constexpr MetricFn metric_fn = [] {
    // Only a model that declares the metric instantiates the adapter's call.
    if constexpr (requires(const T& t, const typename RobotTypesOf<T>::State& x,
                           Metric& q) { t.control_metric(x, q); })
      return MetricFn{&A::control_metric};
    else
      return MetricFn{nullptr};
  }();
  using FramesFn =
      bis_status (*)(void*, const double*, bis_frame*, bis_message*);
  constexpr FramesFn frames_fn = [] {
    if constexpr (requires(const T& t, const typename RobotTypesOf<T>::State& x,
                           bis_frame* f) { t.body_frames(x, f); })
      return FramesFn{&A::body_frames};
    else
      return FramesFn{nullptr};
  }();
  using MeshFn = bis_status (*)(void*, uint32_t, bis_mesh*, bis_message*);
  constexpr MeshFn mesh_fn = [] {
    if constexpr (requires(const T& t, int body, bis_mesh* m) {
                    t.body_mesh(body, m);
                  })
      return MeshFn{&A::body_mesh};
    else
      return MeshFn{nullptr};
  }();
  return {head,
          &A::describe,
          &A::initial_state,
          &A::limits,
          &A::dynamics,
          &A::dynamics_jacobian,
          &A::project_state,
          &A::bodies,
          &A::body_poses,
          &A::point_jacobian,
          &A::end_effector,
          &A::reference_control,
          metric_fn,
          nullptr,
          nullptr,
          frames_fn,
          mesh_fn};
}

template <class T>
struct ControllerAdapter {
  static bis_status compute_control(void* p, const bis_control_input* in,
                                    bis_control_output* out,
                                    bis_message* m) noexcept {
    return guarded(m, [&] {
      if (in == nullptr || out == nullptr || in->pair_count == 0)
        throw Error(BIS_STATUS_INVALID_ARGUMENT, "no input or no pairs");
      // A host of an older minor version passes shorter structs: the 1.0
      // fields are required, later ones are read only when present
      // (ControlInput::has_metric).
      if (in->struct_size < offsetof(bis_control_input, metric) ||
          out->struct_size < sizeof(bis_control_output))
        throw Error(BIS_STATUS_INVALID_ARGUMENT, "input or output too small");
      if (in->state_dim == 0 || in->control_dim == 0 ||
          in->state_dim > BIS_MAX_STATE_DIM ||
          in->control_dim > BIS_MAX_CONTROL_DIM)
        throw Error(BIS_STATUS_INVALID_ARGUMENT,
                    "state or control dimension outside 1.." +
                        std::to_string(BIS_MAX_STATE_DIM));
      if (in->pair_count > BIS_MAX_PAIRS)
        throw Error(BIS_STATUS_INVALID_ARGUMENT,
                    "more than " + std::to_string(BIS_MAX_PAIRS) + " pairs");
      ControlInput input(*in);
      ControlOutput output(*out, input.control_dim());
      output.reset(input);
      static_cast<T*>(p)->compute_control(input, output);
    });
  }
};

template <class T>
struct AgentAdapter {
  static bis_status act(void* p, const bis_agent_input* in, double* accel,
                        bis_message* m) noexcept {
    return guarded(m, [&] {
      if (in == nullptr || accel == nullptr)
        throw Error(BIS_STATUS_INVALID_ARGUMENT, "no input or output");
      const int n = static_cast<int>(in->dim);
      if (n < 1 || n > 3) throw Error(BIS_STATUS_INVALID_ARGUMENT, "bad dim");
      const AgentInput input(*in);
      T& agent = *static_cast<T*>(p);
      Vec3 a;
      if constexpr (requires { agent.act(input); }) {
        a = agent.act(input);
      } else {  // the 1.0 form, which sees only its own ball
        a = agent.act(n, input.position, input.velocity, input.goal_position,
                      input.goal_velocity, input.standard_normals);
      }
      for (int i = 0; i < n; ++i) accel[i] = a[i];
    });
  }
};

}  // namespace detail
}  // namespace bis

#endif  // BIS_DETAIL_ADAPTERS_HPP_
