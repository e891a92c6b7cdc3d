/**
 * \file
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
 * 1.2 appended: the library configuration entry (BIS_CONFIGURED_ENTRY_SYMBOL)
 * and a context-taking create at the end of every kind's table, so one
 * library serves many models or classes; the data files a library declares
 * it read (bis_library.data_files); the mesh body shape with its full pose
 * (bis_robot_plugin.body_frames, body_mesh); the scenario's length scale in
 * the controller and agent inputs; the robot and the other entities in the
 * agent input. Every 1.2 field is optional for both sides.
 *
 * C++ plugins rarely use this header directly: bis/plugin.hpp builds these
 * tables from a plain class.
 */
#ifndef BIS_PLUGIN_ABI_H_
#define BIS_PLUGIN_ABI_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Major ABI version; the host refuses a library or plugin with another. */
#define BIS_ABI_MAJOR 1u
/** Minor ABI version, incremented when fields are appended. */
#define BIS_ABI_MINOR 2u

/* Limits, declared once here: the host's loader refuses a plugin beyond
 * them, and the SDK sizes its fixed-capacity types by them. */
/** Largest state dimension n_x of a robot model. */
#define BIS_MAX_STATE_DIM 16u
/** Largest control dimension n_u of a robot model. */
#define BIS_MAX_CONTROL_DIM 16u
/** Most entities (humans and obstacles) of one world: the pairs of a
 * controller's input, the neighbours of an agent's plus one. */
#define BIS_MAX_PAIRS 32u
/** Most half-space constraints of one projection (one per pair). */
#define BIS_MAX_CONSTRAINTS 32u
/** Most parameters one plugin declares. */
#define BIS_MAX_PARAMS 64u

/** Name of the one symbol every plugin library exports. */
#define BIS_ENTRY_SYMBOL "bis_plugin_library"
/** Name of an optional second symbol, a bis_library_error function: when
 * the entry function returns NULL (a library whose plugins come from files
 * it reads, and one of them is unusable), the host prints the line it
 * returns. */
#define BIS_ENTRY_ERROR_SYMBOL "bis_plugin_library_error"

/** Name of an optional third symbol (since 1.2), a
 * bis_library_configured_entry: when the library exports it, the host calls
 * it instead of BIS_ENTRY_SYMBOL, with its configuration for libraries (the
 * robot description files, Python classes and package paths the user named),
 * so that a library can list its plugins from it. BIS_ENTRY_SYMBOL is still
 * required: it is how a file is recognised as a bis library, and what a 1.0
 * or 1.1 host calls. */
#define BIS_CONFIGURED_ENTRY_SYMBOL "bis_plugin_library_configured"

/** Exports the entry function from a library built with hidden visibility. */
#if defined(_WIN32)
#define BIS_PLUGIN_EXPORT __declspec(dllexport)
#else
#define BIS_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

/** Result of every call: one of the BIS_STATUS_* codes. */
typedef int32_t bis_status;
/** Success; the outputs are written. */
#define BIS_STATUS_OK 0
/** The arguments, parameters or input buffers are unusable. */
#define BIS_STATUS_INVALID_ARGUMENT 1
/** A computation failed numerically (for example an unsolvable problem). */
#define BIS_STATUS_NUMERICAL_FAILURE 2
/** Any other failure, for example an unexpected exception. */
#define BIS_STATUS_INTERNAL 3

/** What a plugin is: one of the BIS_KIND_* codes. */
typedef int32_t bis_kind;
/** A robot model: the table is a bis_robot_plugin. */
#define BIS_KIND_ROBOT 1
/** A safe controller: the table is a bis_controller_plugin. */
#define BIS_KIND_CONTROLLER 2
/** A policy for a ball agent (a human): the table is a bis_agent_plugin. */
#define BIS_KIND_AGENT 3

/** Caller-owned buffer for a human-readable message. */
typedef struct bis_message {
  char* text;      /**< NUL-terminated on return when capacity > 0 */
  size_t capacity; /**< bytes available in text, including the NUL */
} bis_message;

/** Parameter types. Every value travels as a double:
 * REAL as is, INTEGER and BOOL (0/1) as whole numbers, CHOICE as the index
 * into the '|'-separated `choices` list. */
