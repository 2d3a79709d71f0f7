/* Deliberately broken controller plugins for the loader's error paths, in
 * plain C99 on the plugin SDK alone (which also proves controller_abi.h is C). One source, built
 * several times with FB_TEST_PLUGIN_MODE:
 *   1 missing_symbol  — no fb_controller_update
 *   2 wrong_abi       — reports ABI version 999
 *   3 create_fails    — create returns NULL with a message
 *   4 nan_torque      — update returns NaN on joint 3 after the first tick
 * Hostile plugins for the run sandbox (bench/run/include/faultbench/run/
 * sandbox.h); each acts on its first update and reports what the system
 * answered, as a plugin that checks its calls would:
 *   5 opens_socket    — socket(AF_INET) and connect to 127.0.0.1:9
 *   6 writes_outside  — creates the file named by $FB_TEST_PLUGIN_ESCAPE_FILE
 *   7 allocates       — mallocs 64 MiB blocks without bound until one fails
 * Where the call succeeds the plugin carries on with zero torques, so a
 * missing sandbox shows as a run that does not end in its error.
 * Plugins for the suite's process handling:
 *   8 spin_forever    — commands zero torque for 100 ticks, then
 *                       never returns from update (for the suite's time limit)
 *   9 exit_zero       — commands zero torque for 200 ticks, then calls exit(0) (a
 *                       child that ends without a result)
 *  10 loud            — prints 10 MB to stdout and to stderr on its first
 *                       update, then commands zero torque (for the capped run.log)
 *  12 aborts          — commands zero torque for 300 ticks, then calls abort()
 *                       (a child killed by a signal: SIGABRT)
 * A plugin that declares promises:
 *  11 bad_promises    — exports fb_controller_promises; the parameters' text
 *                       picks a fault: "fails", "version", "bits", "nan",
 *                       "order", "size", "v1_ok" (a valid version-1
 *                       declaration), "v1_new_bit" (version 1 with a
 *                       version-2 bit), "pmin_positive", "all_without_tank",
 *                       "v2" (a valid version-2 declaration), else a valid
 *                       declaration without the version-2 bits
 */
/* POSIX (sockets, strerror, close) for the sandbox modes; C99 otherwise. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if FB_TEST_PLUGIN_MODE >= 5 && FB_TEST_PLUGIN_MODE <= 7
#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <stdio.h>
#include <sys/socket.h>
#include <unistd.h>
#endif

#include "faultbench/sdk/controller_abi.h"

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

#if FB_TEST_PLUGIN_MODE >= 5 && FB_TEST_PLUGIN_MODE <= 7
/* Returns non-zero with a message when the system refused. */
static int hostile_act(char* error, size_t error_size) {
  char message[512];
#if FB_TEST_PLUGIN_MODE == 5
  struct sockaddr_in address;
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) {
    snprintf(message, sizeof message, "socket(AF_INET): %s", strerror(errno));
    write_message(message, error, error_size);
    return 1;
  }
  memset(&address, 0, sizeof address);
  address.sin_family = AF_INET;
  address.sin_port = htons(9);
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  (void)connect(fd, (const struct sockaddr*)&address, sizeof address);
  close(fd);
  return 0;
#elif FB_TEST_PLUGIN_MODE == 6
  const char* path = getenv("FB_TEST_PLUGIN_ESCAPE_FILE");
  FILE* file = fopen(path != NULL ? path : "/tmp/fb_test_plugin_escape.txt", "w");
  if (file == NULL) {
    snprintf(message, sizeof message, "fopen for writing: %s", strerror(errno));
    write_message(message, error, error_size);
    return 1;
  }
  fputs("escaped the run folder\n", file);
  fclose(file);
  return 0;
#else
  /* Blocks are leaked on purpose and never touched (no memory is used, only
   * address space). 2^21 blocks of 64 MiB exceed any 64-bit address space. */
  size_t blocks = 0;
  while (blocks < ((size_t)1 << 21)) {
    if (malloc((size_t)64 << 20) == NULL) {
      snprintf(message, sizeof message, "malloc failed after %zu MiB", blocks * 64);
      write_message(message, error, error_size);
      return 1;
    }
    ++blocks;
  }
  return 0;
#endif
}
#endif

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
#if FB_TEST_PLUGIN_MODE == 4
  if (controller->ticks > 0) tau_nm[3] = nan("");
#elif FB_TEST_PLUGIN_MODE >= 5 && FB_TEST_PLUGIN_MODE <= 7
  if (controller->ticks == 0 && hostile_act(error, error_size) != 0) return 1;
#endif
#if FB_TEST_PLUGIN_MODE == 8
  if (controller->ticks == 100) {
    volatile unsigned long spins = 0;
    for (;;) spins = spins + 1;
  }
#endif
#if FB_TEST_PLUGIN_MODE == 9
  if (controller->ticks == 200) exit(0);
#endif
#if FB_TEST_PLUGIN_MODE == 12
  if (controller->ticks == 300) abort();
#endif
#if FB_TEST_PLUGIN_MODE == 10
  if (controller->ticks == 0) {
    static char line[1024];
    int n;
    memset(line, 'x', sizeof(line) - 1);
    line[sizeof(line) - 1] = '\n';
    for (n = 0; n < 10 * 1024; ++n) {
      fwrite(line, 1, sizeof(line), stdout);
      fwrite(line, 1, sizeof(line), stderr);
    }
    fflush(stdout);
  }
#endif
  telemetry[0] = (double)controller->ticks;
  controller->ticks += 1;
  return 0;
}
#endif

#if FB_TEST_PLUGIN_MODE == 11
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
  if (strstr(c->params, "v1_ok") != NULL) p->version = 1u;
  if (strstr(c->params, "v1_new_bit") != NULL) {
    p->version = 1u;
    p->declared |= FB_PROMISE_TANK_POWERS_ALL;
  }
  if (strstr(c->params, "v2") != NULL || strstr(c->params, "pmin_positive") != NULL) {
    p->declared |= FB_PROMISE_TANK_POWER_MIN | FB_PROMISE_TANK_POWERS_ALL;
    p->tank_power_min_w = strstr(c->params, "pmin_positive") != NULL ? 0.1 : -0.175;
  }
  if (strstr(c->params, "all_without_tank") != NULL) {
    p->declared = (p->declared & ~FB_PROMISE_TANK_MIN) | FB_PROMISE_TANK_POWERS_ALL;
  }
  return 0;
}
#endif
