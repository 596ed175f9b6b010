/* A C caller of the exodyn C ABI (include/exodyn.h, libexodyn_ffi.a): the dynamics of
 * cass5 and cass12 in float and double, then each controller on a fixed sequence of
 * inputs, then the error paths (null pointers, wrong lengths, uninitialised and
 * misaligned states, bad settings, non-finite inputs).
 *
 * Output, one record per line, for ffi/tests/c_example.rs to replay in Rust:
 *   version <string>
 *   call <name> <status> in <n> <values...> out <m> <values...>
 *   loop <name> <status> <timestamp> <valid bits> <fault bits> in <n> <channels...>
 *        out <m> <commands...>          (one line: a supervised loop's period)
 *   check <label> ok|FAIL <status name>
 *   done <checks> checks, <failures> failures
 * Floats are printed with 9 significant digits and doubles with 17, which read back
 * to the same bits. The program exits with 1 if any check failed.
 *
 * Builds as C99 for the host (cc) and for the Cortex-M4F (arm-none-eabi-gcc, newlib,
 * semihosting: ffi/c/build-arm.sh). No heap use of its own, states in static storage. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "exodyn.h"

#define LEN(a) (sizeof(a) / sizeof((a)[0]))

static unsigned checks;
static unsigned failures;

/* Fixed inputs: a pose, rates, accelerations and torques (12 values; cass5 takes the
 * first 5), written once as float and once as double literals. */
#define INPUTS(T, S)                                                                     \
    static const T Q_##S[12] = {0.05, -0.1, 0.2, 0.03, -0.15, 0.1,                     \
                                -0.05, 0.12, -0.08, 0.04, 0.02, -0.06};                 \
    static const T QD_##S[12] = {0.3, -0.2, 0.5, 0.0, 0.1, -0.4,                       \
                                 0.25, -0.15, 0.05, 0.2, -0.3, 0.35};                   \
    static const T QDD_##S[12] = {1.0, -0.5, 2.0, 0.25, -1.5, 0.75,                    \
                                  -0.25, 0.5, 1.25, -2.0, 0.1, -0.1};                   \
    static const T TAU_##S[12] = {2.0, -5.0, 10.0, 1.0, -3.0, 4.0,                     \
                                  -2.0, 6.0, -1.0, 0.5, 3.0, -4.0};
INPUTS(float, F)
INPUTS(double, D)

static void values_f(const char *tag, const float *v, size_t n)
{
    size_t i;
    printf(" %s %u", tag, (unsigned)n);
    for (i = 0; i < n; i++) {
        printf(" %.9g", (double)v[i]);
    }
}

static void values_d(const char *tag, const double *v, size_t n)
{
    size_t i;
    printf(" %s %u", tag, (unsigned)n);
    for (i = 0; i < n; i++) {
        printf(" %.17g", v[i]);
    }
}

/* A record of a float call: the name, its status, inputs, outputs. */
static void call_f(const char *name, ExodynStatus st, const float *in, size_t n_in,
                   const float *out, size_t n_out)
{
    printf("call %s %d", name, (int)st);
    values_f("in", in, n_in);
    values_f("out", out, n_out);
    printf("\n");
}

static void call_d(const char *name, ExodynStatus st, const double *in, size_t n_in,
                   const double *out, size_t n_out)
{
    printf("call %s %d", name, (int)st);
    values_d("in", in, n_in);
    values_d("out", out, n_out);
    printf("\n");
}

static void check(const char *label, int ok, ExodynStatus st)
{
    checks++;
    if (!ok) {
        failures++;
    }
    printf("check %s %s %s\n", label, ok ? "ok" : "FAIL", exodyn_status_name(st));
}

/* A status check: `st` must be `want`. */
static void expect(const char *label, ExodynStatus st, ExodynStatus want)
{
    check(label, st == want, st);
}

/* ----------------------------------------------------------------------- models */

