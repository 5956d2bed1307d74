/* The logger the master hands to FMI 2.0 FMUs. FMI 2.0's logger is variadic (the message is a
 * printf format, fmi2 section 2.1.5), which stable Rust cannot define, so this formats the
 * message and hands the text to Rust (closed_loop_fmi2_log, src/fmu.rs). Unlike the logger of
 * the `fmi` crate, it takes a NULL instance name, category or message (an FMU failing in
 * fmi2Instantiate passes NULLs) without dereferencing them, and formats into a bounded
 * buffer on the stack. */
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

void closed_loop_fmi2_log(int status, const char *instance_name, const char *message);

void closed_loop_fmi2_logger(void *component_environment, const char *instance_name, int status,
                             const char *category, const char *message, ...) {
  char text[2048];
  va_list args;
  (void)component_environment;
  (void)category;
  if (message == NULL) {
    closed_loop_fmi2_log(status, instance_name, NULL);
    return;
  }
  va_start(args, message);
  /* Longer messages are cut at the buffer's end, still NUL-terminated. */
  int written = vsnprintf(text, sizeof text, message, args);
  va_end(args);
  closed_loop_fmi2_log(status, instance_name, written < 0 ? message : text);
}
