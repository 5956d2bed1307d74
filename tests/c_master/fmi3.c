/* The FMI 3.0 slaves of the C master (master.h): Co-Simulation (fmi3DoStep) and Scheduled
 * Execution (the controller's input clock, its interval read with fmi3GetIntervalDecimal in
 * Initialization Mode, one fmi3ActivateModelPartition per tick), against the standard's headers
 * (fmi3/, v3.0.2). */
#include "master.h"

#include "fmi3/fmi3FunctionTypes.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    extracted files;
    int scheduled; /* Scheduled Execution, else Co-Simulation */
    char token[128];
    char resources[4096];
    fmi3ValueReference clock; /* Scheduled Execution: the input clock */
    fmi3InstantiateCoSimulationTYPE *instantiate_co_simulation;
    fmi3InstantiateScheduledExecutionTYPE *instantiate_scheduled_execution;
    fmi3FreeInstanceTYPE *free_instance;
    fmi3EnterInitializationModeTYPE *enter_init;
    fmi3ExitInitializationModeTYPE *exit_init;
    fmi3TerminateTYPE *terminate;
    fmi3SetFloat64TYPE *set_float64;
    fmi3GetFloat64TYPE *get_float64;
    fmi3SetInt32TYPE *set_int32;
    fmi3DoStepTYPE *do_step;
    fmi3GetIntervalDecimalTYPE *get_interval;
    fmi3GetShiftDecimalTYPE *get_shift;
    fmi3ActivateModelPartitionTYPE *activate;
} fmu3;

typedef struct {
    const fmu3 *fmu;
    fmi3Instance instance;
} instance3;

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                   fmi3String message) {
    (void)env;
    fprintf(stderr, "[%d %s] %s\n", (int)status, category ? category : "", message ? message : "");
}

/* OK or Warning (which the logger has shown). */
static int ok(fmi3Status status) { return status == fmi3OK || status == fmi3Warning; }

static fmu3 *load(const char *dir, int scheduled) {
    fmu3 *f = calloc(1, sizeof *f);
    if (!f) fail("out of memory", NULL);
    f->scheduled = scheduled;
    load_extracted(&f->files, dir, scheduled ? "<ScheduledExecution" : "<CoSimulation",
                   FMI3_PLATFORM);
    root_attribute(&f->files, "<fmiModelDescription", "instantiationToken", f->token,
                   sizeof f->token);
    resources_path(&f->files, SEPARATOR, f->resources, sizeof f->resources);
    f->free_instance = required(&f->files, "fmi3FreeInstance");
    f->enter_init = required(&f->files, "fmi3EnterInitializationMode");
    f->exit_init = required(&f->files, "fmi3ExitInitializationMode");
    f->terminate = required(&f->files, "fmi3Terminate");
    f->set_float64 = required(&f->files, "fmi3SetFloat64");
    f->get_float64 = required(&f->files, "fmi3GetFloat64");
    f->set_int32 = required(&f->files, "fmi3SetInt32");
    if (scheduled) {
        char clock[32];
        /* The controller's only clock. */
        root_attribute(&f->files, "<Clock ", "valueReference", clock, sizeof clock);
        f->clock = (fmi3ValueReference)strtoul(clock, NULL, 10);
        f->instantiate_scheduled_execution =
            required(&f->files, "fmi3InstantiateScheduledExecution");
        f->get_interval = required(&f->files, "fmi3GetIntervalDecimal");
        f->get_shift = required(&f->files, "fmi3GetShiftDecimal");
        f->activate = required(&f->files, "fmi3ActivateModelPartition");
    } else {
        f->instantiate_co_simulation = required(&f->files, "fmi3InstantiateCoSimulation");
        f->do_step = required(&f->files, "fmi3DoStep");
    }
    return f;
}

static void *load_co_simulation(const char *dir) { return load(dir, 0); }
static void *load_scheduled_execution(const char *dir) { return load(dir, 1); }

static void set_reals(slave *s, const unsigned *vr, size_t n, const double *values) {
    instance3 *i = s->instance;
    check(ok(i->fmu->set_float64(i->instance, vr, n, values, n)), "fmi3SetFloat64");
}

