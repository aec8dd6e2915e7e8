/* LD_PRELOAD'ed into the `mesotherm` program by tests/test_stop_watchdog.cpp (StopWatchdogCli.*):
 * turns KLU's numeric factorisation into the uninterruptible library call the stop watchdog is
 * for. From the MESOTHERM_STUCK_AT_CALL-th call of klu_l_factor or klu_l_refactor on (counted
 * together), the call creates the file MESOTHERM_STUCK_MARKER (so the test knows the run is
 * inside it) and then never returns; every earlier call goes to the real KLU. Without
 * MESOTHERM_STUCK_AT_CALL it changes nothing. SUNDIALS' KLU solver reaches both functions
 * through the dynamic linker, so the preloaded ones are the ones it calls. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

typedef void* (*factor_function)(long*, long*, double*, void*, void*);
typedef int (*refactor_function)(long*, long*, double*, void*, void*, void*);

static int calls = 0;

static void get_stuck_when_due(void) {
    const char* at = getenv("MESOTHERM_STUCK_AT_CALL");
    if (at == NULL || ++calls < atoi(at)) return;
    const char* marker = getenv("MESOTHERM_STUCK_MARKER");
    if (marker != NULL) {
        const int fd = open(marker, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) close(fd);
    }
    for (;;) sleep(1000); /* a signal handler returning wakes sleep(): sleep again */
}

void* klu_l_factor(long* Ap, long* Ai, double* Ax, void* symbolic, void* common) {
    get_stuck_when_due();
    const factor_function real = (factor_function)dlsym(RTLD_NEXT, "klu_l_factor");
    return real(Ap, Ai, Ax, symbolic, common);
}

int klu_l_refactor(long* Ap, long* Ai, double* Ax, void* symbolic, void* numeric, void* common) {
    get_stuck_when_due();
    const refactor_function real = (refactor_function)dlsym(RTLD_NEXT, "klu_l_refactor");
    return real(Ap, Ai, Ax, symbolic, numeric, common);
}
