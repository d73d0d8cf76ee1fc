/* Linked into the FMU binaries of the old-glibc build (FLM_GLIBC_COMPAT) with
 * -Wl,--wrap=pow,--wrap=exp,--wrap=log: glibc 2.29 gave pow, exp and log new symbol versions
 * (new implementations without the SVID error wrappers), which would make every FMU need
 * GLIBC_2.29. These wrappers call the same functions under their first x86-64 version,
 * GLIBC_2.2.5, which every glibc has; on glibc >= 2.29 that version runs the same new code. */

double flm_pow_glibc_2_2_5(double x, double y);
double flm_exp_glibc_2_2_5(double x);
double flm_log_glibc_2_2_5(double x);

__asm__(".symver flm_pow_glibc_2_2_5, pow@GLIBC_2.2.5");
__asm__(".symver flm_exp_glibc_2_2_5, exp@GLIBC_2.2.5");
__asm__(".symver flm_log_glibc_2_2_5, log@GLIBC_2.2.5");

double __wrap_pow(double x, double y);
double __wrap_exp(double x);
double __wrap_log(double x);

double __wrap_pow(double x, double y) {
    return flm_pow_glibc_2_2_5(x, y);
}
double __wrap_exp(double x) {
    return flm_exp_glibc_2_2_5(x);
}
double __wrap_log(double x) {
    return flm_log_glibc_2_2_5(x);
}
