/* A Cartesian impedance controller as a faultbench plugin in plain C99,
 * built only on the plugin SDK (faultbench/sdk/controller_abi.h).
 *
 * Control law (the paper's eq. 2-3 with isotropic stiffness and no coupling
 * reduce to it): the wrench the robot applies at the TCP, base frame,
 *   f = -k_t (x - x_d)
 *   m = R (-k_r vee(as(R_d^T R)))        as(A) = (A - A^T)/2
 * and the joint torques tau = J^T [f; m] - b dq, limited to a change of
 * 999 N·m/s (the Panda stops on 1000 N·m/s; the bench never clamps).
 * Gains as faultbench's built-in cartesian_impedance: k_t = 900 N/m,
 * k_r = 40 N·m/rad, b = 5 N·m·s/rad. Telemetry: the spring's potential
 * u = k_t |x - x_d|^2 / 2 + k_r (3 - tr(R_d^T R)) / 2, J.
 *
 * Parameters: none; "null" or "{}" (the bench's defaults) are accepted,
 * anything else is an error naming the source. Promises: the stiffness of
 * the virtual spring (so the bench computes its potential itself). */
#include <stdlib.h>
#include <string.h>

#include "faultbench/sdk/controller_abi.h"

#define EXPORT __attribute__((visibility("default")))

static const double kStiffnessTranslational = 900.0; /* N/m */
static const double kStiffnessRotational = 40.0;     /* N·m/rad */
static const double kJointDamping = 5.0;             /* N·m·s/rad */
static const double kTorqueRate = 999.0;             /* N·m/s */

struct fb_controller {
  double previous_tau[FB_NUM_JOINTS];
};

static void write_message(const char* text, char* error, size_t error_size) {
  size_t n;
  if (error == NULL || error_size == 0) return;
  n = strlen(text);
  if (n > error_size - 1) n = error_size - 1;
  memcpy(error, text, n);
  error[n] = '\0';
}

/* Whether `text` is "null" or "{}" with optional white space. */
static int is_empty_params(const char* text) {
  char compact[8];
  size_t n = 0;
  for (; text != NULL && *text != '\0'; ++text) {
    if (*text == ' ' || *text == '\t' || *text == '\n' || *text == '\r') continue;
    if (n + 1 >= sizeof compact) return 0;
    compact[n++] = *text;
  }
  compact[n] = '\0';
  return text == NULL || strcmp(compact, "null") == 0 || strcmp(compact, "{}") == 0;
}

EXPORT uint32_t fb_controller_abi_version(void) { return FB_CONTROLLER_ABI_VERSION; }

EXPORT fb_controller* fb_controller_create(const char* params_json, const char* source_label,
                                           char* error, size_t error_size) {
  fb_controller* c;
  if (!is_empty_params(params_json)) {
    char message[512];
    size_t n = strlen(source_label != NULL ? source_label : "plugin");
    if (n > 200) n = 200;
    memcpy(message, source_label != NULL ? source_label : "plugin", n);
    strcpy(message + n, ": c_impedance takes no parameters (allowed: null or {})");
    write_message(message, error, error_size);
    return NULL;
  }
  c = (fb_controller*)calloc(1, sizeof *c);
  if (c == NULL) write_message("out of memory", error, error_size);
  return c;
}

EXPORT void fb_controller_destroy(fb_controller* c) { free(c); }

EXPORT size_t fb_controller_telemetry_count(const fb_controller* c) {
  (void)c;
  return 1;
}

EXPORT const char* fb_controller_telemetry_name(const fb_controller* c, size_t index) {
  (void)c;
  return index == 0 ? "u_spring_j" : NULL;
}

EXPORT int fb_controller_reset(fb_controller* c, const fb_robot_state* s,
                               const fb_robot_model* m, char* error, size_t error_size) {
  int i;
  (void)s, (void)m, (void)error, (void)error_size;
  for (i = 0; i < FB_NUM_JOINTS; ++i) c->previous_tau[i] = 0.0;
  return 0;
}

/* Element (r, c) of a column-major 4x4 pose. */
#define POSE(T, r, c) ((T)[(r) + 4 * (c)])

EXPORT int fb_controller_update(fb_controller* c, const fb_robot_state* s,
                                const fb_robot_model* m, const fb_reference* ref, double dt_s,
                                double* tau_nm, double* telemetry, size_t telemetry_count,
                                char* error, size_t error_size) {
  double dx[3], re[3][3], m_ee[3], wrench[6], u;
  int i, j, k;
  if (telemetry_count != 1) {
    write_message("telemetry_count must be 1", error, error_size);
    return 1;
  }
  for (i = 0; i < 3; ++i) dx[i] = POSE(s->O_T_EE, i, 3) - POSE(ref->O_T_d, i, 3);
  /* R_e = R_d^T R */
  for (i = 0; i < 3; ++i) {
    for (j = 0; j < 3; ++j) {
      re[i][j] = 0.0;
      for (k = 0; k < 3; ++k) re[i][j] += POSE(ref->O_T_d, k, i) * POSE(s->O_T_EE, k, j);
    }
  }
  m_ee[0] = -kStiffnessRotational * 0.5 * (re[2][1] - re[1][2]);
  m_ee[1] = -kStiffnessRotational * 0.5 * (re[0][2] - re[2][0]);
  m_ee[2] = -kStiffnessRotational * 0.5 * (re[1][0] - re[0][1]);
  for (i = 0; i < 3; ++i) {
    wrench[i] = -kStiffnessTranslational * dx[i];
    wrench[3 + i] = 0.0;
    for (k = 0; k < 3; ++k) wrench[3 + i] += POSE(s->O_T_EE, i, k) * m_ee[k];
  }
  for (j = 0; j < FB_NUM_JOINTS; ++j) {
    const double delta = kTorqueRate * dt_s;
    double tau = -kJointDamping * s->dq[j], step;
    for (i = 0; i < 6; ++i) tau += m->O_J_EE[i + 6 * j] * wrench[i];
    step = tau - c->previous_tau[j];
    if (step > delta) step = delta;
    if (step < -delta) step = -delta;
    tau_nm[j] = c->previous_tau[j] + step;
    c->previous_tau[j] = tau_nm[j];
  }
  u = 0.5 * kStiffnessTranslational * (dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]) +
      0.5 * kStiffnessRotational * (3.0 - re[0][0] - re[1][1] - re[2][2]);
  telemetry[0] = u;
  return 0;
}

EXPORT int fb_controller_promises(const fb_controller* c, fb_promises* p, char* error,
                                  size_t error_size) {
  (void)c, (void)error, (void)error_size;
  p->version = FB_CONTROLLER_PROMISES_VERSION;
  p->declared = FB_PROMISE_STIFFNESS;
  p->stiffness_translational_n_per_m = kStiffnessTranslational;
  p->stiffness_rotational_nm_per_rad = kStiffnessRotational;
  return 0;
}
