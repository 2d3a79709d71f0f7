#include "faultbench/run/sandbox.h"

#include <fcntl.h>
#include <linux/landlock.h>
#include <sched.h>
#include <seccomp.h>
#include <sys/ioctl.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

#include "faultbench/common/error.h"

namespace faultbench {
namespace {

std::vector<std::string>& Notes() {
  static std::vector<std::string> notes;
  return notes;
}

std::string Errno(int e) { return std::strerror(e); }

// ----------------------------------------------------------- rlimits

bool AddressSanitizerBuild() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return true;
#else
  return false;
#endif
#else
  return false;
#endif
}

// Lowers soft and hard limit to `value` (never raises a lower inherited one);
// `grace` is added to the hard limit (CPU: SIGXCPU first, SIGKILL later).
void Limit(int resource, const char* name, std::uint64_t value, std::uint64_t grace = 0) {
  if (value == 0) return;
  rlimit current{};
  FB_CHECK(getrlimit(resource, &current) == 0, "getrlimit " << name << ": " << Errno(errno));
  rlimit wanted{};
  wanted.rlim_cur = static_cast<rlim_t>(value);
  wanted.rlim_max = static_cast<rlim_t>(value + grace);
  if (current.rlim_max != RLIM_INFINITY && current.rlim_max < wanted.rlim_max) {
    wanted.rlim_max = current.rlim_max;
  }
  if (wanted.rlim_cur > wanted.rlim_max) wanted.rlim_cur = wanted.rlim_max;
  FB_CHECK(setrlimit(resource, &wanted) == 0,
           "setrlimit " << name << " = " << value << ": " << Errno(errno));
}

void ApplyLimits(const SandboxLimits& limits) {
  Limit(RLIMIT_CPU, "RLIMIT_CPU", limits.cpu_s, 5);
  if (AddressSanitizerBuild()) {
    Notes().push_back("sandbox: address-space limit not set (AddressSanitizer build)");
  } else {
    Limit(RLIMIT_AS, "RLIMIT_AS", limits.address_space_bytes);
  }
  Limit(RLIMIT_FSIZE, "RLIMIT_FSIZE", limits.file_size_bytes);
  Limit(RLIMIT_NOFILE, "RLIMIT_NOFILE", limits.open_files);
  // No core files (they would be written into the run folder).
  rlimit no_core{0, 0};
  FB_CHECK(setrlimit(RLIMIT_CORE, &no_core) == 0, "setrlimit RLIMIT_CORE: " << Errno(errno));
}

// ----------------------------------------------------------- Landlock

// Access rights and attributes of Landlock ABI 3-6, which the C library's
// kernel headers may predate (values from the kernel's UAPI).
constexpr std::uint64_t kAccessFsTruncate = 1ULL << 14;   // ABI 3
constexpr std::uint64_t kAccessNetBindTcp = 1ULL << 0;    // ABI 4
constexpr std::uint64_t kAccessNetConnectTcp = 1ULL << 1; // ABI 4
constexpr std::uint64_t kScopeAbstractUnixSocket = 1ULL << 0;  // ABI 6
constexpr std::uint64_t kScopeSignal = 1ULL << 1;              // ABI 6

// struct landlock_ruleset_attr of ABI 6; the kernel takes a prefix of it.
struct RulesetAttr {
  std::uint64_t handled_access_fs;
  std::uint64_t handled_access_net;
  std::uint64_t scoped;
};

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

void ApplyLandlock(const std::vector<std::filesystem::path>& writable) {
  std::string why;
  const int abi = LandlockAbiVersion(&why);
  if (abi <= 0) {
    Notes().push_back("landlock: not available (" + why +
                      "); the run may write anywhere its user may");
    return;
  }
  std::uint64_t fs = LANDLOCK_ACCESS_FS_WRITE_FILE | LANDLOCK_ACCESS_FS_REMOVE_DIR |
                     LANDLOCK_ACCESS_FS_REMOVE_FILE | LANDLOCK_ACCESS_FS_MAKE_CHAR |
                     LANDLOCK_ACCESS_FS_MAKE_DIR | LANDLOCK_ACCESS_FS_MAKE_REG |
                     LANDLOCK_ACCESS_FS_MAKE_SOCK | LANDLOCK_ACCESS_FS_MAKE_FIFO |
                     LANDLOCK_ACCESS_FS_MAKE_BLOCK | LANDLOCK_ACCESS_FS_MAKE_SYM;
  if (abi >= 2) fs |= LANDLOCK_ACCESS_FS_REFER;
  if (abi >= 3) fs |= kAccessFsTruncate;
  RulesetAttr attr{fs, 0, 0};
  size_t attr_size = sizeof(std::uint64_t);
  if (abi >= 4) {
    attr.handled_access_net = kAccessNetBindTcp | kAccessNetConnectTcp;
    attr_size = 2 * sizeof(std::uint64_t);
  }
  if (abi >= 6) {
    attr.scoped = kScopeAbstractUnixSocket | kScopeSignal;
    attr_size = sizeof(RulesetAttr);
  }
  const Fd ruleset(static_cast<int>(syscall(SYS_landlock_create_ruleset, &attr, attr_size, 0)));
  FB_CHECK(ruleset.get() >= 0, "landlock_create_ruleset (ABI " << abi << "): " << Errno(errno));
  for (const std::filesystem::path& folder : writable) {
    const Fd dir(open(folder.c_str(), O_PATH | O_CLOEXEC | O_DIRECTORY));
    FB_CHECK(dir.get() >= 0, "sandbox: cannot open " << folder.string() << ": " << Errno(errno));
    landlock_path_beneath_attr rule{};
    rule.allowed_access = fs;
    rule.parent_fd = dir.get();
    FB_CHECK(syscall(SYS_landlock_add_rule, ruleset.get(), LANDLOCK_RULE_PATH_BENEATH, &rule, 0) ==
                 0,
             "landlock_add_rule " << folder.string() << ": " << Errno(errno));
  }
  FB_CHECK(syscall(SYS_landlock_restrict_self, ruleset.get(), 0) == 0,
           "landlock_restrict_self: " << Errno(errno));
}

// ----------------------------------------------------------- seccomp

class Filter {
 public:
  Filter() : ctx_(seccomp_init(SCMP_ACT_ALLOW)) {
    FB_CHECK(ctx_ != nullptr, "seccomp_init failed");
  }
  ~Filter() { seccomp_release(ctx_); }
  Filter(const Filter&) = delete;
  Filter& operator=(const Filter&) = delete;

