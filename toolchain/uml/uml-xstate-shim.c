// LD_PRELOAD shim for Debian 12's linux.uml (6.1) on hosts whose XSAVE area is
// larger than UML's fixed 832-byte struct _xstate (AVX-512/AMX hosts).
//
// UML probes NT_X86_XSTATE with PTRACE_GETREGSET (a short read succeeds, so it
// enables xstate support), but the host kernel accepts PTRACE_SETREGSET only
// with the whole standard-format buffer (count == fpu_user_cfg.max_size) and
// otherwise fails with EFAULT; UML then dies at the first guest process with
// "userspace - ptrace set fp regs failed, errno = 14".
//
// Fix: a short SETREGSET is widened. The target's full current state is read,
// UML's prefix (legacy area, XSAVE header, AVX upper halves) is laid over it and
// the full buffer written back. Components beyond UML's prefix (AVX-512, AMX)
// keep the traced process's current contents, which is what UML would have
// left there had the write worked. Everything else is passed through.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <elf.h>
#include <stdarg.h>
#include <string.h>
#include <sys/ptrace.h>  // for the request names only
#include <sys/types.h>
#include <sys/uio.h>

typedef long (*ptrace_fn)(enum __ptrace_request, pid_t, void*, void*);

long ptrace(enum __ptrace_request req, ...) {
  static ptrace_fn real;
  if (!real) real = (ptrace_fn)dlsym(RTLD_NEXT, "ptrace");
  va_list ap;
  va_start(ap, req);
  pid_t pid = va_arg(ap, pid_t);
  void* addr = va_arg(ap, void*);
  void* data = va_arg(ap, void*);
  va_end(ap);
  enum { kFull = 16384 };
  if (req == PTRACE_SETREGSET && (long)addr == NT_X86_XSTATE && data != NULL) {
    struct iovec* in = (struct iovec*)data;
    if (in->iov_len < kFull) {
      static _Alignas(64) unsigned char buf[kFull];  // UML calls this from one thread
      struct iovec full = {buf, sizeof buf};
      if (real(PTRACE_GETREGSET, pid, addr, &full) == 0 && full.iov_len > in->iov_len) {
        memcpy(buf, in->iov_base, in->iov_len);
        return real(PTRACE_SETREGSET, pid, addr, &full);
      }
    }
  }
  return real(req, pid, addr, data);
}
