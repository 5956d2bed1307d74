/* The FMI 2.0 Co-Simulation slaves of the C master (master.h). */
#include "master.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The FMI 2.0 types and functions used here (fmi2TypesPlatform.h, fmi2FunctionTypes.h). */
typedef void *fmi2Component;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef int fmi2Status; /* 0 fmi2OK */
typedef struct {
    void (*logger)(void *, const char *, fmi2Status, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;

typedef struct {
    extracted files;
    char guid[128];
    char resources[4096];
    fmi2Component (*instantiate)(const char *, int, const char *, const char *,
                                 const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
    void (*free_instance)(fmi2Component);
    fmi2Status (*setup_experiment)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean,
                                   fmi2Real);
    fmi2Status (*enter_init)(fmi2Component);
    fmi2Status (*exit_init)(fmi2Component);
    fmi2Status (*terminate)(fmi2Component);
    fmi2Status (*set_real)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *);
    fmi2Status (*get_real)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
    fmi2Status (*set_integer)(fmi2Component, const fmi2ValueReference *, size_t,
                              const fmi2Integer *);
    fmi2Status (*do_step)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
} fmu2;

/* What a slave's functions need: the FMU's functions and the instance. */
typedef struct {
    const fmu2 *fmu;
    fmi2Component component;
} instance2;

static void logger(void *env, const char *instance, fmi2Status status, const char *category,
                   const char *message, ...) {
    va_list args;
    (void)env;
    fprintf(stderr, "[%s %d %s] ", instance ? instance : "?", status, category ? category : "");
    va_start(args, message);
    vfprintf(stderr, message, args);
    va_end(args);
    fputc('\n', stderr);
}

static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

static void *load(const char *dir) {
    fmu2 *f = calloc(1, sizeof *f);
    char path[4000];
    if (!f) fail("out of memory", NULL);
    load_extracted(&f->files, dir, "<CoSimulation", FMI2_PLATFORM);
    root_attribute(&f->files, "<fmiModelDescription", "guid", f->guid, sizeof f->guid);
    /* A file URI: file:///C:/... on Windows, file:///home/... on Linux. */
    resources_path(&f->files, '/', path, sizeof path);
    snprintf(f->resources, sizeof f->resources, "file://%s%s", path[0] == '/' ? "" : "/", path);
    f->instantiate = required(&f->files, "fmi2Instantiate");
    f->free_instance = required(&f->files, "fmi2FreeInstance");
    f->setup_experiment = required(&f->files, "fmi2SetupExperiment");
    f->enter_init = required(&f->files, "fmi2EnterInitializationMode");
    f->exit_init = required(&f->files, "fmi2ExitInitializationMode");
    f->terminate = required(&f->files, "fmi2Terminate");
    f->set_real = required(&f->files, "fmi2SetReal");
    f->get_real = required(&f->files, "fmi2GetReal");
    f->set_integer = required(&f->files, "fmi2SetInteger");
    f->do_step = required(&f->files, "fmi2DoStep");
    return f;
}

static void set_reals(slave *s, const unsigned *vr, size_t n, const double *values) {
    instance2 *i = s->instance;
    check(i->fmu->set_real(i->component, vr, n, values) == 0, "fmi2SetReal");
}

static void get_reals(slave *s, const unsigned *vr, size_t n, double *values) {
    instance2 *i = s->instance;
    check(i->fmu->get_real(i->component, vr, n, values) == 0, "fmi2GetReal");
}

static void step(slave *s, double t, double h) {
    instance2 *i = s->instance;
    check(i->fmu->do_step(i->component, t, h, 1) == 0, "fmi2DoStep");
}

static void finish(slave *s) {
    instance2 *i = s->instance;
    check(i->fmu->terminate(i->component) == 0, "fmi2Terminate");
    i->fmu->free_instance(i->component);
    free(i);
}

static slave start(void *fmu, const char *name, const setting *settings, size_t n, double h,
                   double stop) {
    const fmu2 *f = fmu;
    instance2 *i = malloc(sizeof *i);
    slave s = {NULL, NULL, "step", set_reals, get_reals, step, finish};
    size_t k;
    (void)h;
    if (!i) fail("out of memory", NULL);
    i->fmu = f;
    i->component = f->instantiate(name, 1, f->guid, f->resources, &callbacks, 0, 0);
    if (!i->component) fail("fmi2Instantiate failed for", name);
    for (k = 0; k < n; k++) {
        const fmi2ValueReference vr = value_reference(f->files.xml, settings[k].name);
        const fmi2Integer v = settings[k].value;
        check(f->set_integer(i->component, &vr, 1, &v) == 0, "fmi2SetInteger");
    }
    check(f->setup_experiment(i->component, 0, 0.0, 0.0, 1, stop) == 0, "fmi2SetupExperiment");
    check(f->enter_init(i->component) == 0, "fmi2EnterInitializationMode");
    check(f->exit_init(i->component) == 0, "fmi2ExitInitializationMode");
    s.instance = i;
    s.xml = f->files.xml;
    return s;
}

const fmi_interface fmi2_co_simulation = {"fmi2", FMI2_PLATFORM, load, start};
