// telegrasp: the command line's front door. It loads nothing but the C library, so it starts in about a
// millisecond; for `telegrasp run` it blocks SIGINT, SIGTERM and SIGUSR1 before anything else, then
// executes the real program, telegrasp-core, beside it (the blocked mask is inherited across exec, so a
// signal sent while telegrasp-core's many libraries load stays pending until the service has installed
// its handlers and unblocks it: a clean stop or the e-stop at any moment, start-up included).
// Every other command runs with the signal mask it was given.
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

namespace {

bool is_run(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] == '-') continue;  // global flags before the command (--json)
    return strcmp(argv[i], "run") == 0;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (is_run(argc, argv)) {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGUSR1);
    sigprocmask(SIG_BLOCK, &set, nullptr);
  }
  char self[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) {
    fprintf(stderr, "error: telegrasp: cannot find its own executable (/proc/self/exe): %s\n", strerror(errno));
    return 1;
  }
  self[n] = '\0';
  char* slash = strrchr(self, '/');
  if (slash == nullptr) slash = self;
  *slash = '\0';
  char core[PATH_MAX + 32];
  snprintf(core, sizeof core, "%s/telegrasp-core", self);
  execv(core, argv);
  fprintf(stderr, "error: telegrasp: cannot start %s: %s\n", core, strerror(errno));
  return 1;
}
