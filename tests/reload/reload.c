/* Loads an FMU's shared library, instantiates, initializes, steps, frees and unloads it, again
 * and again, and prints the bytes the C heap holds in use (mallinfo2) after the warm-up cycles,
 * after the last, and the number of cycles between: a library that leaves memory behind at
 * dlclose makes the heap grow with every cycle (a 16-byte block costs a 32-byte chunk a cycle).
 *
 *   reload <library> <2|3> <GUID or instantiation token> <cycles>
 *
 * The warm-up lets the loader reach what it keeps for good. Its own bookkeeping (TLS module
 * slots, scope arrays) still grows by a few chunks at a few cycles later on, then stops: a
 * step of some tens of bytes, not a slope. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <malloc.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct {
    void (*logger)(void *, const char *, int, const char *, const char *, ...);
    void *(*allocate_memory)(size_t, size_t);
    void (*free_memory)(void *);
    void (*step_finished)(void *, int);
    void *component_environment;
} fmi2_callbacks;

static void fmi2_logger(void *env, const char *name, int status, const char *category,
                        const char *message, ...) {
    (void)env; (void)name; (void)status; (void)category; (void)message;
}

static void fmi3_logger(void *env, int status, const char *category, const char *message) {
    (void)env; (void)status; (void)category; (void)message;
}

static void *symbol(void *library, const char *name) {
    void *f = dlsym(library, name);
    if (!f) {
        fprintf(stderr, "no %s\n", name);
        exit(2);
    }
    return f;
}

static void check(int status, const char *what) {
    if (status != 0) {
        fprintf(stderr, "%s returned %d\n", what, status);
        exit(2);
    }
}

static void fmi2_cycle(void *lib, const char *guid) {
    void *(*instantiate)(const char *, int, const char *, const char *, const fmi2_callbacks *,
                         int, int) = symbol(lib, "fmi2Instantiate");
    int (*setup)(void *, int, double, double, int, double) = symbol(lib, "fmi2SetupExperiment");
    int (*enter)(void *) = symbol(lib, "fmi2EnterInitializationMode");
    int (*exit_)(void *) = symbol(lib, "fmi2ExitInitializationMode");
    int (*step)(void *, double, double, int) = symbol(lib, "fmi2DoStep");
    void (*free_instance)(void *) = symbol(lib, "fmi2FreeInstance");
    fmi2_callbacks callbacks = {fmi2_logger, calloc, free, NULL, NULL};
    void *c = instantiate("reload", 1, guid, "file:///tmp/", &callbacks, 0, 0);
    if (!c) {
        fprintf(stderr, "fmi2Instantiate failed\n");
        exit(2);
    }
    check(setup(c, 0, 0.0, 0.0, 0, 0.0), "fmi2SetupExperiment");
    check(enter(c), "fmi2EnterInitializationMode");
    check(exit_(c), "fmi2ExitInitializationMode");
    check(step(c, 0.0, 0.002, 1), "fmi2DoStep");
    free_instance(c);
}

static void fmi3_cycle(void *lib, const char *token) {
    void *(*instantiate)(const char *, const char *, const char *, bool, bool, bool, bool,
                         const unsigned *, size_t, void *,
                         void (*)(void *, int, const char *, const char *), void *) =
        symbol(lib, "fmi3InstantiateCoSimulation");
    int (*enter)(void *, bool, double, double, bool, double) =
        symbol(lib, "fmi3EnterInitializationMode");
    int (*exit_)(void *) = symbol(lib, "fmi3ExitInitializationMode");
    int (*step)(void *, double, double, bool, bool *, bool *, bool *, double *) =
        symbol(lib, "fmi3DoStep");
    void (*free_instance)(void *) = symbol(lib, "fmi3FreeInstance");
    void *c = instantiate("reload", token, "/tmp/", false, false, false, false, NULL, 0, NULL,
                          fmi3_logger, NULL);
    if (!c) {
        fprintf(stderr, "fmi3InstantiateCoSimulation failed\n");
        exit(2);
    }
    bool event, terminate, early;
    double last;
    check(enter(c, false, 0.0, 0.0, false, 0.0), "fmi3EnterInitializationMode");
    check(exit_(c), "fmi3ExitInitializationMode");
    check(step(c, 0.0, 0.002, true, &event, &terminate, &early, &last), "fmi3DoStep");
    free_instance(c);
}

#define WARM_UP 10

int main(int argc, char **argv) {
    if (argc != 5) {
        fprintf(stderr, "usage: reload <library> <2|3> <GUID or token> <cycles>\n");
        return 2;
    }
    int version = atoi(argv[2]);
    int cycles = atoi(argv[4]);
    if (cycles <= WARM_UP) {
        fprintf(stderr, "give more than %d cycles\n", WARM_UP);
        return 2;
    }
    size_t after_warm_up = 0;
    for (int i = 0; i < cycles; i++) {
        void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
        if (!lib) {
            fprintf(stderr, "%s\n", dlerror());
            return 2;
        }
        if (version == 2) {
            fmi2_cycle(lib, argv[3]);
        } else {
            fmi3_cycle(lib, argv[3]);
        }
        if (dlclose(lib) != 0) {
            fprintf(stderr, "dlclose: %s\n", dlerror());
            return 2;
        }
        if (i + 1 == WARM_UP) {
            after_warm_up = mallinfo2().uordblks;
        }
    }
    printf("%zu %zu %d\n", after_warm_up, mallinfo2().uordblks, cycles - WARM_UP);
    return 0;
}
