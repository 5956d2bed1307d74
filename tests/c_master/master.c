/* A small Co-Simulation master in plain C, as a Windows or Linux tool sees the FMUs: it reads
 * modelDescription.xml of two extracted FMUs (controller `tsmcspo`, plant `hydraulic_servo`),
 * loads the library of the interface asked for, and runs the closed loop of INTERFACE.md (plant
 * theta_meas, omega -> controller theta, omega; controller u -> plant u) for 20000 steps of 2 ms
 * with the built-in reference, for each law:model pair given.
 *
 * usage: c_master MODE CONTROLLER_DIR PLANT_DIR LAW:MODEL [LAW:MODEL ...]
 *   MODE fmi2     both FMUs in FMI 2.0 Co-Simulation (binaries/linux64, win64)
 *        fmi3     both FMUs in FMI 3.0 Co-Simulation (binaries/x86_64-linux, x86_64-windows)
 *        fmi3-se  the controller in FMI 3.0 Scheduled Execution (one activation of its clock
 *                 per step), the plant in FMI 3.0 Co-Simulation
 *
 * stdout: per pair a line "# controller=L model=M", then one line per communication point with
 * theta, omega, u, psi_hat printed with %.17g, so that two platforms' or two standards' outputs
 * can be compared as text, bit for bit. stderr: the mean cost of a controller step (or
 * activation) and of a plant step. Built with gcc (Linux) and x86_64-w64-mingw32-gcc (Windows)
 * by tests/c_master.rs, from master.c, fmi2.c and fmi3.c. */
#ifndef _WIN32
#define _POSIX_C_SOURCE 200809L /* clock_gettime, getcwd */
#endif
#include "master.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <fcntl.h>
#include <io.h>
#include <windows.h>
static library open_library(const char *path) { return (library)LoadLibraryA(path); }
static void *symbol(library lib, const char *name) {
    return (void *)GetProcAddress((HMODULE)lib, name);
}
double now_seconds(void) {
    LARGE_INTEGER f, c;
    QueryPerformanceFrequency(&f);
    QueryPerformanceCounter(&c);
    return (double)c.QuadPart / (double)f.QuadPart;
}
static int current_dir(char *buf, size_t n) { return GetCurrentDirectoryA((DWORD)n, buf) > 0; }
#else
#include <dlfcn.h>
#include <time.h>
#include <unistd.h>
static library open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(library lib, const char *name) { return dlsym(lib, name); }
double now_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
static int current_dir(char *buf, size_t n) { return getcwd(buf, n) != NULL; }
#endif

void fail(const char *what, const char *detail) {
    fprintf(stderr, "c_master: %s %s\n", what, detail ? detail : "");
    exit(1);
}

void check(int success, const char *call) {
    if (!success) fail("failed:", call);
}

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    long n;
    char *text;
    if (!f) fail("cannot open", path);
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    text = malloc((size_t)n + 1);
    if (!text || fread(text, 1, (size_t)n, f) != (size_t)n) fail("cannot read", path);
    text[n] = 0;
    fclose(f);
    return text;
}

/* The value of attribute `name` in the element starting at `element`, copied into out. */
static int attribute(const char *element, const char *name, char *out, size_t n) {
    const char *end = strchr(element, '>');
    char key[64];
    const char *at;
    size_t len;
    snprintf(key, sizeof key, " %s=\"", name);
    at = strstr(element, key);
    if (!at || (end && at > end)) return 0;
    at += strlen(key);
    len = strcspn(at, "\"");
    if (len >= n) return 0;
    memcpy(out, at, len);
    out[len] = 0;
    return 1;
}

void root_attribute(const extracted *f, const char *element, const char *name, char *out,
                    size_t n) {
    const char *at = strstr(f->xml, element);
    if (!at || !attribute(at, name, out, n)) {
        fprintf(stderr, "c_master: no %s in %s of %s\n", name, element, f->dir);
        exit(1);
    }
}

unsigned value_reference(const char *xml, const char *name) {
    char key[256], vr[32];
    const char *at = xml;
    snprintf(key, sizeof key, " name=\"%s\"", name);
    /* Units, types and log categories have names too, but no valueReference. */
    while ((at = strstr(at, key)) != NULL) {
        const char *element = at;
        while (element > xml && *element != '<') element--;
        if (attribute(element, "valueReference", vr, sizeof vr))
            return (unsigned)strtoul(vr, NULL, 10);
        at += 1;
    }
    fail("no variable", name);
    return 0;
}

void load_extracted(extracted *f, const char *dir, const char *interface_element,
                    const char *platform) {
    char path[4096], model_identifier[256];
    if (snprintf(f->dir, sizeof f->dir, "%s", dir) >= (int)sizeof f->dir) fail("path too long:", dir);
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    f->xml = read_file(path);
    root_attribute(f, interface_element, "modelIdentifier", model_identifier,
                   sizeof model_identifier);
    snprintf(path, sizeof path, "%s/binaries/%s/%s." SUFFIX, dir, platform, model_identifier);
    f->lib = open_library(path);
    if (!f->lib) fail("cannot load", path);
}

