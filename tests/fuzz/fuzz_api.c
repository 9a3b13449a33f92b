/* libFuzzer target: the public API driven by bytes. The input chooses a rigid body (any
 * doubles: negative, zero, huge, NaN, Inf), a state, a method (or none), a step size, a number
 * of steps and an allocation to fail; it also builds a user-defined system of any dimensions
 * from bytes, and runs the exact Euler top on arbitrary moments and states. Every call must
 * return a status and keep the library's contract:
 *   - a failed step returns a negative status, leaves (t, x, y) bit for bit as they were and
 *     sets a message; a successful step returns a finite state;
 *   - an allocation failure returns CH_ENOMEM and leaks nothing (LeakSanitizer);
 *   - no crash, no sanitizer report, no hang.
 * A violation aborts (__builtin_trap), which libFuzzer reports as a crash. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "chetayev/chetayev.h"

#define REQUIRE(c)                                                                            \
    do {                                                                                      \
        if (!(c))                                                                             \
            __builtin_trap();                                                                 \
    } while (0)

/* ---- the byte reader ------------------------------------------------------------------- */

typedef struct bytes {
    const uint8_t *p;
    size_t n;
} bytes;

static unsigned take_u8(bytes *b)
{
    if (!b->n)
        return 0;
    b->n--;
    return *b->p++;
}

/* A double: most selectors give a value from a table of meaningful magnitudes (so that the
 * fuzzer reaches valid bodies quickly), the last ones take 8 raw bytes (any bit pattern). */
static double take_double(bytes *b)
{
    static const double table[] = {0.0,   1.0,    2.0,    3.0,    0.5,     -1.0,   1e-9,
                                   1e-4,  1e4,    1e10,   1e-300, 1e300,   0.01,   0.1,
                                   5.0,   20.0,   50.0,   1.5,    2.5,     0.001,  -0.5,
                                   1e-12, 1e-16,  0.9999, 1.0001, 0.3,     9.81,   100.0,
                                   3.14159265358979,      1.0000000001,    2.999999997};
    const unsigned ntab = sizeof table / sizeof table[0];
    unsigned sel = take_u8(b);
    if (sel < 4 * ntab)
        return table[sel % ntab] * (sel / ntab % 2 ? -1.0 : 1.0) *
               (sel / ntab >= 2 ? 0.75 : 1.0);
    uint64_t u = 0;
    for (int i = 0; i < 8; i++)
        u = u << 8 | take_u8(b);
    double v;
    memcpy(&v, &u, sizeof v);
    return v;
}

/* ---- an allocator that fails the k-th allocation and counts live blocks ------------------- */

typedef struct counting {
    long fail_at, calls, live;
} counting;

static void *fail_alloc(void *ctx, size_t size)
{
    counting *c = ctx;
    if (c->calls++ == c->fail_at)
        return NULL;
    void *p = malloc(size);
    if (p)
        c->live++;
    return p;
}

static void fail_release(void *ctx, void *p)
{
    counting *c = ctx;
    c->live--;
    free(p);
}

/* ---- stepping with the contract checked ------------------------------------------------- */

static int is_status(int st) { return st <= 0 && st >= CH_ECHECK; }

static void step_checked(ch_stepper *s, const ch_system *sys, double h, int nsteps, double *t,
                         double *x, double *y)
{
    const int n = sys->n, k = sys->k;
    double xb[CH_MAX_N], yb[CH_MAX_K];
    for (int i = 0; i < nsteps; i++) {
        double tb = *t;
        memcpy(xb, x, sizeof(double) * n);
        memcpy(yb, y, sizeof(double) * k);
        ch_status st = ch_step(s, t, h, x, y);
        REQUIRE(is_status(st));
        if (st) {
            REQUIRE(memcmp(&tb, t, sizeof tb) == 0);
            REQUIRE(memcmp(xb, x, sizeof(double) * n) == 0);
            REQUIRE(memcmp(yb, y, sizeof(double) * k) == 0);
            REQUIRE(ch_stepper_message(s)[0] != '\0');
            return;
        }
        for (int j = 0; j < n; j++)
            REQUIRE(isfinite(x[j]));
        for (int j = 0; j < k; j++)
            REQUIRE(isfinite(y[j]));
    }
}

static int stop_after(void *ctx, double t, const double *x, const double *y)
{
    (void)t;
    (void)x;
    (void)y;
    int *left = ctx;
    return --*left <= 0;
}