typedef int32_t bis_param_type;
/** A real number in [min_value, max_value]. */
#define BIS_PARAM_REAL 0
/** A whole number in [min_value, max_value]. */
#define BIS_PARAM_INTEGER 1
/** A flag: 0 (false) or 1 (true). */
#define BIS_PARAM_BOOL 2
/** One of the names in `choices`, travelling as its 0-based index. */
#define BIS_PARAM_CHOICE 3

/** A declared parameter: the host validates experiments against these before
 * anything runs. Ranges are inclusive. */
typedef struct bis_param_decl {
  /** Unique within the plugin, [a-z0-9_]+ (checked when loaded). */
  const char* name;
  bis_param_type type; /**< BIS_PARAM_* */
  /** Value when none is given; within [min_value, max_value]. */
  double default_value;
  /** Smallest allowed REAL or INTEGER value (BOOL: 0; CHOICE: 0). */
  double min_value;
  /** Largest allowed REAL or INTEGER value (BOOL: 1; CHOICE: count - 1). */
  double max_value;
  /** CHOICE only: the '|'-separated names, for example
   * "zeroing_barrier|safety_index" (unused by other types). */
  const char* choices;
  const char* doc; /**< one line */
} bis_param_decl;

/** A parameter value handed to create(); names not given take their
 * default. */
typedef struct bis_param_value {
  const char* name; /**< a declared parameter's name */
  double value;     /**< encoded as its bis_param_type says */
} bis_param_value;

/** Since 1.2: the context-taking create every kind's table may end with.
 * The host calls it, when the table is long enough to hold it and it is
 * not NULL, in place of the head's create, passing the table's `context`:
 * so one library serves many models or classes (one per description file,
 * one per Python class) without an entry point per plugin. The head's
 * create must still be set (a 1.0 or 1.1 host calls it); a plugin that needs
 * its context may make it fail with a message naming ABI 1.2. */
typedef bis_status (*bis_create_in_context_fn)(const void* context,
                                               const bis_param_value* params,
                                               uint32_t param_count,
                                               void** instance,
                                               bis_message* message);

/** Common head of every plugin table. All strings and the params array are
 * the plugin's, and must stay valid while its library is loaded. */
typedef struct bis_plugin_info {
  uint32_t abi_major;           /**< BIS_ABI_MAJOR the plugin was built with */
  uint32_t abi_minor;           /**< BIS_ABI_MINOR the plugin was built with */
  uint32_t struct_size;         /**< sizeof the whole kind-specific table */
  bis_kind kind;                /**< BIS_KIND_*: which table this head starts */
  const char* name;             /**< unique among loaded plugins, [a-z0-9_]+ */
  const char* version;          /**< the plugin's own version, like "1.0.0" */
  const char* summary;          /**< one line */
  const bis_param_decl* params; /**< param_count declarations */
  uint32_t param_count;         /**< entries in params */
  /** Makes an instance. params holds only explicitly given values, already
   * checked by the host against the declarations. Writes the new instance
   * to *instance; the host treats any status but OK, or a NULL *instance,
   * as a failure. */
  bis_status (*create)(const bis_param_value* params, uint32_t param_count,
                       void** instance, bis_message* message);
  /** Frees an instance that create made; called once per instance. */
  void (*destroy)(void* instance);
} bis_plugin_info;

/* ---------------------------------------------------------------- robots */

/** bis_body::shape: a sphere centred at its segment's first point. */
#define BIS_SHAPE_SPHERE 0
/** bis_body::shape: the points within radius of its segment. */
#define BIS_SHAPE_CAPSULE 1
/** bis_body::shape (since 1.2): a triangle mesh in the body's own frame
 * (bis_robot_plugin::body_mesh), placed by its full pose
 * (bis_robot_plugin::body_frames), inflated by radius. body_poses gives it
 * the segment [o, o] at its frame's origin o. */
#define BIS_SHAPE_MESH 2

/** A robot model's dimensions, which size every other buffer of its calls. */
typedef struct bis_robot_description {
  uint32_t state_dim;     /**< n_x */
  uint32_t control_dim;   /**< n_u */
  uint32_t workspace_dim; /**< 2 (planar: all z are 0) or 3 */
  uint32_t body_count;    /**< collision bodies, >= 1 */
  /** Bit i set: state component i is an angle kept in (-pi, pi], so the host
   * wraps differences of it (estimation innovations, finite differences). */
  uint64_t angular_states;
} bis_robot_description;

