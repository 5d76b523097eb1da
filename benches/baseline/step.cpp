// A plain C++ implementation of one closed-loop step of a quadrotor, the yardstick of
// the Rust step kernel (src/kernel/). Built only with the `cpp-baseline` cargo
// feature (build.rs), with g++ -O3 -march=native; see docs/performance.md.
//
// The configuration is the benches' one: the reference model (attitude quaternion,
// quadratic drag on the body-frame velocity, gyroscopic term, instantaneous motors so
// no reaction torque), any rotor layout through its effectiveness matrix B and mixer
// matrix B+, the motor limits (Omega^2 clipped to [w_min, w_max]), the energy state,
// and the Euler-axis PID with the derivative on the measured body rate, sampled every
// step (zero-order hold) with a constant collective; RK4.
//
// "Plain" means written as a C++ programmer would write it from the equations: the
// state derivative of the textbook formulation (world-frame velocity, R^T v for the
// drag, R F back), the classic RK4 update, the quaternion normalised after the step,
// the products and sums as written (GCC contracts a*b+c into fused multiply-adds at
// -O3 -march=native). 1/m and 1/I are computed once (a product instead of a
// division), and with a held command and instantaneous motors the rotor speeds are
// computed once per step (they are the step's input).
//
// "Equal work" means it does what the kernel does, no less: the Euler angles of the
// controller sample from a branch-free polynomial atan2 (asin as an atan2), the
// kernel's method, instead of libm's atan2 and asin (whose calls cost more than the
// rest of the sample); the mixer, the wrench and Omega_r as dense 4 x 4 and 4-vector
// products of runtime data, whatever zeros the frame's matrices hold; the clamp that
// keeps a NaN, the signed square root, Omega |Omega| and |Omega|^3; the guarded
// normalisation. For one vehicle the three atan2 and the four square roots each run
// in the lanes of one 4-wide vector, as the kernel's single-vehicle path runs them.
//
// The batches fly W vehicles at once as GCC vector extensions (a struct of W-wide
// vectors, one per state component): W = 4 (AVX2) and W = 8 (AVX-512), with the same
// functions lane by lane; sqrt is the vector instruction.

// GCC 12 warns inside its own AVX-512 headers (`_mm512_undefined_pd`).
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <cmath>
#include <cstddef>
#include <immintrin.h>

// Every function of the step inlined into the loop over blocks, as the kernel's are
// (`#[inline(always)]`): GCC would otherwise call the derivative four times a step
// with its state returned through memory.
#define QS_INLINE inline __attribute__((always_inline))

extern "C" {

// The vehicle and its controller. Must match `CppParams` in src/kernel/baseline.rs.
struct QsParams {
    double inv_mass;
    double gravity;
    double inertia[3];
    double inv_inertia[3];
    double jr;
    double kh;
    double kd[3];
    double b[4][4];    // effectiveness matrix B by rows
    double m[4][4];    // mixer matrix B+ by rows
    double spin[4];    // spin signs s_i
    double w_min;      // Omega_min^2
    double w_max;      // Omega_max^2
    double gains[3][3];  // (kp, ki, kd) of roll, pitch, yaw
    double setpoint[3];
    double trim_u1;
    double ts;         // sample period, s
};

// One vehicle. Must match `CppQuad` in src/kernel/baseline.rs.
struct QsQuad {
    double r[3];  // position, world, m
    double v[3];  // velocity, world, m/s
    double q[4];  // attitude quaternion (w, x, y, z), body to world
    double w[3];  // body rates, rad/s
    double e;     // energy, J
    double i[3];  // PID integrals
    double u[4];  // held command (u1, u2, u3, u4)
    double om[4]; // rotor speeds of the last step, rad/s
};

}  // extern "C"

namespace {

const double PI = 3.14159265358979323846;

// ---------------------------------------------------------------------------------
// The number type: double, or a GCC vector of W doubles.

typedef double v4d __attribute__((vector_size(32)));
typedef double v8d __attribute__((vector_size(64)));

}  // namespace