/* Steps, integrates and evaluates method m on sys from (x, y). */
static void exercise(const ch_method *m, const ch_system *sys, bytes *b, double *x, double *y)
{
    ch_stepper *s = NULL;
    ch_error err = {0, ""};
    ch_status st = ch_stepper_create(m, sys, &s, &err);
    REQUIRE(is_status(st));
    if (st) {
        REQUIRE(s == NULL && err.message[0] != '\0');
        return;
    }
    double h = take_double(b);
    int nsteps = (int)(take_u8(b) % 24);
    double t = take_double(b);
    step_checked(s, sys, h, nsteps, &t, x, y);
    /* the driver, stopped by its observer after a few calls */
    int left = 1 + (int)(take_u8(b) % 8);
    ch_observer obs = {stop_after, &left, 1 + (long)(take_u8(b) % 4)};
    double t1 = t + (double)(take_u8(b) % 64) * h;
    st = ch_integrate(s, &t, t1, h, x, y, take_u8(b) % 2 ? &obs : NULL);
    REQUIRE(is_status(st));
    REQUIRE(st != CH_OK || t == t1 || left <= 0);
    ch_stepper_reset(s);
    const ch_counters *c = ch_stepper_counters(s);
    REQUIRE(c && c->steps == 0);
    REQUIRE(ch_stepper_method(s) == m && ch_stepper_system(s) == sys);
    ch_stepper_destroy(s);
}

/* ---- a user-defined system from bytes ----------------------------------------------------- */

typedef struct user_sys {
    int n, k;
    double F[CH_MAX_N * CH_MAX_K];
    double c[CH_MAX_K * CH_MAX_K * CH_MAX_K];
    double a[CH_MAX_N];
    double I[CH_MAX_K * CH_MAX_K], Iinv[CH_MAX_K * CH_MAX_K];
    ch_mechanical mech;
    ch_piece_set pieces;
} user_sys;

static int user_operators(void *ctx, double t, const double *x, double *F, double *F0)
{
    (void)t;
    (void)x;
    (void)F0;
    user_sys *u = ctx;
    memcpy(F, u->F, sizeof(double) * (size_t)u->n * (size_t)u->k);
    return 0;
}

/* H = 1/2 |y|^2 + a . x: eta = y, X_s H = sum_i F_is a_i. */
static int user_hamiltonian(void *ctx, double t, const double *x, const double *y, double *H,
                            double *eta, double *XH)
{
    (void)t;
    user_sys *u = ctx;
    double h = 0.0;
    for (int s = 0; s < u->k; s++) {
        eta[s] = y[s];
        h += 0.5 * y[s] * y[s];
        XH[s] = 0.0;
        for (int i = 0; i < u->n; i++)
            XH[s] += u->F[i * u->k + s] * u->a[i];
    }
    for (int i = 0; i < u->n; i++)
        h += u->a[i] * x[i];
    *H = h;
    return 0;
}

/* The flow of sum xi_s X_s for constant operators: a translation by F xi. */
static int user_exp_action(void *ctx, const double *xi, const double *x, double *x_out)
{
    user_sys *u = ctx;
    double v[CH_MAX_N];
    for (int i = 0; i < u->n; i++) {
        v[i] = x[i];
        for (int s = 0; s < u->k; s++)
            v[i] += u->F[i * u->k + s] * xi[s];
    }
    memcpy(x_out, v, sizeof(double) * (size_t)u->n);
    return 0;
}

/* V = a . x, X_s V = sum_i F_is a_i. */
static int user_potential(void *ctx, double t, const double *x, double *V, double *XV)
{
    (void)t;
    user_sys *u = ctx;
    double v = 0.0;
    for (int i = 0; i < u->n; i++)
        v += u->a[i] * x[i];
    for (int s = 0; s < u->k; s++) {
        XV[s] = 0.0;
        for (int i = 0; i < u->n; i++)
            XV[s] += u->F[i * u->k + s] * u->a[i];
    }
    *V = v;
    return 0;
}

static void user_system(bytes *b)
{
    user_sys *u = calloc(1, sizeof *u);
    if (!u)
        return;
    /* dimensions one past the limits on purpose */
    u->n = (int)(take_u8(b) % (CH_MAX_N + 2));
    u->k = (int)(take_u8(b) % (CH_MAX_K + 2));
    ch_system sys;
    memset(&sys, 0, sizeof sys);
    sys.name = "fuzzed system";
    sys.n = u->n;
    sys.k = u->k;
    sys.ctx = u;
    unsigned pick = take_u8(b);
    sys.operators = pick & 1 ? user_operators : NULL;
    sys.hamiltonian = pick & 2 ? user_hamiltonian : NULL;
    sys.structure_constants = pick & 4 ? u->c : NULL;
    const int n = u->n > CH_MAX_N ? CH_MAX_N : u->n, k = u->k > CH_MAX_K ? CH_MAX_K : u->k;
    for (int i = 0; i < n * k; i++)
        u->F[i] = take_double(b);
    for (int i = 0; i < k * k * k && b->n; i++)
        u->c[take_u8(b) % (k * k * k ? k * k * k : 1)] = take_double(b);
    for (int i = 0; i < n; i++)
        u->a[i] = take_double(b);
    if (pick & 8)
        sys.exp_action = user_exp_action;
    if (pick & 16) {
        /* H = 1/2 |y|^2 + V: the identity inertia, or a byte-chosen diagonal */
        for (int s = 0; s < k; s++) {
            double d = pick & 32 ? take_double(b) : 1.0;
            u->I[s * k + s] = d;
            u->Iinv[s * k + s] = 1.0 / d;
        }
        u->mech.inertia = u->I;
        u->mech.inverse_inertia = u->Iinv;
        u->mech.potential = user_potential;
        sys.mechanical = &u->mech;
    }
    ch_error err = {0, ""};
    if (pick & 64)
        REQUIRE(is_status(ch_piece_set_attach(&u->pieces, &sys, &err)));
    ch_status st = ch_system_validate(&sys, &err);
    REQUIRE(is_status(st));
    if (st == CH_OK) {
        double x[CH_MAX_N], y[CH_MAX_K], dx[CH_MAX_N], dy[CH_MAX_K];
        for (int i = 0; i < n; i++)
            x[i] = take_double(b);
        for (int s = 0; s < k; s++)
            y[s] = take_double(b);
        REQUIRE(is_status(ch_system_rhs(&sys, 0.0, x, y, dx, dy)));
        double bracket;
        REQUIRE(is_status(ch_poisson_bracket(&sys, 0.0, x, y, u->a, y, x, y, &bracket)));
        const ch_method *m = ch_method_at((int)(take_u8(b) % (unsigned)ch_method_count()));
        exercise(m, &sys, b, x, y);
    }
    free(u);
}

