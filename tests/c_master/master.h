/* The parts of the C master that do not depend on the FMI version: the platform (loading a
 * library, a clock), reading modelDescription.xml, and the closed loop over two slaves. The
 * FMI 2.0 slaves are in fmi2.c, the FMI 3.0 ones (Co-Simulation, Scheduled Execution) in fmi3.c. */
#ifndef MASTER_H
#define MASTER_H

#include <stddef.h>

#ifdef _WIN32
#define FMI2_PLATFORM "win64"
#define FMI3_PLATFORM "x86_64-windows"
#define SUFFIX "dll"
#define SEPARATOR '\\'
#elif defined(__aarch64__)
/* FMI 3.0 only: the FMI 2.0 archives carry no ARM binary. */
#define FMI2_PLATFORM "aarch64-linux"
#define FMI3_PLATFORM "aarch64-linux"
#define SUFFIX "so"
#define SEPARATOR '/'
#else
#define FMI2_PLATFORM "linux64"
#define FMI3_PLATFORM "x86_64-linux"
#define SUFFIX "so"
#define SEPARATOR '/'
#endif

typedef void *library;

void fail(const char *what, const char *detail);
/* Exits naming `call` unless success is true. */
void check(int success, const char *call);
double now_seconds(void);

/* An extracted FMU: its folder, modelDescription.xml and the library of <interface_element>'s
 * modelIdentifier in binaries/<platform>/. */
typedef struct {
    char dir[1024];
    char *xml;
    library lib;
} extracted;

void load_extracted(extracted *f, const char *dir, const char *interface_element,
                    const char *platform);
/* The function `name` of the FMU's library; exits if it is missing. */
void *required(const extracted *f, const char *name);
/* The value of attribute `name` in the first element `<element` of the XML, copied into out. */
void root_attribute(const extracted *f, const char *element, const char *name, char *out,
                    size_t n);
/* The valueReference of the variable called `name` (ScalarVariable in FMI 2.0, the typed
 * elements in FMI 3.0). */
unsigned value_reference(const char *xml, const char *name);
/* The absolute path of the FMU's resources folder, with a trailing separator, into out. */
void resources_path(const extracted *f, char separator, char *out, size_t n);

/* A parameter set before initialization (law, reference source, plant model). */
typedef struct {
    const char *name;
    int value;
} setting;

/* A started instance, initialized, as the loop drives it. */
typedef struct slave {
    void *instance;
    const char *xml;
    const char *step_name; /* "step", or "activation" for a clock tick */
    void (*set_reals)(struct slave *, const unsigned *vr, size_t n, const double *values);
    void (*get_reals)(struct slave *, const unsigned *vr, size_t n, double *values);
    /* The step [t, t + h), or the clock's tick at t. */
    void (*step)(struct slave *, double t, double h);
    void (*finish)(struct slave *); /* terminate and free */
} slave;

/* One FMU in one interface of one FMI version. */
typedef struct {
    const char *label;    /* for the timing lines: "fmi2", "fmi3", "fmi3-se" */
    const char *platform; /* the binaries/ folder */
    void *(*load)(const char *dir);
    slave (*start)(void *fmu, const char *name, const setting *settings, size_t n, double h,
                   double stop);
} fmi_interface;

extern const fmi_interface fmi2_co_simulation, fmi3_co_simulation, fmi3_scheduled_execution;

#endif
