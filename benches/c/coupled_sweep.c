/* The hand-written C baseline of a sweep: geardyn's coupled Lagrange model with elastic
 * supports (docs/model.md §3), written out by hand as a C reference would be, scalar, the
 * excitation tabulated at every half step of an excitation period (sin and cos once per value),
 * RK4 on the step grid; per value the transient, then the record window: δ1's RMS fluctuation
 * and peak-to-peak, and y1g at every strobe of an excitation period. Values in parallel
 * (OpenMP, dynamic schedule), as `geardyn sweep --start equilibrium` runs them.
 *
 *   cargo run --release -p geardyn --example c_sweep_input > input.txt
 *   gcc -O3 -march=native -fopenmp benches/c/coupled_sweep.c -lm -o coupled_sweep
 *   ./coupled_sweep < input.txt     (a line a value: value, dte_rms, dte_peak_to_peak)
 *
 * benches/c.sh builds it, checks its numbers against geardyn's and times both in turn. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

enum { FIELDS = 2 + 2 + 8 + 2 + 2 + 2 + 2 + 8 + 8 };

/* A mesh's excitation: k = κ + κε cos Ωτ, e = ẽ sin Ωτ. */
typedef struct {
  double kappa, kappa_eps, e, omega;
} Mesh;

typedef struct {
  double value, h, s[2], b[4][2], g[2], load[2], c[2], bl[2];
  Mesh mesh[2];
  double y0[8];
} Value;

/* x − clamp(x, −b, b): the backlash law f_b (paper eq. 4). */
static inline double fb(double x, double b) {
  double clamped = x > b ? b : (x < -b ? -b : x);
  return x - clamped;
}

/* y' = f(y) under the excitation f = (k1, e1, e1', k2, e2, e2'). */
static inline void rhs(const Value *v, const double *y, const double *f, double *dy) {
  double d1 = y[2] + y[0] - y[1] - f[1];
  double v1 = y[6] + y[4] - y[5] - f[2];
  double d2 = y[3] + v->g[0] * y[0] + v->g[1] * y[1] - f[4];
  double v2 = y[7] + v->g[0] * y[4] + v->g[1] * y[5] - f[5];
  double f1 = f[0] * fb(d1, v->bl[0]) + v->c[0] * v1;
  double f2 = f[3] * fb(d2, v->bl[1]) + v->c[1] * v2;
  dy[0] = y[4];
  dy[1] = y[5];
  dy[2] = y[6];
  dy[3] = y[7];
  dy[4] = -v->s[0] * y[0] - v->b[0][0] * f1 - v->b[0][1] * f2;
  dy[5] = -v->s[1] * y[1] - v->b[1][0] * f1 - v->b[1][1] * f2;
  dy[6] = v->load[0] - v->b[2][0] * f1 - v->b[2][1] * f2;
  dy[7] = v->load[1] - v->b[3][0] * f1 - v->b[3][1] * f2;
}

static void step(const Value *v, double *y, const double *f0, const double *fm, const double *f1) {
  double k1[8], k2[8], k3[8], k4[8], t[8], h = v->h;
  rhs(v, y, f0, k1);
  for (int i = 0; i < 8; i++) t[i] = y[i] + 0.5 * h * k1[i];
  rhs(v, t, fm, k2);
  for (int i = 0; i < 8; i++) t[i] = y[i] + 0.5 * h * k2[i];
  rhs(v, t, fm, k3);
  for (int i = 0; i < 8; i++) t[i] = y[i] + h * k3[i];
  rhs(v, t, f1, k4);
  for (int i = 0; i < 8; i++) y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}

/* One value: its table, the transient, the record window. */
static void run(const Value *v, long grid, long transient, long record, double *out) {
  long len = 2 * grid;
  double *table = malloc(sizeof(double) * 6 * len);
  for (long j = 0; j < len; j++) {
    double tau = j * 0.5 * v->h;
    for (int m = 0; m < 2; m++) {
      const Mesh *mesh = &v->mesh[m];
      double s = sin(mesh->omega * tau), c = cos(mesh->omega * tau);
      table[6 * j + 3 * m] = mesh->kappa + mesh->kappa_eps * c;
      table[6 * j + 3 * m + 1] = mesh->e * s;
      table[6 * j + 3 * m + 2] = mesh->e * mesh->omega * c;
    }
  }
  double y[8];
  for (int i = 0; i < 8; i++) y[i] = v->y0[i];
  long j = 0;
  double sum = 0, squares = 0, low = INFINITY, high = -INFINITY, strobes = 0;
  for (long n = 0; n < transient + record; n++) {
    long next = j + 2 == len ? 0 : j + 2;
    step(v, y, table + 6 * j, table + 6 * (j + 1), table + 6 * next);
    j = next;
    if (n >= transient) {
      double d1 = y[2] + y[0] - y[1] - table[6 * j + 1];
      sum += d1;
      squares += d1 * d1;
      low = d1 < low ? d1 : low;
      high = d1 > high ? d1 : high;
      if ((n + 1) % grid == 0) strobes += y[1];
    }
  }
  free(table);
  double mean = sum / record;
  double variance = squares / record - mean * mean;
  out[0] = sqrt(variance > 0 ? variance : 0);
  out[1] = high - low;
  out[2] = strobes;
}

int main(void) {
  long grid, transient, record;
  if (scanf("%ld %ld %ld", &grid, &transient, &record) != 3) return 2;
  int cap = 16, count = 0;
  Value *values = malloc(sizeof(Value) * cap);
  for (;;) {
    Value v;
    double *f = &v.value;
    int read = 0;
    while (read < FIELDS && scanf("%lf", &f[read]) == 1) read++;
    if (read == 0) break;
    if (read != FIELDS) return 2;
    if (count == cap) values = realloc(values, sizeof(Value) * (cap *= 2));
    values[count++] = v;
  }
  double(*out)[3] = malloc(sizeof(double[3]) * count);
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < count; k++) run(&values[k], grid, transient, record, out[k]);
  for (int k = 0; k < count; k++) printf("%.10e %.10e %.10e\n", values[k].value, out[k][0], out[k][1]);
  return 0;
}