static void get_reals(slave *s, const unsigned *vr, size_t n, double *values) {
    instance3 *i = s->instance;
    check(ok(i->fmu->get_float64(i->instance, vr, n, values, n)), "fmi3GetFloat64");
}

static void do_step(slave *s, double t, double h) {
    instance3 *i = s->instance;
    fmi3Boolean event = fmi3False, terminate = fmi3False, early = fmi3False;
    fmi3Float64 last = 0.0;
    check(ok(i->fmu->do_step(i->instance, t, h, fmi3True, &event, &terminate, &early, &last)),
          "fmi3DoStep");
    check(!event && !terminate && !early && last == t + h, "fmi3DoStep (a full step)");
}

/* The clock's tick at t; h is its interval (checked in start). */
static void activate(slave *s, double t, double h) {
    instance3 *i = s->instance;
    (void)h;
    check(ok(i->fmu->activate(i->instance, i->fmu->clock, t)), "fmi3ActivateModelPartition");
}

static void finish(slave *s) {
    instance3 *i = s->instance;
    check(ok(i->fmu->terminate(i->instance)), "fmi3Terminate");
    i->fmu->free_instance(i->instance);
    free(i);
}

/* Scheduled Execution: in Initialization Mode the clock's interval must be the loop's step h
 * (one tick per step) and its first tick at the start time. */
static void check_clock(const instance3 *i, double h) {
    fmi3Float64 interval = 0.0, shift = -1.0;
    fmi3IntervalQualifier qualifier = fmi3IntervalNotYetKnown;
    check(ok(i->fmu->get_interval(i->instance, &i->fmu->clock, 1, &interval, &qualifier)),
          "fmi3GetIntervalDecimal");
    check(ok(i->fmu->get_shift(i->instance, &i->fmu->clock, 1, &shift)), "fmi3GetShiftDecimal");
    check(qualifier == fmi3IntervalChanged && interval == h && shift == 0.0,
          "the clock ticks every step from t = 0");
}

static slave start(void *fmu, const char *name, const setting *settings, size_t n, double h,
                   double stop) {
    const fmu3 *f = fmu;
    instance3 *i = malloc(sizeof *i);
    slave s = {NULL, NULL, "step", set_reals, get_reals, do_step, finish};
    size_t k;
    if (!i) fail("out of memory", NULL);
    i->fmu = f;
    if (f->scheduled) {
        i->instance = f->instantiate_scheduled_execution(name, f->token, f->resources, fmi3False,
                                                         fmi3False, NULL, logger, NULL, NULL,
                                                         NULL);
        s.step_name = "activation";
        s.step = activate;
    } else {
        i->instance = f->instantiate_co_simulation(name, f->token, f->resources, fmi3False,
                                                   fmi3False, fmi3False, fmi3False, NULL, 0,
                                                   NULL, logger, NULL);
    }
    if (!i->instance) fail("fmi3Instantiate failed for", name);
    /* The settings are selectors (Int32), set with fmi3SetInt32 before initialization. */
    for (k = 0; k < n; k++) {
        const fmi3ValueReference vr = value_reference(f->files.xml, settings[k].name);
        const fmi3Int32 v = settings[k].value;
        check(ok(f->set_int32(i->instance, &vr, 1, &v, 1)), "fmi3SetInt32");
    }
    check(ok(f->enter_init(i->instance, fmi3False, 0.0, 0.0, fmi3True, stop)),
          "fmi3EnterInitializationMode");
    if (f->scheduled) check_clock(i, h);
    check(ok(f->exit_init(i->instance)), "fmi3ExitInitializationMode");
    s.instance = i;
    s.xml = f->files.xml;
    return s;
}

const fmi_interface fmi3_co_simulation = {"fmi3", FMI3_PLATFORM, load_co_simulation, start};
const fmi_interface fmi3_scheduled_execution = {"fmi3-se", FMI3_PLATFORM,
                                                load_scheduled_execution, start};
