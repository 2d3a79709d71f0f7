// without_landlock PROGRAM ARGS...: runs PROGRAM as on a kernel without
// Landlock. A seccomp filter (inherited across exec, as the kernel keeps
// filters) answers the three Landlock system calls with ENOSYS, which is
// what a kernel built without Landlock answers; every other call is allowed.
// For sandbox_test: the bench's "landlock: not available" path, with no test
// switch in the bench itself.
#include <seccomp.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <initializer_list>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: without_landlock PROGRAM ARGS...\n");
    return 2;
  }
  if (prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0) {
    std::fprintf(stderr, "without_landlock: PR_SET_NO_NEW_PRIVS: %s\n", std::strerror(errno));
    return 3;
  }
  scmp_filter_ctx ctx = seccomp_init(SCMP_ACT_ALLOW);
  if (ctx == nullptr) {
    std::fprintf(stderr, "without_landlock: seccomp_init failed\n");
    return 3;
  }
  for (const int call : {static_cast<int>(SYS_landlock_create_ruleset),
                         static_cast<int>(SYS_landlock_add_rule),
                         static_cast<int>(SYS_landlock_restrict_self)}) {
    if (seccomp_rule_add(ctx, SCMP_ACT_ERRNO(ENOSYS), call, 0) != 0) {
      std::fprintf(stderr, "without_landlock: seccomp_rule_add(%d) failed\n", call);
      return 3;
    }
  }
  if (seccomp_load(ctx) != 0) {
    std::fprintf(stderr, "without_landlock: seccomp_load failed\n");
    return 3;
  }
  seccomp_release(ctx);
  execv(argv[1], argv + 1);
  std::fprintf(stderr, "without_landlock: exec %s: %s\n", argv[1], std::strerror(errno));
  return 3;
}
