// The sandbox of one run's child process: a controller plugin is untrusted
// code (often from a pull request), so before the controller is created the
// child gives up everything a controller does not need. What is and is not
// isolated is documented in bench/README.md ("Sandbox of a run").
//
// In the child, in this order (each is inherited by anything it starts and
// cannot be undone by the plugin):
//  1. resource limits (setrlimit), SandboxLimits below;
//  2. no new privileges (prctl PR_SET_NO_NEW_PRIVS);
//  3. Landlock, if the kernel has it: writing, creating, removing, renaming
//     or truncating files is allowed only beneath the run's own folder (and,
//     when it exists or when blessing, the case's golden folder, where the
//     bench writes the golden and `.unapproved.golden`); reading is not
//     restricted; TCP bind/connect denied (ABI ≥ 4); signals to processes
//     outside the run and abstract Unix sockets scoped (ABI ≥ 6);
//  4. a seccomp filter (libseccomp): socket, socketpair, connect, bind,
//     listen, accept, execve and execveat fail with EACCES; fork, vfork and
//     clone without CLONE_THREAD fail with EACCES (threads stay allowed;
//     clone3 reports ENOSYS so the C library falls back to clone); kill and
//     tgkill of any other process, ptrace, process_vm_readv/writev, setrlimit
//     and prlimit64 that sets a limit, TIOCSTI, and the administrative calls
//     (mount, umount2, unshare, setns, chroot, pivot_root, reboot, kexec_*,
//     *init_module, delete_module, swapon/off, bpf, keyctl and the key
//     calls, sethostname, setdomainname) fail with EPERM.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace faultbench {

/// Resource limits of a run's child. Defaults from measured 40 s runs
/// (RelWithDebInfo; figures in bench/README.md) scaled to the longest case
/// a case file may ask for (duration_s ≤ 600 s), with a margin; 0 leaves a
/// limit as inherited.
struct SandboxLimits {
  /// CPU time, s (SIGXCPU at the limit, SIGKILL 5 s later).
  std::uint64_t cpu_s = 900;
  /// Address space, bytes. Not set in an AddressSanitizer build (its shadow
  /// memory reserves terabytes of address space).
  std::uint64_t address_space_bytes = std::uint64_t{4} << 30;
  /// Largest file the run may write, bytes (SIGXFSZ beyond it).
  std::uint64_t file_size_bytes = std::uint64_t{2} << 30;
  /// Open file descriptors.
  std::uint64_t open_files = 256;
};

/// Enters the sandbox (steps 1-4 above) in the calling process; call it in
/// the run's child before the controller is created. `run_folder` must
/// exist. `golden_case_folder` (`<golden_dir>/<case>`) is made writable if
/// it exists, or, with `bless`, after creating it. Throws InternalError if a
/// step the kernel supports fails (a run never goes on half-sandboxed).
void EnterRunSandbox(const std::filesystem::path& run_folder,
                     const std::filesystem::path& golden_case_folder, bool bless,
                     const SandboxLimits& limits = {});

/// Notes for the run summary about isolation this process could not get,
/// e.g. "landlock: not available (...)": empty when everything applied, or
/// before EnterRunSandbox.
const std::vector<std::string>& RunSandboxNotes();

/// The Landlock ABI version of this kernel, or 0 when it has none (or has it
/// disabled), with the reason in `*why` (if given).
int LandlockAbiVersion(std::string* why = nullptr);

}  // namespace faultbench