/** A rigid body for collision geometry. A sphere is centred at its segment's
 * first point; a capsule is the set of points within radius of its segment. */
typedef struct bis_body {
  int32_t shape; /**< BIS_SHAPE_* */
  double radius; /**< in m, >= 0 */
} bis_body;

/** Pose of one body in the world: the segment [a, b] (a == b for a sphere). */
typedef struct bis_segment {
  double a[3]; /**< first end, world coordinates (m) */
  double b[3]; /**< second end, world coordinates (m) */
} bis_segment;

/** The full pose of a body (since 1.2): p_world = rotation * p_body + origin.
 */
typedef struct bis_frame {
  double rotation[9]; /**< body to world, 3 x 3 column-major, orthonormal */
  double origin[3];   /**< the body frame's origin in the world (m) */
} bis_frame;

/** A body's triangle mesh (since 1.2), in the body's frame. The arrays are
 * the plugin's, valid while the instance lives. */
typedef struct bis_mesh {
  uint32_t vertex_count;     /**< entries of vertices / 3, >= 3 */
  const double* vertices;    /**< 3 x vertex_count, x y z per vertex (m) */
  uint32_t triangle_count;   /**< entries of triangles / 3, >= 1 */
  const uint32_t* triangles; /**< 3 x triangle_count vertex indices */
} bis_mesh;

/** The table of a robot model (kind BIS_KIND_ROBOT). Every function takes
 * the instance from create as self, reads and writes caller-owned buffers
 * sized by describe, and may write a message. */
typedef struct bis_robot_plugin {
  bis_plugin_info info; /**< common head */
  /** Writes the dimensions; the host calls it once per instance. */
  bis_status (*describe)(void* self, bis_robot_description* out,
                         bis_message* message);
  /** x: n_x. */
  bis_status (*initial_state)(void* self, double* x, bis_message* message);
  /** Box limits on state and control (n_x and n_u each); +-inf where none.
   * The host clips the state and the applied control to them. */
  bis_status (*limits)(void* self, double* x_min, double* x_max, double* u_min,
                       double* u_max, bis_message* message);
  /** x_dot = f(x) + g(x) u. f: n_x; g: n_x x n_u column-major. */
  bis_status (*dynamics)(void* self, const double* x, double* f, double* g,
                         bis_message* message);
  /** d(f(x) + g(x) u)/dx at (x, u), n_x x n_x column-major (for the
   * host's state estimation). */
  bis_status (*dynamics_jacobian)(void* self, const double* x, const double* u,
                                  double* jacobian, bis_message* message);
  /** Projects x, in place, onto the admissible set beyond the box limits
   * (for example an end-effector speed limit). */
  bis_status (*project_state)(void* self, double* x, bis_message* message);
  /** bodies: body_count entries. */
  bis_status (*bodies)(void* self, bis_body* bodies, bis_message* message);
  /** poses: body_count entries, in world coordinates. */
  bis_status (*body_poses)(void* self, const double* x, bis_segment* poses,
                           bis_message* message);
  /** h' at a material point of one body: `point` is a world point on the
   * body's segment at state x; writes its velocity (3) and the Jacobian of
   * [c_r; c_r_dot] with respect to x (6 x n_x column-major), the point held
   * fixed on the body. */
  bis_status (*point_jacobian)(void* self, const double* x, uint32_t body,
                               const double* point, double* velocity,
                               double* jacobian, bis_message* message);
  /** End-effector position and velocity (3 each). */
  bis_status (*end_effector)(void* self, const double* x, double* position,
                             double* velocity, bis_message* message);
  /** Reference control u0 (n_u) toward a goal (3 + 3), from measured x. */
  bis_status (*reference_control)(void* self, const double* x,
                                  const double* goal_position,
                                  const double* goal_velocity, double* u0,
                                  bis_message* message);
  /** Since 1.1, optional (NULL, or beyond struct_size: the model declares
   * none). The weight Q (n_u x n_u column-major, symmetric positive
   * semi-definite) by which the model compares two controls at x: the
   * distance of u from u0 is (u - u0)^T Q (u - u0). A redundant arm declares
   * J_ee^T J_ee (the squared difference of the end-effector accelerations
   * the two controls cause); models whose every control channel moves the
   * end effector leave it NULL. */
  bis_status (*control_metric)(void* self, const double* x, double* metric,
                               bis_message* message);
  /** Since 1.2, optional: the context passed to create_in_context. */
  const void* context;
  /** Since 1.2, optional: see bis_create_in_context_fn. */
  bis_create_in_context_fn create_in_context;
  /** Since 1.2, optional (required when a body is a BIS_SHAPE_MESH): the
   * full pose of every body at x, body_count entries. For a sphere or a
   * capsule the frame's origin is its segment's first point and the
   * rotation's third column points along the segment. */
  bis_status (*body_frames)(void* self, const double* x, bis_frame* frames,
                            bis_message* message);
  /** Since 1.2, optional (required when a body is a BIS_SHAPE_MESH): the
   * mesh of body `body`, whose arrays stay valid while the instance lives. */
  bis_status (*body_mesh)(void* self, uint32_t body, bis_mesh* mesh,
                          bis_message* message);
} bis_robot_plugin;

