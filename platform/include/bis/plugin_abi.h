/*
 * The bis plugin ABI: the C boundary between the host and every plugin.
 *
 * A plugin library exports one function, `bis_plugin_library`, that returns a
 * const table listing the plugins it holds. Every table starts with
 * abi_major, abi_minor and struct_size, so that a host can refuse a library
 * built against another major version and treat fields beyond struct_size as
 * absent (fields are only ever appended within one major version).
 *
 * Rules of the boundary:
 *  - Only C types cross it: no C++ object, exception, STL container, Eigen
 *    type or protobuf message.
 *  - All arrays are caller-owned `double` buffers whose dimensions are given
 *    by the robot description. Matrices are column-major (Eigen's default).
 *  - Every call returns a bis_status and may write a NUL-terminated message
 *    into the caller's buffer (which may be NULL).
 *  - An instance (from create) is used by one thread at a time; distinct
 *    instances may be used concurrently.
 *
 * Versioning: BIS_ABI_MAJOR changes when a field is removed, reordered or
 * changes meaning; BIS_ABI_MINOR changes when a field is appended.
 * 1.1 appended bis_robot_plugin.control_metric and bis_control_input.metric;
 * both are optional, so 1.0 plugins and hosts keep working with 1.1 ones.
 */
#ifndef BIS_PLUGIN_ABI_H_
#define BIS_PLUGIN_ABI_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define BIS_ABI_MAJOR 1u
#define BIS_ABI_MINOR 1u

/* Name of the one symbol every plugin library exports. */
#define BIS_ENTRY_SYMBOL "bis_plugin_library"

#if defined(_WIN32)
#define BIS_PLUGIN_EXPORT __declspec(dllexport)
#else
#define BIS_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

/* Result of every call. */
typedef int32_t bis_status;
#define BIS_STATUS_OK 0
#define BIS_STATUS_INVALID_ARGUMENT 1
#define BIS_STATUS_NUMERICAL_FAILURE 2
#define BIS_STATUS_INTERNAL 3

/* What a plugin is. */
typedef int32_t bis_kind;
#define BIS_KIND_ROBOT 1
#define BIS_KIND_CONTROLLER 2
#define BIS_KIND_AGENT 3

/* Caller-owned buffer for a human-readable message. */
typedef struct bis_message {
  char* text;      /* NUL-terminated on return when capacity > 0 */
  size_t capacity; /* bytes available in text, including the NUL */
} bis_message;

/* Parameter types. Every value travels as a double:
 * REAL as is, INTEGER and BOOL (0/1) as whole numbers, CHOICE as the index
 * into the '|'-separated `choices` list. */
typedef int32_t bis_param_type;
#define BIS_PARAM_REAL 0
#define BIS_PARAM_INTEGER 1
#define BIS_PARAM_BOOL 2
#define BIS_PARAM_CHOICE 3

/* A declared parameter: the host validates experiments against these before
 * anything runs. Ranges are inclusive. */
typedef struct bis_param_decl {
  const char* name;
  bis_param_type type;
  double default_value;
  double min_value;
  double max_value;
  const char* choices; /* CHOICE only: e.g. "zeroing_barrier|safety_index" */
  const char* doc;     /* one line */
} bis_param_decl;

/* A parameter value handed to create(). Names not given take their default. */
typedef struct bis_param_value {
  const char* name;
  double value;
} bis_param_value;

/* Common head of every plugin table. */
typedef struct bis_plugin_info {
  uint32_t abi_major;
  uint32_t abi_minor;
  uint32_t struct_size; /* sizeof the whole kind-specific table */
  bis_kind kind;
  const char* name;    /* unique among loaded plugins, [a-z0-9_]+ */
  const char* version; /* the plugin's own version, e.g. "1.0.0" */
  const char* summary; /* one line */
  const bis_param_decl* params;
  uint32_t param_count;
  /* Makes an instance. params holds only explicitly given values, already
   * checked by the host against the declarations. */
  bis_status (*create)(const bis_param_value* params, uint32_t param_count,
                       void** instance, bis_message* message);
  void (*destroy)(void* instance);
} bis_plugin_info;