/* ---- the entry point ------------------------------------------------------------------------ */

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    bytes b = {data, size};
    counting cnt = {-1, 0, 0};
    unsigned mode = take_u8(&b);
    if (mode & 0x80) {
        /* fail one allocation of this input, chosen by the next byte */
        cnt.fail_at = (long)take_u8(&b) % 32;
        ch_allocator a = {fail_alloc, fail_release, &cnt};
        ch_set_allocator(&a);
    }
    if (mode & 0x40) {
        user_system(&b);
    } else {
        ch_rigid_body_params p;
        memset(&p, 0, sizeof p);
        for (int i = 0; i < 3; i++)
            p.inertia[i] = take_double(&b);
        p.mass = take_double(&b);
        for (int i = 0; i < 3; i++)
            p.center_of_mass[i] = take_double(&b);
        unsigned flags = take_u8(&b);
        p.gravity = flags & 1;
        p.allow_nonphysical_inertia = (flags >> 1) & 1;
        p.g = take_double(&b);
        ch_rigid_body *rb = malloc(sizeof *rb);
        if (rb) {
            ch_error err = {0, ""};
            ch_status st = ch_rigid_body_init(rb, &p, &err);
            REQUIRE(is_status(st));
            if (st == CH_OK) {
                double q[4], w[3], x[4], y[3];
                for (int i = 0; i < 4; i++)
                    q[i] = take_double(&b);
                for (int i = 0; i < 3; i++)
                    w[i] = take_double(&b);
                if (flags & 4) {
                    /* a unit attitude, so that stepping is reached */
                    double n = sqrt(ch_quat_norm2(q));
                    if (isfinite(n) && n > 0)
                        for (int i = 0; i < 4; i++)
                            q[i] /= n;
                }
                st = ch_rigid_body_state(rb, q, w, x, y, &err);
                REQUIRE(is_status(st));
                if (st == CH_OK) {
                    double inv[CH_RB_MAX_INVARIANTS];
                    REQUIRE(ch_system_invariants(&rb->system, 0.0, x, y, inv) == CH_OK);
                    REQUIRE(is_status(ch_state_validate(&rb->system, x, y, 1e-12, &err)));
                    if (flags & 8) {
                        ch_check_report rep;
                        REQUIRE(is_status(ch_system_check(&rb->system, 0.0, x, y, &rep, &err)));
                    }
                    unsigned mi = take_u8(&b) % (unsigned)(ch_method_count() + 1);
                    const ch_method *m = ch_method_at((int)mi);
                    if (m) {
                        st = ch_method_supports(m, &rb->system, &err);
                        REQUIRE(is_status(st));
                        exercise(m, &rb->system, &b, x, y);
                    } else {
                        ch_stepper *s = NULL;
                        REQUIRE(ch_stepper_create(NULL, &rb->system, &s, &err) == CH_ENULL);
                        REQUIRE(ch_stepper_create_by_name("no such method", &rb->system, &s,
                                                          &err) == CH_ENOMETHOD);
                    }
                }
            }
            free(rb);
        }
        /* the exact Euler top on the same (unvalidated) moments and a byte-chosen state */
        double y0[3], yt[3], lam[4], tt = take_double(&b);
        for (int i = 0; i < 3; i++)
            y0[i] = take_double(&b);
        for (int i = 0; i < 4; i++)
            lam[i] = take_double(&b);
        REQUIRE(is_status(ch_euler_top_momenta(p.inertia, y0, tt, yt)));
        REQUIRE(is_status(ch_euler_top_flow(p.inertia, tt, lam, y0)));
    }
    ch_set_allocator(NULL);
    /* an allocation failure returned CH_ENOMEM somewhere and nothing stayed allocated */
    REQUIRE(cnt.live == 0);
    /* status strings exist for every code and beyond */
    REQUIRE(ch_status_string((int)(int8_t)take_u8(&b)) != NULL);
    char buf[8];
    REQUIRE(ch_method_flags_string(take_u8(&b), buf, take_u8(&b) % sizeof buf) != NULL);
    return 0;
}