/* ----------------------------------------------------------- controllers */

/** One robot-obstacle pair as the host measured it: c_r is the robot's point
 * closest to the obstacle, c_o the obstacle's point closest to the robot
 * (world coordinates; lengths in m, time in s). */
typedef struct bis_obstacle_pair {
  double distance;                   /**< d = |c_r - c_o| */
  double distance_rate;              /**< d_dot */
  double robot_point[3];             /**< c_r */
  double robot_point_velocity[3];    /**< c_r_dot, c_r held fixed on its body */
  double obstacle_point[3];          /**< c_o */
  double obstacle_point_velocity[3]; /**< c_o_dot */
  double obstacle_point_acceleration[3]; /**< estimated; 0 when unknown */
  uint32_t body;                         /**< robot body holding c_r */
  const double* jacobian; /**< 6 x n_x column-major: d[c_r; c_r_dot]/dx */
  /** The obstacle's state as the robot sees it, obstacle_state_dim entries
   * (the host passes its centre's position, then velocity: 6). */
  const double* obstacle_state;
  uint32_t obstacle_state_dim; /**< entries in obstacle_state */
} bis_obstacle_pair;

/** What a controller gets each frame. Every pointer is the host's and valid
 * only during the call. */
typedef struct bis_control_input {
  /** sizeof the host's struct: a 1.0 host's ends before metric. */
  uint32_t struct_size;
  uint32_t state_dim;   /**< n_x */
  uint32_t control_dim; /**< n_u */
  double dt;            /**< frame period (s) */
  const double* x;      /**< estimated robot state, n_x */
  const double* u0;     /**< reference control, n_u */
  const double* f;      /**< f(x), n_x */
  const double* g;      /**< g(x), n_x x n_u column-major */
  /** Lower control limits, n_u (-inf where none); the host clips u to them. */
  const double* u_min;
  /** Upper control limits, n_u (+inf where none); the host clips u to them. */
  const double* u_max;
  /* One pair per human or obstacle of the world (the closest points over
   * all robot bodies), nearest first: pairs[0] is the nearest. A controller
   * that reads only pairs[0] sees only the nearest entity. */
  uint32_t pair_count; /**< 1 to BIS_MAX_PAIRS: one per human or obstacle */
  /** pair_count pairs, nearest first (closest points over all bodies). */
  const bis_obstacle_pair* pairs;
  /** Since 1.1 (read it only when struct_size covers it): the robot model's
   * control_metric at x (n_u x n_u column-major), or NULL when the model
   * declares none. */
  const double* metric;
  /** Since 1.2 (read it only when struct_size covers it; else 1): the
   * scenario's length_scale, by which the benchmark's own lengths (goal
   * tolerance, collision distance) are scaled; a method's length parameters
   * are the experiment's, never scaled by the host. */
  double length_scale;
} bis_control_input;

/** bis_control_output::solver_status: the method ran no solver. */
#define BIS_SOLVER_NOT_RUN 0
/** bis_control_output::solver_status: the solver found its optimum. */
#define BIS_SOLVER_OPTIMAL 1
/** bis_control_output::solver_status: no control satisfies the constraints
 * (the host counts the frame as infeasible). */
