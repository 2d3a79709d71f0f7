/* Deliberately broken controller plugins for the loader's error paths, in
 * plain C99 (which also proves controller_abi.h is C). One source, built
 * several times with FB_TEST_PLUGIN_MODE:
 *   1 missing_symbol  — no fb_controller_update
 *   2 wrong_abi       — reports ABI version 999
 *   3 create_fails    — create returns NULL with a message
 *   4 nan_torque      — update returns NaN on joint 3 after the first tick
 *   5 bad_promises    — exports fb_controller_promises; the parameters' text
 *                       picks a fault: "fails", "version", "bits", "nan",
 *                       "order", "size", else a valid declaration
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "faultbench/controllers/controller_abi.h"

#ifndef FB_TEST_PLUGIN_MODE
#error "define FB_TEST_PLUGIN_MODE"
#endif

#define EXPORT __attribute__((visibility("default")))

struct fb_controller {
  int ticks;
  char params[64];
};

static void write_message(const char* message, char* error, size_t error_size) {
  if (error == NULL || error_size == 0) return;
  strncpy(error, message, error_size - 1);
  error[error_size - 1] = '\0';
}

EXPORT uint32_t fb_controller_abi_version(void) {
#if FB_TEST_PLUGIN_MODE == 2
  return 999u;
#else
  return FB_CONTROLLER_ABI_VERSION;
#endif
}

EXPORT fb_controller* fb_controller_create(const char* params_json, const char* source_label,
                                           char* error, size_t error_size) {
  (void)params_json;
  (void)source_label;
#if FB_TEST_PLUGIN_MODE == 3
  write_message("gain out of range: force_gain = 1e9", error, error_size);
  return NULL;
#else
  fb_controller* c = (fb_controller*)calloc(1, sizeof(fb_controller));
  if (c == NULL) write_message("out of memory", error, error_size);
  if (c != NULL && params_json != NULL) strncpy(c->params, params_json, sizeof c->params - 1);
  return c;
#endif
}

EXPORT void fb_controller_destroy(fb_controller* controller) { free(controller); }

EXPORT size_t fb_controller_telemetry_count(const fb_controller* controller) {
  (void)controller;
  return 1;
}

EXPORT const char* fb_controller_telemetry_name(const fb_controller* controller, size_t index) {
  (void)controller;
  return index == 0 ? "ticks_1" : NULL;
}

EXPORT int fb_controller_reset(fb_controller* controller, const fb_robot_state* state,
                               const fb_robot_model* model, char* error, size_t error_size) {
  (void)state;
  (void)model;
  (void)error;
  (void)error_size;
  controller->ticks = 0;
  return 0;
}

#if FB_TEST_PLUGIN_MODE != 1
EXPORT int fb_controller_update(fb_controller* controller, const fb_robot_state* state,
                                const fb_robot_model* model, const fb_reference* reference,
                                double dt_s, double* tau_nm, double* telemetry,
                                size_t telemetry_count, char* error, size_t error_size) {
  int i;
  (void)state;
  (void)model;
  (void)reference;
  (void)dt_s;
  if (telemetry_count != 1) {
    write_message("bad telemetry_count", error, error_size);
    return 1;
  }
  for (i = 0; i < FB_NUM_JOINTS; ++i) tau_nm[i] = 0.0;
  if (controller->ticks > 0) tau_nm[3] = nan("");
  telemetry[0] = (double)controller->ticks;
  controller->ticks += 1;
  return 0;
}
#endif

#if FB_TEST_PLUGIN_MODE == 5
EXPORT int fb_controller_promises(const fb_controller* c, fb_promises* p,
                                  char* error, size_t error_size) {
  if (strstr(c->params, "fails") != NULL) {
    write_message("cannot tell", error, error_size);
    return 1;
  }
  p->version = strstr(c->params, "version") != NULL ? 7u : FB_CONTROLLER_PROMISES_VERSION;
  p->declared = FB_PROMISE_MAX_E_TOTAL | FB_PROMISE_TANK_MIN | FB_PROMISE_TANK_MAX |
                FB_PROMISE_PASSIVITY;
  if (strstr(c->params, "bits") != NULL) p->declared |= 1u << 9;
  if (strstr(c->params, "size") != NULL) p->struct_size = 8u;
  p->max_e_total_j = strstr(c->params, "nan") != NULL ? nan("") : 0.7;
  p->tank_min_j = 0.5;
  p->tank_max_j = 5.0;
  p->tank_initial_j = strstr(c->params, "order") != NULL ? 6.0 : 3.0;
  return 0;
}
#endif
