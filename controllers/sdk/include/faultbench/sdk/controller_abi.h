/* Versioned C ABI for faultbench controller plugins (C99, extern "C"-safe).
 * Part of the plugin SDK (CMake target faultbench::plugin_sdk, pkg-config
 * faultbench-plugin-sdk): a plugin needs this header and nothing else.
 *
 * A plugin is a shared library (.so) that exports the functions below with C
 * linkage. The bench loads it with dlopen, checks fb_controller_abi_version()
 * against FB_CONTROLLER_ABI_VERSION, and drives it like a built-in controller.
 * Only plain C types cross this boundary: fixed-size structs of doubles and
 * 32-bit integers, each carrying the ABI version it was written for.
 *
 * Matrices are column-major (Eigen's default): element (row r, col c) of an
 * R×C matrix is at index r + R*c. Poses are 4×4 homogeneous transforms.
 * Units and frames are given per field below (SI units; base frame = the
 * robot's base; TCP = the drill bit's tip). They are those of faultbench's
 * RobotState, RobotModel and Reference, which a C++ controller built into
 * the bench sees.
 *
 * Error reporting: functions that can fail return NULL or a nonzero int and
 * write a NUL-terminated message of at most error_size bytes (including the
 * NUL) into error (if error != NULL && error_size > 0). No function may let a
 * C++ exception escape.
 */
#ifndef FAULTBENCH_CONTROLLER_ABI_H_
#define FAULTBENCH_CONTROLLER_ABI_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped on every incompatible change of the structs or functions below. */
#define FB_CONTROLLER_ABI_VERSION 1u

#define FB_NUM_JOINTS 7

/* Sensed state at one tick (faultbench::RobotState). */
typedef struct fb_robot_state {
  uint32_t abi_version;      /* FB_CONTROLLER_ABI_VERSION */
  uint32_t reserved;         /* 0 */
  double time_s;             /* s */
  double q[7];               /* rad */
  double dq[7];              /* rad/s */
  double tau_j[7];           /* N·m, measured link-side torque */
  double O_T_EE[16];         /* TCP pose in base frame, column-major 4×4 */
  double O_F_ext[6];         /* wrench ON the robot at the TCP, base frame [N; N·m] */
} fb_robot_state;

/* Model at the current tick (faultbench::RobotModel). */
typedef struct fb_robot_model {
  uint32_t abi_version;
  uint32_t reserved;
  double O_T_EE[16];         /* column-major 4×4 */
  double O_J_EE[42];         /* geometric Jacobian, 6×7 column-major, rows [v; ω] */
  double mass[49];           /* 7×7 column-major, kg·m² */
  double coriolis[7];        /* N·m */
  double gravity[7];         /* N·m */
} fb_robot_model;

/* Task reference at the current tick (faultbench::Reference). */
typedef struct fb_reference {
  uint32_t abi_version;
  uint32_t reserved;
  double O_T_d[16];          /* desired TCP pose, column-major 4×4 */
  double O_F_d[6];           /* desired wrench the robot applies, base frame */
  int32_t force_control;     /* 0 or 1 */
  int32_t drill_on;          /* 0 or 1 */
  int32_t phase;             /* task phase: FB_PHASE_* below */
  int32_t reserved2;         /* 0 */
} fb_reference;

/* Task phases (fb_reference.phase; faultbench::TaskPhase). */
#define FB_PHASE_HOLD 0          /* hold the reference pose (start, end) */
#define FB_PHASE_ENGAGE 1        /* press the seated bit into the head up to f_engage */
#define FB_PHASE_UNSCREW 2       /* drill on, follow the rising screw */
#define FB_PHASE_RELEASE 3       /* screw out or contact lost: drill off, hold */
#define FB_PHASE_INTERACTION 4   /* a human may push the arm; hold the reference */

/* Opaque controller instance owned by the plugin. */
typedef struct fb_controller fb_controller;

/* Exported symbol names (the loader looks these up). */
#define FB_SYMBOL_ABI_VERSION "fb_controller_abi_version"
#define FB_SYMBOL_CREATE "fb_controller_create"
#define FB_SYMBOL_DESTROY "fb_controller_destroy"
#define FB_SYMBOL_TELEMETRY_COUNT "fb_controller_telemetry_count"
#define FB_SYMBOL_TELEMETRY_NAME "fb_controller_telemetry_name"
#define FB_SYMBOL_RESET "fb_controller_reset"
#define FB_SYMBOL_UPDATE "fb_controller_update"

/* Returns FB_CONTROLLER_ABI_VERSION as compiled into the plugin. */
typedef uint32_t (*fb_controller_abi_version_fn)(void);

/* Creates an instance from a JSON object of parameters (UTF-8, NUL-terminated;
 * "null" or "{}" = defaults). source_label names where the parameters came
 * from (a case file path, "--param"); messages should start with it.
 * Returns NULL on failure with a message. */
typedef fb_controller* (*fb_controller_create_fn)(const char* params_json,
                                                  const char* source_label, char* error,
                                                  size_t error_size);

/* Destroys an instance (NULL is allowed). */
typedef void (*fb_controller_destroy_fn)(fb_controller* controller);

/* Number of telemetry scalars; fixed for the instance's life. */
typedef size_t (*fb_controller_telemetry_count_fn)(const fb_controller* controller);