/* The four dynamics functions of one model in one scalar. */
#define MODEL(M, N, T, S, call, SUFFIX)                                                  \
    static void model_##M##_##S(void)                                                    \
    {                                                                                    \
        T in[3 * N] = {0}, mm[N * N] = {0}, out[N] = {0};                                \
        ExodynStatus st;                                                                 \
        memcpy(in, Q_##S, sizeof(T) * N);                                                \
        st = exodyn_##M##_mass_matrix_##S##_(Q_##S, N, mm, N * N);                      \
        call(#M "_mass_matrix_" SUFFIX, st, in, N, mm, N * N);                                   \
        st = exodyn_##M##_gravity_##S##_(Q_##S, N, out, N);                              \
        call(#M "_gravity_" SUFFIX, st, in, N, out, N);                                          \
        memcpy(in + N, QD_##S, sizeof(T) * N);                                           \
        memcpy(in + 2 * N, QDD_##S, sizeof(T) * N);                                      \
        st = exodyn_##M##_inverse_dynamics_##S##_(Q_##S, N, QD_##S, N, QDD_##S, N, out, N); \
        call(#M "_inverse_dynamics_" SUFFIX, st, in, 3 * N, out, N);                             \
        memcpy(in + 2 * N, TAU_##S, sizeof(T) * N);                                      \
        st = exodyn_##M##_forward_dynamics_##S##_(Q_##S, N, QD_##S, N, TAU_##S, N, out, N); \
        call(#M "_forward_dynamics_" SUFFIX, st, in, 3 * N, out, N);                             \
    }

/* The functions' scalar suffixes, spelled as the header does. */
#define exodyn_cass5_mass_matrix_F_ exodyn_cass5_mass_matrix_f32
#define exodyn_cass5_gravity_F_ exodyn_cass5_gravity_f32
#define exodyn_cass5_inverse_dynamics_F_ exodyn_cass5_inverse_dynamics_f32
#define exodyn_cass5_forward_dynamics_F_ exodyn_cass5_forward_dynamics_f32
#define exodyn_cass5_mass_matrix_D_ exodyn_cass5_mass_matrix_f64
#define exodyn_cass5_gravity_D_ exodyn_cass5_gravity_f64
#define exodyn_cass5_inverse_dynamics_D_ exodyn_cass5_inverse_dynamics_f64
#define exodyn_cass5_forward_dynamics_D_ exodyn_cass5_forward_dynamics_f64
#define exodyn_cass12_mass_matrix_F_ exodyn_cass12_mass_matrix_f32
#define exodyn_cass12_gravity_F_ exodyn_cass12_gravity_f32
#define exodyn_cass12_inverse_dynamics_F_ exodyn_cass12_inverse_dynamics_f32
#define exodyn_cass12_forward_dynamics_F_ exodyn_cass12_forward_dynamics_f32
#define exodyn_cass12_mass_matrix_D_ exodyn_cass12_mass_matrix_f64
#define exodyn_cass12_gravity_D_ exodyn_cass12_gravity_f64
#define exodyn_cass12_inverse_dynamics_D_ exodyn_cass12_inverse_dynamics_f64
#define exodyn_cass12_forward_dynamics_D_ exodyn_cass12_forward_dynamics_f64

MODEL(cass5, EXODYN_CASS5_DOF, float, F, call_f, "f32")
MODEL(cass5, EXODYN_CASS5_DOF, double, D, call_d, "f64")
MODEL(cass12, EXODYN_CASS12_DOF, float, F, call_f, "f32")
MODEL(cass12, EXODYN_CASS12_DOF, double, D, call_d, "f64")

/* ------------------------------------------------------------------ controllers */

static ExodynBalance balance;
static ExodynAquatic aquatic;
static ExodynPdrama pdrama;

static void run_balance(void)
{
    float tau_max = 13.0f, in[2 * EXODYN_BALANCE_JOINTS] = {0}, tau[EXODYN_BALANCE_JOINTS] = {0};
    unsigned k, i;
    ExodynStatus st = exodyn_balance_init(&balance, tau_max);
    call_f("balance_init", st, &tau_max, 1, tau, 0);
    /* A forward lean returning upright, then a lean large enough to saturate. */
    for (k = 0; k < 20; k++) {
        float s = (k < 10 ? 0.004f : 0.03f) * (float)(10 - (int)(k % 10));
        for (i = 0; i < EXODYN_BALANCE_JOINTS; i++) {
            in[i] = s * Q_F[i] * 10.0f;
            in[EXODYN_BALANCE_JOINTS + i] = -s * QD_F[i];
        }
        st = exodyn_balance_step(&balance, in, EXODYN_BALANCE_JOINTS,
                                 in + EXODYN_BALANCE_JOINTS, EXODYN_BALANCE_JOINTS, tau,
                                 EXODYN_BALANCE_JOINTS);
        call_f("balance_step", st, in, LEN(in), tau, LEN(tau));
    }
}

static void run_aquatic(void)
{
    /* Both legs' sensors: hip, knee, ankle angles (rad), rates (rad/s), contact (N). */
    float in[2 * EXODYN_AQUATIC_LEG_SENSORS] = {0}, u[EXODYN_AQUATIC_COMMANDS] = {0}, x;
    unsigned k, j;
    ExodynStatus st = exodyn_aquatic_init(&aquatic);
    call_f("aquatic_init", st, in, 0, u, 0);
    /* Rising from a chair: flexed, then extending, the feet loaded more and more. */
    for (k = 0; k < 24; k++) {
        float t = (float)k * 0.05f;
        float *left = in, *right = in + EXODYN_AQUATIC_LEG_SENSORS;
        for (j = 0; j < 3; j++) {
            float flexion = (j == 2 ? 0.2f : 1.4f) * (1.0f - t);
            left[j] = flexion;
            right[j] = flexion * 0.9f;
            left[3 + j] = -(j == 2 ? 0.2f : 1.4f);
            right[3 + j] = -(j == 2 ? 0.18f : 1.26f);
        }
        left[6] = 100.0f + 200.0f * t;
        right[6] = 120.0f + 180.0f * t;
        if (k == 8) {
            x = 0.5f;
            st = exodyn_aquatic_set_immersion(&aquatic, x);
            call_f("aquatic_set_immersion", st, &x, 1, u, 0);
        }
        if (k == 16) {
            x = (float)EXODYN_DRAG_PUBLISHED;
            st = exodyn_aquatic_set_drag(&aquatic, EXODYN_DRAG_PUBLISHED);
            call_f("aquatic_set_drag", st, &x, 1, u, 0);
        }
        st = exodyn_aquatic_tick(&aquatic, left, EXODYN_AQUATIC_LEG_SENSORS, right,
                                 EXODYN_AQUATIC_LEG_SENSORS, u, LEN(u));
        call_f("aquatic_tick", st, in, LEN(in), u, LEN(u));
    }
}

static void run_pdrama(void)
{
    float in[EXODYN_PDRAMA_MEASUREMENTS + EXODYN_PDRAMA_INPUTS] = {0};
    float support[EXODYN_PDRAMA_SUPPORT] = {0}, x[EXODYN_PDRAMA_STATES] = {0};
    float *z = in, *u = in + EXODYN_PDRAMA_MEASUREMENTS;
    unsigned k, j;
    ExodynStatus st = exodyn_pdrama_init(&pdrama);
    call_f("pdrama_init", st, in, 0, x, 0);
    /* Standing still with a slowly growing support force and some sensor offsets. */
    for (k = 0; k < 20; k++) {
        float t = (float)k * 0.0005f;
        for (j = 0; j < EXODYN_PDRAMA_MEASUREMENTS; j++) {
            z[j] = 0.01f * (float)((int)j - 4) + t;
        }
        z[4] = 9.81f;
        for (j = 0; j < EXODYN_PDRAMA_INPUTS; j++) {
            u[j] = (j % 3 == 1 ? -300.0f : 5.0f) + 100.0f * t * (float)j;
        }
        st = exodyn_pdrama_step(&pdrama, z, EXODYN_PDRAMA_MEASUREMENTS, u,
                                EXODYN_PDRAMA_INPUTS, support, LEN(support));
        call_f("pdrama_step", st, in, LEN(in), support, LEN(support));
    }
    st = exodyn_pdrama_state(&pdrama, x, LEN(x));
    call_f("pdrama_state", st, in, 0, x, LEN(x));
}

/* ------------------------------------------------------------- supervised loops */

static ExodynBalanceLoop balance_loop;
static ExodynAquaticLoop aquatic_loop;
static ExodynPdramaLoop pdrama_loop;

static void call_loop(const char *name, ExodynStatus st, uint32_t ts, uint32_t valid,
                      const float *in, size_t n_in, const float *out, size_t n_out,
                      uint32_t fault)
{
    printf("loop %s %d %lu %lu %lu", name, (int)st, (unsigned long)ts, (unsigned long)valid,
           (unsigned long)fault);
    values_f("in", in, n_in);
    values_f("out", out, n_out);
    printf("\n");
}

/* Each loop for 30 periods with faults injected: a NaN or infinite channel, a cleared
   valid bit, a repeated or backwards timestamp, a missed period (the watchdog). */
static void run_loops(void)
{
    float ch[EXODYN_PDRAMA_LOOP_CHANNELS] = {0}, cmd[EXODYN_AQUATIC_COMMANDS] = {0};
    uint32_t fault = 0, ts = 0, valid;
    unsigned k, i;
    ExodynStatus st = exodyn_balance_loop_init(&balance_loop);
    call_loop("balance_loop_init", st, 0, 0, ch, 0, cmd, 0, 0);
    for (k = 0; k < 30; k++) {
        valid = EXODYN_ALL_CHANNELS_VALID;
        ts = k == 18 ? ts : 12345u + 1000u * k;
        for (i = 0; i < 5; i++) {
            ch[i] = 0.003f * (float)((int)(k % 7) - 3) * (float)(i + 1);
            ch[5 + i] = 0.05f * (float)((int)(k % 5) - 2) * (float)(i + 1);
        }
        if (k == 10) {
            ch[2] = NAN;
        }
        if (k == 27) {
            valid &= ~(1u << 7);
        }
        if (k == 24) {
            st = exodyn_balance_loop_missed(&balance_loop, cmd, 5, &fault);
            call_loop("balance_loop_missed", st, 0, 0, ch, 0, cmd, 5, fault);
        } else {
            st = exodyn_balance_loop_tick(&balance_loop, ts, ch, EXODYN_BALANCE_LOOP_CHANNELS,
                                          valid, cmd, 5, &fault);
            call_loop("balance_loop_tick", st, ts, valid, ch, EXODYN_BALANCE_LOOP_CHANNELS,
                      cmd, 5, fault);
        }
    }
    st = exodyn_aquatic_loop_init(&aquatic_loop);
    call_loop("aquatic_loop_init", st, 0, 0, ch, 0, cmd, 0, 0);
    for (k = 0; k < 30; k++) {
        float t = (float)k * 0.03f;
        valid = EXODYN_ALL_CHANNELS_VALID;
        ts = 4000000000u + 1000u * k; /* the clock wraps at k = 295 */
        for (i = 0; i < 3; i++) {
            float flexion = (i == 2 ? 0.2f : 1.2f) * (1.0f - t);
            ch[i] = flexion;
            ch[6 + i] = 0.9f * flexion;
            ch[3 + i] = -(i == 2 ? 0.2f : 1.2f);
            ch[9 + i] = -(i == 2 ? 0.18f : 1.08f);
        }
        ch[12] = 100.0f + 200.0f * t;
        ch[13] = 120.0f + 180.0f * t;
        if (k == 12) {
            valid &= ~(1u << 12); /* the left contact sensor drops out */
        }
        if (k == 20) {
            st = exodyn_aquatic_loop_missed(&aquatic_loop, cmd, 6, &fault);
            call_loop("aquatic_loop_missed", st, 0, 0, ch, 0, cmd, 6, fault);
        } else {
            st = exodyn_aquatic_loop_tick(&aquatic_loop, ts, ch, EXODYN_AQUATIC_LOOP_CHANNELS,
                                          valid, cmd, 6, &fault);
            call_loop("aquatic_loop_tick", st, ts, valid, ch, EXODYN_AQUATIC_LOOP_CHANNELS, cmd,
                      6, fault);
        }
    }
    st = exodyn_pdrama_loop_init(&pdrama_loop);
    call_loop("pdrama_loop_init", st, 0, 0, ch, 0, cmd, 0, 0);
    for (k = 0; k < 30; k++) {
        float t = (float)k * 0.0005f;
        valid = EXODYN_ALL_CHANNELS_VALID;
        ts = k == 22 ? ts - 700u : 500u * k;
        for (i = 0; i < 9; i++) {
            ch[i] = 0.01f * (float)((int)i - 4) + t;
        }
        ch[4] = 9.81f;
        for (i = 0; i < 6; i++) {
            ch[9 + i] = (i % 3 == 1 ? -300.0f : 5.0f) + 100.0f * t * (float)i;
        }
        if (k == 15) {
            ch[10] = INFINITY;
        }
        st = exodyn_pdrama_loop_tick(&pdrama_loop, ts, ch, EXODYN_PDRAMA_LOOP_CHANNELS, valid,
                                     cmd, 2, &fault);
        call_loop("pdrama_loop_tick", st, ts, valid, ch, EXODYN_PDRAMA_LOOP_CHANNELS, cmd, 2,
                  fault);
    }
}

/* ------------------------------------------------------------------ error paths */

/* Controllers of their own, so that the sequences above are untouched. */
static ExodynBalance scratch_balance;
static ExodynBalance never_initialised;
static ExodynPdrama never_initialised_pdrama;
static ExodynAquatic scratch_aquatic;
static ExodynPdrama scratch_pdrama;
static ExodynBalanceLoop scratch_balance_loop;
static ExodynAquaticLoop never_initialised_loop;
static union {
    ExodynBalance state;
    unsigned char bytes[sizeof(ExodynBalance) + 8];
} misaligned;

static void errors(void)
{
    float q[EXODYN_CASS12_DOF] = {0}, out[EXODYN_CASS12_DOF * EXODYN_CASS12_DOF] = {0};
    float tau[EXODYN_BALANCE_JOINTS] = {0}, legs[2][EXODYN_AQUATIC_LEG_SENSORS] = {{0}};
    float commands[EXODYN_AQUATIC_COMMANDS] = {0}, z[EXODYN_PDRAMA_MEASUREMENTS] = {0};
    float u[EXODYN_PDRAMA_INPUTS] = {0}, support[EXODYN_PDRAMA_SUPPORT] = {0};
    unsigned i;
    int untouched;
    ExodynStatus st;

    check("version", strlen(exodyn_version()) >= 5, EXODYN_OK);
    check("status_name", strcmp(exodyn_status_name(EXODYN_NOT_FINITE), "EXODYN_NOT_FINITE") == 0,
          EXODYN_OK);
    check("status_name_unknown", strcmp(exodyn_status_name(42), "EXODYN_UNKNOWN") == 0,
          EXODYN_OK);

    /* Models: null pointers and wrong lengths, nothing written. */
    out[0] = 123.0f;
    expect("mass_matrix_null_q", exodyn_cass5_mass_matrix_f32(NULL, 5, out, 25),
           EXODYN_NULL_POINTER);
    expect("mass_matrix_null_out", exodyn_cass5_mass_matrix_f32(q, 5, NULL, 25),
           EXODYN_NULL_POINTER);
    expect("mass_matrix_short_q", exodyn_cass5_mass_matrix_f32(q, 4, out, 25),
           EXODYN_BAD_LENGTH);
    expect("mass_matrix_long_out", exodyn_cass5_mass_matrix_f32(q, 5, out, 26),
           EXODYN_BAD_LENGTH);
    expect("mass_matrix_cass12_as_cass5", exodyn_cass12_mass_matrix_f32(q, 5, out, 25),
           EXODYN_BAD_LENGTH);
    expect("gravity_zero_length", exodyn_cass12_gravity_f32(q, 0, out, 12),
           EXODYN_BAD_LENGTH);
    expect("inverse_dynamics_null_qd",
           exodyn_cass5_inverse_dynamics_f32(q, 5, NULL, 5, q, 5, out, 5),
           EXODYN_NULL_POINTER);
    expect("forward_dynamics_bad_tau_len",
           exodyn_cass5_forward_dynamics_f32(q, 5, q, 5, q, 6, out, 5), EXODYN_BAD_LENGTH);
    check("model_errors_write_nothing", out[0] == 123.0f, EXODYN_OK);
    /* Non-finite input: refused, nothing written. */
    q[1] = NAN;
    expect("gravity_nan", exodyn_cass5_gravity_f32(q, 5, out, 5), EXODYN_NOT_FINITE);
    expect("forward_dynamics_nan",
           exodyn_cass12_forward_dynamics_f32(q, 12, q, 12, q, 12, out, 12),
           EXODYN_NOT_FINITE);
    check("not_finite_writes_nothing", out[0] == 123.0f, EXODYN_OK);
    q[1] = 0.0f;
    /* Finite input, non-finite result (the Coriolis terms of 1e30 rad/s overflow f32):
       refused, nothing written. */
    {
        float fast[EXODYN_CASS5_DOF] = {1e30f, 1e30f, 1e30f, 1e30f, 1e30f};
        expect("inverse_dynamics_overflow",
               exodyn_cass5_inverse_dynamics_f32(q, 5, fast, 5, q, 5, out, 5),
               EXODYN_NOT_FINITE);
        check("overflow_writes_nothing", out[0] == 123.0f, EXODYN_OK);
    }
    /* The output may alias an input: inputs are read first. */
    {
        float g[EXODYN_CASS5_DOF], alias[EXODYN_CASS5_DOF];
        memcpy(alias, Q_F, sizeof(alias));
        st = exodyn_cass5_gravity_f32(Q_F, 5, g, 5);
        expect("gravity", st, EXODYN_OK);
        st = exodyn_cass5_gravity_f32(alias, 5, alias, 5);
        check("gravity_in_place", st == EXODYN_OK && memcmp(g, alias, sizeof(g)) == 0, st);
    }

    /* States: null, never initialised (zeroed static), another controller's state,
     * misaligned. */
    expect("balance_init_null", exodyn_balance_init(NULL, 13.0f), EXODYN_NULL_POINTER);
    expect("balance_step_null_state",
           exodyn_balance_step(NULL, q, 5, q, 5, tau, 5), EXODYN_NULL_POINTER);
    expect("balance_step_uninitialised",
           exodyn_balance_step(&never_initialised, q, 5, q, 5, tau, 5),
           EXODYN_NOT_INITIALISED);
    expect("aquatic_init", exodyn_aquatic_init(&scratch_aquatic), EXODYN_OK);
    expect("balance_step_on_aquatic_state",
           exodyn_balance_step((ExodynBalance *)(void *)&scratch_aquatic, q, 5, q, 5, tau, 5),
           EXODYN_NOT_INITIALISED);
    expect("balance_init_misaligned",
           exodyn_balance_init((ExodynBalance *)(void *)(misaligned.bytes + 4), 13.0f),
           EXODYN_MISALIGNED);
    expect("pdrama_step_uninitialised",
           exodyn_pdrama_step(&never_initialised_pdrama, z, 9, u, 6, support, 2),
           EXODYN_NOT_INITIALISED);

    /* Settings out of range. */
    expect("balance_init_zero_limit", exodyn_balance_init(&scratch_balance, 0.0f),
           EXODYN_BAD_VALUE);
    expect("balance_init_nan_limit", exodyn_balance_init(&scratch_balance, NAN),
           EXODYN_BAD_VALUE);
    expect("balance_step_after_failed_init",
           exodyn_balance_step(&scratch_balance, q, 5, q, 5, tau, 5), EXODYN_NOT_INITIALISED);
    expect("balance_init", exodyn_balance_init(&scratch_balance, 13.0f), EXODYN_OK);
    expect("aquatic_immersion_above_one", exodyn_aquatic_set_immersion(&scratch_aquatic, 1.5f),
           EXODYN_BAD_VALUE);
    expect("aquatic_immersion_nan", exodyn_aquatic_set_immersion(&scratch_aquatic, NAN),
           EXODYN_BAD_VALUE);
    expect("aquatic_unknown_drag", exodyn_aquatic_set_drag(&scratch_aquatic, 7),
           EXODYN_BAD_VALUE);

    /* Steps: wrong lengths; non-finite and out-of-range sensors give the safe output. */
    expect("balance_step_short_qd",
           exodyn_balance_step(&scratch_balance, q, 5, q, 4, tau, 5), EXODYN_BAD_LENGTH);
    expect("balance_step_null_tau",
           exodyn_balance_step(&scratch_balance, q, 5, q, 5, NULL, 5), EXODYN_NULL_POINTER);
    q[2] = INFINITY;
    tau[0] = 1.0f;
    st = exodyn_balance_step(&scratch_balance, q, 5, q, 5, tau, 5);
    untouched = 1;
    for (i = 0; i < EXODYN_BALANCE_JOINTS; i++) {
        untouched = untouched && tau[i] == 0.0f;
    }
    check("balance_step_inf_gives_zero_torque", st == EXODYN_NOT_FINITE && untouched, st);
    q[2] = 0.0f;
    legs[0][0] = 3.0f; /* a hip flexed 172 degrees */
    commands[0] = 1.0f;
    st = exodyn_aquatic_tick(&scratch_aquatic, legs[0], 7, legs[1], 7, commands, 6);
    untouched = 1;
    for (i = 0; i < EXODYN_AQUATIC_COMMANDS; i++) {
        untouched = untouched && commands[i] == 0.0f;
    }
    check("aquatic_angle_out_of_range_gives_zero_commands", st == EXODYN_OUT_OF_RANGE && untouched,
          st);
    legs[0][0] = 0.0f;
    legs[1][6] = NAN;
    expect("aquatic_nan_contact",
           exodyn_aquatic_tick(&scratch_aquatic, legs[0], 7, legs[1], 7, commands, 6),
           EXODYN_NOT_FINITE);
    expect("aquatic_tick_long_commands",
           exodyn_aquatic_tick(&scratch_aquatic, legs[0], 7, legs[1], 7, commands, 7),
           EXODYN_BAD_LENGTH);
    expect("pdrama_init", exodyn_pdrama_init(&scratch_pdrama), EXODYN_OK);
    u[0] = NAN;
    expect("pdrama_nan_load",
           exodyn_pdrama_step(&scratch_pdrama, z, 9, u, 6, support, 2), EXODYN_NOT_FINITE);
    check("pdrama_nan_load_keeps_estimate", support[0] == 0.0f && support[1] == 0.0f,
          EXODYN_OK);
    expect("pdrama_short_z", exodyn_pdrama_step(&scratch_pdrama, z, 8, u, 6, support, 2),
           EXODYN_BAD_LENGTH);
    expect("pdrama_state_short", exodyn_pdrama_state(&scratch_pdrama, support, 2),
           EXODYN_BAD_LENGTH);
    /* Supervised loops: the same checks, in parameter order; nothing written. */
    {
        float ch[EXODYN_PDRAMA_LOOP_CHANNELS] = {0}, cmd[6] = {123.0f};
        uint32_t fault = 77;
        expect("balance_loop_init", exodyn_balance_loop_init(&scratch_balance_loop),
               EXODYN_OK);
        expect("balance_loop_null_state",
               exodyn_balance_loop_tick(NULL, 0, ch, 10, ~0u, cmd, 5, &fault),
               EXODYN_NULL_POINTER);
        expect("aquatic_loop_not_initialised",
               exodyn_aquatic_loop_tick(&never_initialised_loop, 0, ch, 14, ~0u, cmd, 6,
                                        &fault),
               EXODYN_NOT_INITIALISED);
        expect("balance_loop_short_channels",
               exodyn_balance_loop_tick(&scratch_balance_loop, 0, ch, 9, ~0u, cmd, 5, &fault),
               EXODYN_BAD_LENGTH);
        expect("balance_loop_long_commands",
               exodyn_balance_loop_tick(&scratch_balance_loop, 0, ch, 10, ~0u, cmd, 6, &fault),
               EXODYN_BAD_LENGTH);
        expect("balance_loop_null_fault",
               exodyn_balance_loop_tick(&scratch_balance_loop, 0, ch, 10, ~0u, cmd, 5, NULL),
               EXODYN_NULL_POINTER);
        expect("balance_loop_missed_null_fault",
               exodyn_balance_loop_missed(&scratch_balance_loop, cmd, 5, NULL),
               EXODYN_NULL_POINTER);
        check("loop_errors_write_nothing", cmd[0] == 123.0f && fault == 77, EXODYN_OK);
    }
}

int main(void)
{
    printf("version %s\n", exodyn_version());
    model_cass5_F();
    model_cass5_D();
    model_cass12_F();
    model_cass12_D();
    run_balance();
    run_aquatic();
    run_pdrama();
    run_loops();
    errors();
    printf("done %u checks, %u failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