namespace {

template <class T>
inline T splat(double s) {
    return T() + s;
}

// Lane-wise IEEE operations on double and on the vectors: square root, minimum,
// maximum, floor, absolute value, copysign and the two selections the polynomial
// atan2 needs (lane-wise blends: `c ? x : y` with a vector condition picks per lane).
typedef long long v4i __attribute__((vector_size(32)));
typedef long long v8i __attribute__((vector_size(64)));
const long long SIGN_BIT = (long long)0x8000000000000000ULL;

inline double vsqrt(double x) { return std::sqrt(x); }
inline double vmin(double a, double b) { return a < b ? a : b; }
inline double vmax(double a, double b) { return a > b ? a : b; }
inline double vfloor(double a) { return std::floor(a); }
inline double vabs(double a) { return std::fabs(a); }
inline double vcopysign(double m, double s) { return std::copysign(m, s); }
inline double if_gt(double a, double b, double x, double y) { return a > b ? x : y; }
inline double if_eq(double a, double b, double x, double y) { return a == b ? x : y; }

inline v4d vsqrt(v4d x) { return (v4d)_mm256_sqrt_pd((__m256d)x); }
inline v4d vmin(v4d a, v4d b) { return a < b ? a : b; }
inline v4d vmax(v4d a, v4d b) { return a > b ? a : b; }
inline v4d vfloor(v4d a) { return (v4d)_mm256_floor_pd((__m256d)a); }
inline v4d vabs(v4d a) { return (v4d)((v4i)a & ~SIGN_BIT); }
inline v4d vcopysign(v4d m, v4d s) { return (v4d)(((v4i)m & ~SIGN_BIT) | ((v4i)s & SIGN_BIT)); }
inline v4d if_gt(v4d a, v4d b, v4d x, v4d y) { return a > b ? x : y; }
inline v4d if_eq(v4d a, v4d b, v4d x, v4d y) { return a == b ? x : y; }

#ifdef __AVX512F__
inline v8d vsqrt(v8d x) { return (v8d)_mm512_sqrt_pd((__m512d)x); }
inline v8d vfloor(v8d a) {
    return (v8d)_mm512_roundscale_pd((__m512d)a, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
}
#else
// Without AVX-512 the 8-wide vector is two 4-wide halves.
inline v8d join(v4d a, v4d b) { return v8d{a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3]}; }
inline v4d lo(v8d a) { return v4d{a[0], a[1], a[2], a[3]}; }
inline v4d hi(v8d a) { return v4d{a[4], a[5], a[6], a[7]}; }
inline v8d vsqrt(v8d x) { return join(vsqrt(lo(x)), vsqrt(hi(x))); }
inline v8d vfloor(v8d a) { return join(vfloor(lo(a)), vfloor(hi(a))); }
#endif
inline v8d vmin(v8d a, v8d b) { return a < b ? a : b; }
inline v8d vmax(v8d a, v8d b) { return a > b ? a : b; }
inline v8d vabs(v8d a) { return (v8d)((v8i)a & ~SIGN_BIT); }
inline v8d vcopysign(v8d m, v8d s) { return (v8d)(((v8i)m & ~SIGN_BIT) | ((v8i)s & SIGN_BIT)); }
inline v8d if_gt(v8d a, v8d b, v8d x, v8d y) { return a > b ? x : y; }
inline v8d if_eq(v8d a, v8d b, v8d x, v8d y) { return a == b ? x : y; }

// ---------------------------------------------------------------------------------
// atan2 and asin without branches, so that they vectorise: the kernel's functions
// (src/kernel/lane.rs), written here from the same published method. The argument is
// reduced to |t| <= 0.66 by choosing (by selection, one division) between |y|/|x|,
// (|y| - |x|)/(|y| + |x|) (an offset of pi/4) and -|x|/|y| (an offset of pi/2); then
// Cephes' rational approximation atan t = t + t z P(z)/Q(z), z = t^2, with P and Q of
// degree 4 and 5; the quadrant from the signs of x and y. About 1 ulp.

const double ATAN_P0 = -8.750608600031904122785e-01;
const double ATAN_P1 = -1.615753718733365076637e+01;
const double ATAN_P2 = -7.500855792314704667340e+01;
const double ATAN_P3 = -1.228866684490136173410e+02;
const double ATAN_P4 = -6.485021904942025371773e+01;
const double ATAN_Q0 = 2.485846490142306297962e+01;
const double ATAN_Q1 = 1.650270098316988542046e+02;
const double ATAN_Q2 = 4.328810604912902668951e+02;
const double ATAN_Q3 = 4.853903996359136964868e+02;
const double ATAN_Q4 = 1.945506571482613964425e+02;
const double TAN_3PI_8 = 2.414213562373095;
const double PI_2_LOW = 6.123233995736765886130e-17;  // pi/2 - (double)(pi/2)

template <class T>
QS_INLINE T atan2p(T y, T x) {
    const T zero = splat<T>(0.0);
    T ax = vabs(x), ay = vabs(y);
    T steep = ax * TAN_3PI_8;  // |y| > |x| tan(3 pi/8): the angle is above 3 pi/8
    T half = ax * 0.66;        // |y| > 0.66 |x|: the angle is above atan 0.66
    T num = if_gt(ay, steep, -ax, if_gt(ay, half, ay - ax, ay));
    T den = if_gt(ay, steep, ay, if_gt(ay, half, ay + ax, ax));
    T offset = if_gt(ay, steep, splat<T>(PI / 2), if_gt(ay, half, splat<T>(PI / 4), zero));
    T low = if_gt(ay, steep, splat<T>(PI_2_LOW), if_gt(ay, half, splat<T>(0.5 * PI_2_LOW), zero));
    T t = if_eq(ay, zero, zero, num / den);
    T z = t * t;
    T pz = (((ATAN_P0 * z + ATAN_P1) * z + ATAN_P2) * z + ATAN_P3) * z + ATAN_P4;
    T qz = ((((z + ATAN_Q0) * z + ATAN_Q1) * z + ATAN_Q2) * z + ATAN_Q3) * z + ATAN_Q4;
    T a = (offset + (t * (z * pz / qz) + t)) + low;
    a = if_gt(zero, x, PI - a, a);  // x < 0: the left half-plane
    return vcopysign(a, y);
}

// asin s = atan2(s, sqrt((1 - s)(1 + s))) for s in [-1, 1].
template <class T>
QS_INLINE T sqrt_one_minus_square(T s) {
    return vsqrt((1.0 - s) * (1.0 + s));
}

// The three atan2 of the Euler angles, and the four square roots of the rotor speeds.
// A block computes them lane by lane; one vehicle puts them in the lanes of one 4-wide
// vector instead, as the kernel's single-vehicle path does.
template <class T>
QS_INLINE void atan2_3(const T y[3], const T x[3], T out[3]) {
    for (int k = 0; k < 3; k++) out[k] = atan2p(y[k], x[k]);
}

QS_INLINE void atan2_3(const double y[3], const double x[3], double out[3]) {
    v4d a = atan2p(v4d{y[0], y[1], y[2], 0.0}, v4d{x[0], x[1], x[2], 1.0});
    for (int k = 0; k < 3; k++) out[k] = a[k];
}

template <class T>
QS_INLINE void sqrt_4(const T in[4], T out[4]) {
    for (int k = 0; k < 4; k++) out[k] = vsqrt(in[k]);
}

QS_INLINE void sqrt_4(const double in[4], double out[4]) {
    v4d r = vsqrt(v4d{in[0], in[1], in[2], in[3]});
    for (int k = 0; k < 4; k++) out[k] = r[k];
}

// ---------------------------------------------------------------------------------
// The model, generic over the number type T.

template <class T>
struct State {
    T r[3], v[3], q[4], w[3], e;
};

// What the rotors deliver over the step.
template <class T>
struct Rotors {
    T thrust;    // u1, N
    T moment[3]; // u2, u3, u4, N m
    T omega_r;   // residual rotor speed
    T power;     // shaft power, W
};

template <class T>
QS_INLINE void rotation(const T q[4], T R[3][3]) {
    T w = q[0], x = q[1], y = q[2], z = q[3];
    R[0][0] = 1.0 - 2.0 * (y * y + z * z);
    R[0][1] = 2.0 * (x * y - w * z);
    R[0][2] = 2.0 * (x * z + w * y);
    R[1][0] = 2.0 * (x * y + w * z);
    R[1][1] = 1.0 - 2.0 * (x * x + z * z);
    R[1][2] = 2.0 * (y * z - w * x);
    R[2][0] = 2.0 * (x * z - w * y);
    R[2][1] = 2.0 * (y * z + w * x);
    R[2][2] = 1.0 - 2.0 * (x * x + y * y);
}

template <class T>
QS_INLINE State<T> derivative(const QsParams& p, const State<T>& s, const Rotors<T>& rot) {
    State<T> d;
    T R[3][3];
    rotation(s.q, R);
    // Quadratic drag on the body-frame velocity.
    T vb[3];
    for (int k = 0; k < 3; k++) vb[k] = R[0][k] * s.v[0] + R[1][k] * s.v[1] + R[2][k] * s.v[2];
    T speed = vsqrt(vb[0] * vb[0] + vb[1] * vb[1] + vb[2] * vb[2]);
    T fb[3];
    for (int k = 0; k < 3; k++) fb[k] = -p.kd[k] * vb[k] * speed;
    fb[2] = fb[2] + rot.thrust;
    for (int k = 0; k < 3; k++) {
        T f = R[k][0] * fb[0] + R[k][1] * fb[1] + R[k][2] * fb[2];
        d.v[k] = f * p.inv_mass;
        d.r[k] = s.v[k];
    }
    d.v[2] = d.v[2] - p.gravity;
    // Euler's equations with the gyroscopic moment.
    T pp = s.w[0], qq = s.w[1], rr = s.w[2];
    T jx = p.inertia[0] * pp, jy = p.inertia[1] * qq, jz = p.inertia[2] * rr;
    T g = p.jr * rot.omega_r;
    T mx = rot.moment[0] - (qq * jz - rr * jy) - g * qq;
    T my = rot.moment[1] - (rr * jx - pp * jz) + g * pp;
    T mz = rot.moment[2] - (pp * jy - qq * jx);
    d.w[0] = mx * p.inv_inertia[0];
    d.w[1] = my * p.inv_inertia[1];
    d.w[2] = mz * p.inv_inertia[2];
    // q' = q (x) (0, w) / 2.
    T qw = s.q[0], qx = s.q[1], qy = s.q[2], qz = s.q[3];
    d.q[0] = 0.5 * (-qx * pp - qy * qq - qz * rr);
    d.q[1] = 0.5 * (qw * pp + qy * rr - qz * qq);
    d.q[2] = 0.5 * (qw * qq - qx * rr + qz * pp);
    d.q[3] = 0.5 * (qw * rr + qx * qq - qy * pp);
    d.e = rot.power;
    return d;
}

template <class T>
QS_INLINE State<T> add(const State<T>& s, double a, const State<T>& d) {
    State<T> o;
    for (int k = 0; k < 3; k++) {
        o.r[k] = s.r[k] + a * d.r[k];
        o.v[k] = s.v[k] + a * d.v[k];
        o.w[k] = s.w[k] + a * d.w[k];
    }
    for (int k = 0; k < 4; k++) o.q[k] = s.q[k] + a * d.q[k];
    o.e = s.e + a * d.e;
    return o;
}

// Rotor speeds of the held command, and what they deliver: Omega^2 = B+ u clipped to
// the limits (a NaN command stays NaN, as the kernel's clamp keeps it for the
// divergence check), Omega = sign * sqrt|Omega^2|, the wrench B (Omega |Omega|),
// Omega_r = s . Omega and the power kh sum |Omega|^3, every product of the dense 4 x 4
// matrices computed from the runtime data whatever zeros they hold (as the kernel
// does for any rotor layout).
template <class T>
QS_INLINE Rotors<T> mix(const QsParams& p, const T u[4], T om[4]) {
    Rotors<T> rot;
    T w2[4], mag[4];
    for (int i = 0; i < 4; i++) {
        T w = p.m[i][0] * u[0] + p.m[i][1] * u[1] + p.m[i][2] * u[2] + p.m[i][3] * u[3];
        T clipped = vmin(vmax(w, splat<T>(p.w_min)), splat<T>(p.w_max));
        w2[i] = if_eq(w, w, clipped, w);
        mag[i] = vabs(w2[i]);
    }
    sqrt_4(mag, om);
    T sq[4], cube[4];
    for (int i = 0; i < 4; i++) {
        om[i] = vcopysign(om[i], w2[i]);
        T a = vabs(om[i]);
        sq[i] = om[i] * a;
        cube[i] = a * a * a;
    }
    T f[4];
    for (int k = 0; k < 4; k++)
        f[k] = p.b[k][0] * sq[0] + p.b[k][1] * sq[1] + p.b[k][2] * sq[2] + p.b[k][3] * sq[3];
    rot.thrust = f[0];
    rot.moment[0] = f[1];
    rot.moment[1] = f[2];
    rot.moment[2] = f[3];
    rot.omega_r = p.spin[0] * om[0] + p.spin[1] * om[1] + p.spin[2] * om[2] + p.spin[3] * om[3];
    rot.power = p.kh * (cube[0] + cube[1] + cube[2] + cube[3]);
    return rot;
}

// One RK4 step with the held command, the quaternion normalised, then the controller
// sample: Euler angles from the quaternion, PID on measurement, new held command.
template <class T>
QS_INLINE void step(const QsParams& p, State<T>& s, T integral[3], T u[4], T om[4], double h) {
    Rotors<T> rot = mix(p, u, om);
    State<T> k1 = derivative(p, s, rot);
    State<T> k2 = derivative(p, add(s, h / 2, k1), rot);
    State<T> k3 = derivative(p, add(s, h / 2, k2), rot);
    State<T> k4 = derivative(p, add(s, h, k3), rot);
    State<T> n;
    for (int k = 0; k < 3; k++) {
        n.r[k] = s.r[k] + h / 6 * (k1.r[k] + 2.0 * k2.r[k] + 2.0 * k3.r[k] + k4.r[k]);
        n.v[k] = s.v[k] + h / 6 * (k1.v[k] + 2.0 * k2.v[k] + 2.0 * k3.v[k] + k4.v[k]);
        n.w[k] = s.w[k] + h / 6 * (k1.w[k] + 2.0 * k2.w[k] + 2.0 * k3.w[k] + k4.w[k]);
    }
    for (int k = 0; k < 4; k++)
        n.q[k] = s.q[k] + h / 6 * (k1.q[k] + 2.0 * k2.q[k] + 2.0 * k3.q[k] + k4.q[k]);
    n.e = s.e + h / 6 * (k1.e + 2.0 * k2.e + 2.0 * k3.e + k4.e);
    T norm = vsqrt(n.q[0] * n.q[0] + n.q[1] * n.q[1] + n.q[2] * n.q[2] + n.q[3] * n.q[3]);
    // The guard of the normalisation: a norm that is 0, infinite or NaN leaves q as it is.
    norm = if_gt(norm, splat<T>(0.0), if_gt(splat<T>(HUGE_VAL), norm, norm, splat<T>(1.0)),
                 splat<T>(1.0));
    T inv = 1.0 / norm;
    for (int k = 0; k < 4; k++) n.q[k] = n.q[k] * inv;
    s = n;
    // The controller sample.
    T w = s.q[0], x = s.q[1], y = s.q[2], z = s.q[3];
    T sp = 2.0 * (w * y - z * x);
    sp = vmin(vmax(sp, splat<T>(-1.0)), splat<T>(1.0));
    // Roll, pitch (asin sp as an atan2) and yaw, the three atan2 at once.
    T ys[3] = {2.0 * (w * x + y * z), sp, 2.0 * (w * z + x * y)};
    T xs[3] = {1.0 - 2.0 * (x * x + y * y), sqrt_one_minus_square(sp), 1.0 - 2.0 * (y * y + z * z)};
    T euler[3];
    atan2_3(ys, xs, euler);
    u[0] = splat<T>(p.trim_u1);
    for (int k = 0; k < 3; k++) {
        T e = p.setpoint[k] - euler[k];
        if (k == 2) e = e - 2.0 * PI * vfloor((e + PI) * (1.0 / (2.0 * PI)));
        u[k + 1] = p.gains[k][0] * e + p.gains[k][1] * integral[k] - p.gains[k][2] * s.w[k];
        integral[k] = integral[k] + e * p.ts;
    }
}

// A block of W vehicles: one vector per state component. Must match the layout the
// Rust side allocates (src/kernel/baseline.rs).
template <class V>
struct Block {
    V r[3], v[3], q[4], w[3], e, i[3], u[4], om[4];
};

template <class V>
void step_blocks(const QsParams& p, Block<V>* blocks, size_t n, double h) {
    for (size_t b = 0; b < n; b++) {
        Block<V>& k = blocks[b];
        State<V> s;
        for (int j = 0; j < 3; j++) {
            s.r[j] = k.r[j];
            s.v[j] = k.v[j];
            s.w[j] = k.w[j];
        }
        for (int j = 0; j < 4; j++) s.q[j] = k.q[j];
        s.e = k.e;
        step(p, s, k.i, k.u, k.om, h);
        for (int j = 0; j < 3; j++) {
            k.r[j] = s.r[j];
            k.v[j] = s.v[j];
            k.w[j] = s.w[j];
        }
        for (int j = 0; j < 4; j++) k.q[j] = s.q[j];
        k.e = s.e;
    }
}

}  // namespace