/* Name of telemetry scalar `index` (< count), with units (e.g. "e_tank_j").
 * The string is owned by the instance and valid until it is destroyed. */
typedef const char* (*fb_controller_telemetry_name_fn)(const fb_controller* controller,
                                                       size_t index);

/* Resets all internal state. Returns 0 on success. */
typedef int (*fb_controller_reset_fn)(fb_controller* controller, const fb_robot_state* state,
                                      const fb_robot_model* model, char* error,
                                      size_t error_size);

/* One control step of dt_s seconds: writes 7 joint torques (N·m, on top of
 * gravity compensation) to tau_nm and telemetry_count values to telemetry
 * (telemetry_count must equal fb_controller_telemetry_count). Returns 0 on
 * success. */
typedef int (*fb_controller_update_fn)(fb_controller* controller, const fb_robot_state* state,
                                       const fb_robot_model* model,
                                       const fb_reference* reference, double dt_s,
                                       double* tau_nm, double* telemetry,
                                       size_t telemetry_count, char* error,
                                       size_t error_size);

/* ---- Optional: what the controller promises (promises version 2) --------
 *
 * A plugin MAY export fb_controller_promises to declare, as data, what an
 * instance promises about its energy; the bench checks the promises on the
 * physics, exactly as it checks a built-in controller's (whose registry
 * entry fills the same struct). The symbol is optional and does not change
 * FB_CONTROLLER_ABI_VERSION: a plugin without it loads as before and is
 * reported as "no promises declared" in the run's notes and the CLI table.
 *
 * Versioning: the bench zeroes the struct, sets struct_size to the size it
 * was compiled with and calls the function; the plugin writes at most
 * struct_size bytes, sets version to the FB_CONTROLLER_PROMISES_VERSION it
 * was compiled with, and sets a bit in `declared` for every field it fills.
 * Fields without their bit are not promised. Later versions only append
 * fields (using the reserved space first) and bits; the bench rejects a
 * version it does not know, a struct_size it did not write, bits its
 * version does not have, and non-finite or inconsistent values.
 *   version 1: bits 0-5 (FB_PROMISE_KNOWN_BITS_V1), fields up to
 *              stiffness_rotational_nm_per_rad;
 *   version 2: adds bits 6-7 and tank_power_min_w (the first reserved slot;
 *              the struct's size is unchanged). A version-1 plugin loads
 *              unchanged. */
#define FB_CONTROLLER_PROMISES_VERSION 2u
#define FB_SYMBOL_PROMISES "fb_controller_promises"

#define FB_PROMISE_MAX_E_TOTAL (1u << 0)   /* max_e_total_j: E_total never above, J */
#define FB_PROMISE_MAX_POWER (1u << 1)     /* max_power_w: motion power bound, W:
                                            * tau^T dq at every control tick */
#define FB_PROMISE_TANK_MIN (1u << 2)      /* tank_min_j: tank never below, J */
#define FB_PROMISE_TANK_MAX (1u << 3)      /* tank_max_j: tank never above, J */
#define FB_PROMISE_PASSIVITY (1u << 4)     /* tank_initial_j: the work the controller
                                            * injects never exceeds E_tank(0) plus
                                            * what the tank harvested, J */
#define FB_PROMISE_STIFFNESS (1u << 5)     /* stiffness_*: the virtual spring, so the
                                            * bench can compute its potential */
#define FB_PROMISE_TANK_POWER_MIN (1u << 6) /* v2. tank_power_min_w <= 0: the tank's
                                             * outflow is never below it, W */
#define FB_PROMISE_TANK_POWERS_ALL (1u << 7) /* v2, no field: the tank powers ALL of
                                              * the torque except a dissipative part
                                              * (-D dq, D >= 0), so every joule the
                                              * torque injects came out of the tank.
                                              * Needs TANK_MIN and PASSIVITY. Not for
                                              * a controller whose tank powers only a
                                              * part (e.g. only a force loop) */
#define FB_PROMISE_KNOWN_BITS_V1 0x3fu
#define FB_PROMISE_KNOWN_BITS 0xffu        /* of FB_CONTROLLER_PROMISES_VERSION */

typedef struct fb_promises {
  uint32_t struct_size;      /* set by the bench: sizeof(fb_promises) */
  uint32_t version;          /* set by the plugin: FB_CONTROLLER_PROMISES_VERSION */
  uint32_t declared;         /* FB_PROMISE_* bits of the fields the plugin filled */
  uint32_t reserved;         /* 0 */
  double max_e_total_j;      /* J */
  double max_power_w;        /* W */
  double tank_min_j;         /* J */
  double tank_max_j;         /* J */
  double tank_initial_j;     /* J */
  double stiffness_translational_n_per_m;  /* N/m, isotropic */
  double stiffness_rotational_nm_per_rad;  /* N·m/rad, isotropic */
  double tank_power_min_w;   /* v2: W, <= 0 */
  double reserved2[7];       /* 0: room for later versions */
} fb_promises;

/* Fills *promises for this instance (its parameters). Returns 0 on success,
 * nonzero with a message on failure. */
typedef int (*fb_controller_promises_fn)(const fb_controller* controller,
                                         fb_promises* promises, char* error,
                                         size_t error_size);

#ifdef __cplusplus
}  /* extern "C" */
#endif

#endif  /* FAULTBENCH_CONTROLLER_ABI_H_ */