  // Makes `name` fail with `error`, under the argument conditions given.
  template <typename... Cmp>
  void Deny(const char* name, int error, Cmp... conditions) {
    const int nr = seccomp_syscall_resolve_name(name);
    if (nr == __NR_SCMP_ERROR) return;  // not a system call on this architecture
    const unsigned count = sizeof...(conditions);
    const int rc = seccomp_rule_add(ctx_, SCMP_ACT_ERRNO(static_cast<std::uint16_t>(error)), nr,
                                    count, conditions...);
    FB_CHECK(rc == 0, "seccomp_rule_add " << name << ": " << Errno(-rc));
  }
  void Load() {
    const int rc = seccomp_load(ctx_);
    FB_CHECK(rc == 0, "seccomp_load: " << Errno(-rc));
  }

 private:
  scmp_filter_ctx ctx_;
};

void ApplySeccomp() {
  Filter f;
  // No network and no local sockets.
  for (const char* name : {"socket", "socketpair", "connect", "bind", "listen", "accept",
                           "accept4"}) {
    f.Deny(name, EACCES);
  }
  // No other programs and no processes of its own (threads stay allowed).
  for (const char* name : {"execve", "execveat", "fork", "vfork"}) f.Deny(name, EACCES);
  f.Deny("clone", EACCES, SCMP_A0(SCMP_CMP_MASKED_EQ, CLONE_THREAD, 0));
  f.Deny("clone3", ENOSYS);
  // Signals only to itself.
  const scmp_datum_t self = static_cast<scmp_datum_t>(getpid());
  f.Deny("kill", EPERM, SCMP_A0(SCMP_CMP_NE, self));
  f.Deny("tgkill", EPERM, SCMP_A0(SCMP_CMP_NE, self));
  f.Deny("tkill", EPERM);
  // Limits stay as set; no reaching into other processes or the terminal.
  f.Deny("setrlimit", EPERM);
  f.Deny("prlimit64", EPERM, SCMP_A2(SCMP_CMP_NE, 0));
  f.Deny("ioctl", EPERM, SCMP_A1(SCMP_CMP_EQ, static_cast<scmp_datum_t>(TIOCSTI)));
  for (const char* name :
       {"ptrace", "process_vm_readv", "process_vm_writev", "mount", "umount2", "unshare", "setns",
        "chroot", "pivot_root", "reboot", "kexec_load", "kexec_file_load", "init_module",
        "finit_module", "delete_module", "swapon", "swapoff", "bpf", "keyctl", "add_key",
        "request_key", "sethostname", "setdomainname"}) {
    f.Deny(name, EPERM);
  }
  f.Load();
}

}  // namespace

int LandlockAbiVersion(std::string* why) {
  const long v = syscall(SYS_landlock_create_ruleset, nullptr, 0, LANDLOCK_CREATE_RULESET_VERSION);
  if (v > 0) return static_cast<int>(v);
  const int e = errno;
  if (why != nullptr) {
    *why = e == ENOSYS     ? "this kernel has no Landlock"
           : e == EOPNOTSUPP ? "Landlock is disabled at boot"
                             : "landlock_create_ruleset: " + Errno(e);
  }
  return 0;
}

void EnterRunSandbox(const std::filesystem::path& run_folder,
                     const std::filesystem::path& golden_case_folder, bool bless,
                     const SandboxLimits& limits) {
  Notes().clear();
  std::vector<std::filesystem::path> writable = {run_folder};
  std::error_code ec;
  if (bless) std::filesystem::create_directories(golden_case_folder, ec);
  FB_CHECK(!ec, "sandbox: cannot create " << golden_case_folder.string() << ": " << ec.message());
  // The golden folder is written only by bless; a run (and its plugin) only
  // reads it, so a plugin cannot edit its own goldens.
  if (bless && std::filesystem::is_directory(golden_case_folder, ec)) {
    writable.push_back(golden_case_folder);
  }
  ApplyLimits(limits);
  FB_CHECK(prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) == 0, "PR_SET_NO_NEW_PRIVS: " << Errno(errno));
  ApplyLandlock(writable);
  ApplySeccomp();
}

const std::vector<std::string>& RunSandboxNotes() { return Notes(); }

}  // namespace faultbench