void *required(const extracted *f, const char *name) {
    void *p = symbol(f->lib, name);
    if (!p) fail("missing function", name);
    return p;
}

void resources_path(const extracted *f, char separator, char *out, size_t n) {
    char cwd[4096];
    size_t i;
    if (!current_dir(cwd, sizeof cwd)) fail("no current directory", NULL);
    if (snprintf(out, n, "%s/%s/resources/", cwd, f->dir) >= (int)n) fail("path too long:", f->dir);
    for (i = 0; out[i]; i++)
        if (out[i] == '/' || out[i] == '\\') out[i] = separator;
}

enum { STEPS = 20000 };
static const double H = 0.002;

static void run_loop(const fmi_interface *ctrl_interface, void *ctrl_fmu,
                     const fmi_interface *plant_interface, void *plant_fmu, int law, int model) {
    const setting ctrl_settings[2] = {{"controller", law}, {"reference", 1}};
    const setting plant_settings[1] = {{"model", model}};
    slave c = ctrl_interface->start(ctrl_fmu, "controller", ctrl_settings, 2, H, STEPS * H);
    slave p = plant_interface->start(plant_fmu, "plant", plant_settings, 1, H, STEPS * H);
    const unsigned plant_out[2] = {value_reference(p.xml, "theta_meas"),
                                   value_reference(p.xml, "omega")};
    const unsigned plant_theta = value_reference(p.xml, "theta");
    const unsigned ctrl_in[2] = {value_reference(c.xml, "theta"), value_reference(c.xml, "omega")};
    const unsigned ctrl_out[2] = {value_reference(c.xml, "u"), value_reference(c.xml, "psi_hat")};
    const unsigned plant_u = value_reference(p.xml, "u");
    double measured[2], theta, out[2], controller_time = 0.0, plant_time = 0.0, t0;
    int k;
    printf("# controller=%d model=%d\n", law, model);
    for (k = 0; k < STEPS; k++) {
        double t = k * H; /* never a running sum */
        p.get_reals(&p, plant_out, 2, measured);
        p.get_reals(&p, &plant_theta, 1, &theta);
        c.set_reals(&c, ctrl_in, 2, measured);
        t0 = now_seconds();
        c.step(&c, t, H);
        controller_time += now_seconds() - t0;
        c.get_reals(&c, ctrl_out, 2, out);
        p.set_reals(&p, &plant_u, 1, out);
        t0 = now_seconds();
        p.step(&p, t, H);
        plant_time += now_seconds() - t0;
        printf("%.17g %.17g %.17g %.17g\n", theta, measured[1], out[0], out[1]);
    }
    c.finish(&c);
    p.finish(&p);
    fprintf(stderr,
            "timing %s %s controller=%d model=%d: controller %s %.0f ns, plant step %.0f ns\n",
            ctrl_interface->label, ctrl_interface->platform, law, model, c.step_name,
            1e9 * controller_time / STEPS, 1e9 * plant_time / STEPS);
}

int main(int argc, char **argv) {
    static char buffer[1 << 16];
    const fmi_interface *ctrl_interface, *plant_interface;
    void *ctrl, *plant;
    int i;
    if (argc < 5)
        fail("usage: c_master fmi2|fmi3|fmi3-se CONTROLLER_DIR PLANT_DIR LAW:MODEL [LAW:MODEL ...]",
             NULL);
    if (strcmp(argv[1], "fmi2") == 0) {
        ctrl_interface = plant_interface = &fmi2_co_simulation;
    } else if (strcmp(argv[1], "fmi3") == 0) {
        ctrl_interface = plant_interface = &fmi3_co_simulation;
    } else if (strcmp(argv[1], "fmi3-se") == 0) {
        ctrl_interface = &fmi3_scheduled_execution;
        plant_interface = &fmi3_co_simulation;
    } else {
        fail("MODE is fmi2, fmi3 or fmi3-se, not", argv[1]);
        return 1;
    }
#ifdef _WIN32
    _setmode(_fileno(stdout), _O_BINARY); /* "\n", not "\r\n": the same bytes as on Linux */
#endif
    setvbuf(stdout, buffer, _IOFBF, sizeof buffer);
    ctrl = ctrl_interface->load(argv[2]);
    plant = plant_interface->load(argv[3]);
    for (i = 4; i < argc; i++) {
        int law, model;
        if (sscanf(argv[i], "%d:%d", &law, &model) != 2) fail("not LAW:MODEL:", argv[i]);
        run_loop(ctrl_interface, ctrl, plant_interface, plant, law, model);
    }
    fflush(stdout);
    return 0;
}