#define BIS_SOLVER_INFEASIBLE 2

/** What a controller writes each frame. Besides u it reports the energy
 * function phi at its critical pair (phi, L_f phi, L_g phi and the slack xi
 * of the constraint phi_dot <= xi), from which the host records the
 * unified-framework decomposition. */
typedef struct bis_control_output {
  uint32_t struct_size; /**< sizeof the host's struct */
  double* u;            /**< n_u, to fill (must be finite) */
  /* The energy function at the critical pair, for the unified-framework
   * decomposition the host records: phi, L_f phi, L_g phi (n_u) and the
   * slack xi of the constraint phi_dot <= xi (0 for methods without one). */
  double* lg_phi; /**< L_g phi, n_u, to fill */
  double phi;     /**< phi */
  double lf_phi;  /**< L_f phi */
  double slack;   /**< xi of phi_dot <= xi (0 for methods without one) */
  /** Index into pairs of the pair the diagnostics above describe, below
   * pair_count (another value fails the episode); the host maps it to its
   * entity. */
  uint32_t critical_pair;
  int32_t intervened; /**< 1 when u differs from u0 by the method's rule */
  /** Constraints the method enforced this frame (diagnostic; the host does
   * not read it). */
  uint32_t active_constraints;
  int32_t solver_status; /**< BIS_SOLVER_* */
} bis_control_output;

/** The table of a controller (kind BIS_KIND_CONTROLLER). */
typedef struct bis_controller_plugin {
  bis_plugin_info info; /**< common head */
  /** Computes one frame's control: reads input, writes output. */
  bis_status (*compute_control)(void* self, const bis_control_input* input,
                                bis_control_output* output,
                                bis_message* message);
  /** Since 1.2, optional: the context passed to create_in_context. */
  const void* context;
  /** Since 1.2, optional: see bis_create_in_context_fn. */
  bis_create_in_context_fn create_in_context;
} bis_controller_plugin;

/* ---------------------------------------------------------------- agents */

/** bis_neighbour::kind: another human. */
#define BIS_NEIGHBOUR_HUMAN 0
/** bis_neighbour::kind: a static or scripted obstacle. */
#define BIS_NEIGHBOUR_OBSTACLE 1

/** Another entity of the agent's world, as it truly is this frame. */
typedef struct bis_neighbour {
  double position[3]; /**< its centre (m) */
  double velocity[3]; /**< its centre's velocity (m/s) */
  /** Radius of the smallest sphere about position that holds its shape
   * (0 for a point-like human), m. */
  double radius;
  int32_t kind; /**< BIS_NEIGHBOUR_* */
} bis_neighbour;

/** What an agent policy gets each frame: its ball agent's (a human's) state
 * and goal, from which it chooses an acceleration toward the goal; since
 * 1.2 also the robot and the other entities, as they truly are (an agent
 * is the world's, not the robot's: it sees no estimate). */
typedef struct bis_agent_input {
  uint32_t struct_size;           /**< sizeof the host's struct */
  uint32_t dim;                   /**< 2 or 3 */
  double dt;                      /**< frame period (s) */
  const double* position;         /**< dim entries (m) */
  const double* velocity;         /**< dim entries (m/s) */
  const double* goal_position;    /**< dim entries (m) */
  const double* goal_velocity;    /**< dim entries (m/s) */
  const double* standard_normals; /**< dim draws of N(0, 1) from the episode */
  /* Since 1.2: read them only when struct_size covers them. */
  double length_scale;       /**< the scenario's length_scale (see the control
                                input's) */
  uint32_t frame;            /**< the frame's index, from 0 */
  uint32_t robot_state_dim;  /**< n_x of the robot */
  const double* robot_state; /**< the robot's true state, n_x */
  uint32_t robot_body_count; /**< the robot's collision bodies */
  const bis_body* robot_bodies;        /**< robot_body_count shapes */
  const bis_segment* robot_body_poses; /**< their poses at robot_state */
  /** The robot's true pair with this agent: c_r on the robot, c_o this
   * agent's centre, their velocities and distance (jacobian and
   * obstacle_state NULL). */
  const bis_obstacle_pair* robot_pair;
  /** The world's other entities, BIS_MAX_PAIRS - 1 at most. */
  uint32_t neighbour_count;
  const bis_neighbour* neighbours; /**< neighbour_count entries */
} bis_agent_input;