/* ---------------------------------------------------------------- robots */

#define BIS_SHAPE_SPHERE 0
#define BIS_SHAPE_CAPSULE 1

typedef struct bis_robot_description {
  uint32_t state_dim;     /* n_x */
  uint32_t control_dim;   /* n_u */
  uint32_t workspace_dim; /* 2 (planar: all z are 0) or 3 */
  uint32_t body_count;
  /* Bit i set: state component i is an angle kept in (-pi, pi], so the host
   * wraps differences of it (estimation innovations, finite differences). */
  uint64_t angular_states;
} bis_robot_description;

/* A rigid body for collision geometry. A sphere is centred at its segment's
 * first point; a capsule is the set of points within radius of its segment. */
typedef struct bis_body {
  int32_t shape;
  double radius;
} bis_body;

/* Pose of one body in the world: the segment [a, b] (a == b for a sphere). */
typedef struct bis_segment {
  double a[3];
  double b[3];
} bis_segment;

typedef struct bis_robot_plugin {
  bis_plugin_info info;
  bis_status (*describe)(void* self, bis_robot_description* out,
                         bis_message* message);
  /* x: n_x. */
  bis_status (*initial_state)(void* self, double* x, bis_message* message);
  /* Box limits on state and control (n_x and n_u each); +-inf where none. */
  bis_status (*limits)(void* self, double* x_min, double* x_max, double* u_min,
                       double* u_max, bis_message* message);
  /* x_dot = f(x) + g(x) u. f: n_x; g: n_x x n_u column-major. */
  bis_status (*dynamics)(void* self, const double* x, double* f, double* g,
                         bis_message* message);
  /* d(f(x) + g(x) u)/dx at (x, u), n_x x n_x column-major (for estimation). */
  bis_status (*dynamics_jacobian)(void* self, const double* x, const double* u,
                                  double* jacobian, bis_message* message);
  /* Projects x, in place, onto the admissible set beyond the box limits
   * (for example an end-effector speed limit). */
  bis_status (*project_state)(void* self, double* x, bis_message* message);
  /* bodies: body_count entries. */
  bis_status (*bodies)(void* self, bis_body* bodies, bis_message* message);
  /* poses: body_count entries, in world coordinates. */
  bis_status (*body_poses)(void* self, const double* x, bis_segment* poses,
                           bis_message* message);
  /* h' at a material point of one body: `point` is a world point on the
   * body's segment at state x; writes its velocity (3) and the Jacobian of
   * [c_r; c_r_dot] with respect to x (6 x n_x column-major), the point held
   * fixed on the body. */
  bis_status (*point_jacobian)(void* self, const double* x, uint32_t body,
                               const double* point, double* velocity,
                               double* jacobian, bis_message* message);
  /* End-effector position and velocity (3 each). */
  bis_status (*end_effector)(void* self, const double* x, double* position,
                             double* velocity, bis_message* message);
  /* Reference control u0 (n_u) toward a goal (3 + 3), from measured x. */
  bis_status (*reference_control)(void* self, const double* x,
                                  const double* goal_position,
                                  const double* goal_velocity, double* u0,
                                  bis_message* message);
  /* Since 1.1, optional (NULL, or beyond struct_size: the model declares
   * none). The weight Q (n_u x n_u column-major, symmetric positive
   * semi-definite) by which the model compares two controls at x: the
   * distance of u from u0 is (u - u0)^T Q (u - u0). A redundant arm declares
   * J_ee^T J_ee (the squared difference of the end-effector accelerations
   * the two controls cause); models whose every control channel moves the
   * end effector leave it NULL. */
  bis_status (*control_metric)(void* self, const double* x, double* metric,
                               bis_message* message);
} bis_robot_plugin;