extern "C" {

// One step and sample of one vehicle.
void qs_cpp_step(const QsParams* p, QsQuad* x, double h) {
    State<double> s;
    for (int j = 0; j < 3; j++) {
        s.r[j] = x->r[j];
        s.v[j] = x->v[j];
        s.w[j] = x->w[j];
    }
    for (int j = 0; j < 4; j++) s.q[j] = x->q[j];
    s.e = x->e;
    step(*p, s, x->i, x->u, x->om, h);
    for (int j = 0; j < 3; j++) {
        x->r[j] = s.r[j];
        x->v[j] = s.v[j];
        x->w[j] = s.w[j];
    }
    for (int j = 0; j < 4; j++) x->q[j] = s.q[j];
    x->e = s.e;
}

// One step and sample of `n` blocks of 4 vehicles (`blocks`: 32-byte aligned).
void qs_cpp_step4(const QsParams* p, double* blocks, size_t n, double h) {
    step_blocks(*p, reinterpret_cast<Block<v4d>*>(blocks), n, h);
}

// One step and sample of `n` blocks of 8 vehicles (`blocks`: 64-byte aligned).
void qs_cpp_step8(const QsParams* p, double* blocks, size_t n, double h) {
    step_blocks(*p, reinterpret_cast<Block<v8d>*>(blocks), n, h);
}

// Doubles per vehicle of a block (the Rust side checks it).
size_t qs_cpp_block_fields(void) { return sizeof(Block<double>) / sizeof(double); }

}  // extern "C"