/** The table of an agent policy (kind BIS_KIND_AGENT). */
typedef struct bis_agent_plugin {
  bis_plugin_info info; /**< common head */
  /** Writes the agent's acceleration (dim entries, m/s^2); the host uses it
   * as the reference control of the agent's own safety controller. */
  bis_status (*act)(void* self, const bis_agent_input* input,
                    double* acceleration, bis_message* message);
  /** Since 1.2, optional: the context passed to create_in_context. */
  const void* context;
  /** Since 1.2, optional: see bis_create_in_context_fn. */
  bis_create_in_context_fn create_in_context;
} bis_agent_plugin;

/* ---------------------------------------------------------------- library */

/** A data file a library read to make its plugins (since 1.2): a robot
 * description, a mesh, a Python module, weights. The host folds each into
 * the identity of the plugins it shaped, so that a result names the exact
 * data it ran and an edited file is a different input. */
typedef struct bis_data_file {
  const char* path; /**< absolute path of the file */
  /** "sha1:" and 40 lowercase hex digits of the bytes the library read, or
   * NULL: the host hashes the file as it is now. */
  const char* content_hash;
  /** Name of the plugin the file shaped, or NULL: every plugin of the
   * library. */
  const char* plugin;
} bis_data_file;

/** What the entry function returns: the plugins of one library. */
typedef struct bis_library {
  uint32_t abi_major; /**< BIS_ABI_MAJOR the library was built with */
  uint32_t abi_minor; /**< BIS_ABI_MINOR the library was built with */
  /** sizeof(bis_library) as the library knows it: the host reads a field
   * only when struct_size covers it, and accepts any size from 1.0's. */
  uint32_t struct_size;
  uint32_t plugin_count; /**< entries in plugins */
  /** The head of each plugin's table (cast to its kind's table). */
  const bis_plugin_info* const* plugins;
  /** Since 1.2: entries in data_files. */
  uint32_t data_file_count;
  /** Since 1.2: the files the library read (NULL when none). */
  const bis_data_file* data_files;
} bis_library;

/** Type of the entry function, BIS_ENTRY_SYMBOL. The table it returns must
 * stay valid while the library is loaded. */
typedef const bis_library* (*bis_library_entry)(void);

/** One key of the host's configuration for libraries. */
typedef struct bis_config_entry {
  const char* key;   /**< one of the BIS_CONFIG_* keys, or another */
  const char* value; /**< NUL-terminated; its format is the key's */
} bis_config_entry;

/** Key: robot descriptions, comma-separated absolute paths of URDF files and
 * of folders of them (`--urdf`). */
#define BIS_CONFIG_URDF "urdf"
/** Key: Python controller classes, comma-separated module:Class or
 * file.py:Class (`--python`). */
#define BIS_CONFIG_PYTHON "python"
/** Key: folders searched for package://NAME/... paths, colon-separated, each
 * holding NAME/ (`--package_path`, by default ROS_PACKAGE_PATH). */
#define BIS_CONFIG_PACKAGE_PATH "package_path"

/** The host's configuration for libraries (since 1.2): the same for every
 * library of a process; a library reads the keys it knows. Valid only
 * during the call. */
typedef struct bis_library_config {
  uint32_t struct_size;            /**< sizeof the host's struct */
  uint32_t abi_major;              /**< the host's BIS_ABI_MAJOR */
  uint32_t abi_minor;              /**< the host's BIS_ABI_MINOR */
  uint32_t entry_count;            /**< entries in entries */
  const bis_config_entry* entries; /**< keys are unique */
} bis_library_config;

/** Type of the optional BIS_CONFIGURED_ENTRY_SYMBOL. The host may call it
 * more than once in a process, with the same or another configuration;
 * every table it returned must stay valid while the library is loaded.
 * NULL: the configuration names something unusable (the library's
 * BIS_ENTRY_ERROR_SYMBOL says what). */
typedef const bis_library* (*bis_library_configured_entry)(
    const bis_library_config* config);

/** Type of the optional BIS_ENTRY_ERROR_SYMBOL: why the entry function
 * returned NULL, one line (valid while the library is loaded). */
typedef const char* (*bis_library_error)(void);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* BIS_PLUGIN_ABI_H_ */