/* ----------------------------------------------------------- controllers */

/* One robot-obstacle pair as the host measured it. */
typedef struct bis_obstacle_pair {
  double distance;      /* d = |c_r - c_o| */
  double distance_rate; /* d_dot */
  double robot_point[3];
  double robot_point_velocity[3];
  double obstacle_point[3];
  double obstacle_point_velocity[3];
  double obstacle_point_acceleration[3]; /* estimated; 0 when unknown */
  uint32_t body;                         /* robot body holding c_r */
  const double* jacobian;       /* 6 x n_x column-major: d[c_r; c_r_dot]/dx */
  const double* obstacle_state; /* the obstacle's estimated state */
  uint32_t obstacle_state_dim;
} bis_obstacle_pair;

typedef struct bis_control_input {
  uint32_t struct_size;
  uint32_t state_dim;
  uint32_t control_dim;
  double dt;
  const double* x;  /* estimated robot state, n_x */
  const double* u0; /* reference control, n_u */
  const double* f;  /* f(x), n_x */
  const double* g;  /* g(x), n_x x n_u column-major */
  const double* u_min;
  const double* u_max;
  /* One pair per human or obstacle of the world (the closest points over
   * all robot bodies), nearest first: pairs[0] is the nearest. A controller
   * that reads only pairs[0] sees only the nearest entity. */
  uint32_t pair_count; /* >= 1, at most 32 */
  const bis_obstacle_pair* pairs;
  /* Since 1.1 (read it only when struct_size covers it): the robot model's
   * control_metric at x (n_u x n_u column-major), or NULL when the model
   * declares none. */
  const double* metric;
} bis_control_input;

#define BIS_SOLVER_NOT_RUN 0
#define BIS_SOLVER_OPTIMAL 1
#define BIS_SOLVER_INFEASIBLE 2

typedef struct bis_control_output {
  uint32_t struct_size;
  double* u; /* n_u, to fill */
  /* The energy function at the critical pair, for the unified-framework
   * decomposition the host records: phi, L_f phi, L_g phi (n_u) and the
   * slack xi of the constraint phi_dot <= xi (0 for methods without one). */
  double* lg_phi; /* n_u, to fill */
  double phi;
  double lf_phi;
  double slack;
  /* Index into pairs of the pair the diagnostics above describe (< pair_count;
   * another value fails the episode); the host maps it to its entity. */
  uint32_t critical_pair;
  int32_t intervened; /* 1 when u differs from u0 by the method's rule */
  uint32_t active_constraints;
  int32_t solver_status; /* BIS_SOLVER_* */
} bis_control_output;

typedef struct bis_controller_plugin {
  bis_plugin_info info;
  bis_status (*compute_control)(void* self, const bis_control_input* input,
                                bis_control_output* output,
                                bis_message* message);
} bis_controller_plugin;

/* ---------------------------------------------------------------- agents */

/* A policy for a ball agent (a human): acceleration toward its goal. */
typedef struct bis_agent_input {
  uint32_t struct_size;
  uint32_t dim; /* 2 or 3 */
  double dt;
  const double* position;
  const double* velocity;
  const double* goal_position;
  const double* goal_velocity;
  const double* standard_normals; /* dim draws of N(0, 1) from the episode */
} bis_agent_input;

typedef struct bis_agent_plugin {
  bis_plugin_info info;
  bis_status (*act)(void* self, const bis_agent_input* input,
                    double* acceleration, bis_message* message);
} bis_agent_plugin;

/* ---------------------------------------------------------------- library */

typedef struct bis_library {
  uint32_t abi_major;
  uint32_t abi_minor;
  uint32_t struct_size;
  uint32_t plugin_count;
  const bis_plugin_info* const* plugins;
} bis_library;

typedef const bis_library* (*bis_library_entry)(void);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* BIS_PLUGIN_ABI_H_ */
