/* DAQP peer of bench_qp_replay: the same recorded allocation QPs, solved in order by DAQP's
 * C API with its workspace kept (warm start: each solve starts from the previous working set), timed
 * the same way (blocks of B consecutive solves; a block's per-solve time is its median over the passes
 * divided by B; median and p99 over the blocks; --block-us and --min-seconds size blocks and passes by
 * time from the warm-up pass's mean solve time, as bench_qp_replay does).
 *
 * Not vendored: bench/setup_peers.py (run once by scripts/setup.sh) downloads DAQP's pinned PyPI source
 * distribution and compiles this file against its csrc/ into build/bench-peers/ (-O2, no -march=native).
 *
 * Per problem, the timed region is daqp_update_ldp (with the mask of what changed since the previous
 * problem: Rinv+M when H changed, M when A changed, v and d always) and daqp_solve. The masks are
 * found by comparing with the previous problem at load time, outside the timed region (our solver
 * makes that comparison itself, inside its timed solve()). DAQP needs a fixed number of rows per
 * workspace: problems with fewer rows than the largest are padded with zero rows with infinite bounds,
 * which DAQP sets aside (DAQP_ZERO_ROW), so every problem is the recorded one.
 *
 *   daqp_replay PROBLEMS.bin [--passes P] [--block B | --block-us U] [--min-seconds S] [--solutions OUT.txt]
 * Problem file format: bench/qp_problems.py. The last line printed is `json: {...}`.
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api.h"
#include "utils.h" /* daqp_update_ldp */

typedef struct {
  int n, m;          /* m: recorded rows */
  double *H, *f;     /* H row-major n*n */
  double *bu, *bl;   /* [ub; b; +inf padding], [lb; -inf; -inf padding], length n + m_max */
  double *A;         /* row-major m_max*n, zero padding */
  int mask;          /* DAQP_UPDATE_* to form this problem from the previous one */
} Problem;

static double now_ns(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return 1e9 * (double)t.tv_sec + (double)t.tv_nsec;
}

static int cmp_double(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

static double clamp_inf(double v) {
  if (v >= DAQP_INF) return DAQP_INF;
  if (v <= -DAQP_INF) return -DAQP_INF;
  return v;
}

static int read_file(const char* path, Problem** out, int* count_out, int* n_max, int* m_max) {
  FILE* fp = fopen(path, "rb");
  char magic[8];
  uint32_t count;
  long start;
  int k, i, pass;
  if (fp == NULL) return -1;
  if (fread(magic, 1, 8, fp) != 8 || memcmp(magic, "MVPQP01\0", 8) != 0) return -2;
  if (fread(&count, 4, 1, fp) != 1) return -2;
  start = ftell(fp);
  *n_max = 0;
  *m_max = 0;
  /* Pass 0 finds the sizes, pass 1 reads into padded storage. */
  for (pass = 0; pass < 2; ++pass) {
    fseek(fp, start, SEEK_SET);
    if (pass == 1) *out = calloc(count, sizeof(Problem));
    for (k = 0; k < (int)count; ++k) {
      int32_t nm[2];
      int n, m, mm;
      if (fread(nm, 4, 2, fp) != 2) return -3;
      n = nm[0];
      m = nm[1];
      if (pass == 0) {
        if (n > *n_max) *n_max = n;
        if (m > *m_max) *m_max = m;
        fseek(fp, (long)sizeof(double) * ((long)n * n + 3L * n + (long)m * n + m), SEEK_CUR);
        continue;
      }
      mm = *m_max;
      Problem* p = &(*out)[k];
      p->n = n;
      p->m = m;
      p->H = malloc(sizeof(double) * n * n);
      p->f = malloc(sizeof(double) * n);
      p->bu = malloc(sizeof(double) * (n + mm));
      p->bl = malloc(sizeof(double) * (n + mm));
      p->A = calloc((size_t)(mm > 0 ? mm : 1) * n, sizeof(double));
      if (fread(p->H, sizeof(double), (size_t)n * n, fp) != (size_t)n * n) return -3;
      if (fread(p->f, sizeof(double), n, fp) != (size_t)n) return -3;
      if (fread(p->bl, sizeof(double), n, fp) != (size_t)n) return -3; /* lb */
      if (fread(p->bu, sizeof(double), n, fp) != (size_t)n) return -3; /* ub */
      if (m > 0 && fread(p->A, sizeof(double), (size_t)m * n, fp) != (size_t)m * n) return -3;
      if (m > 0 && fread(p->bu + n, sizeof(double), m, fp) != (size_t)m) return -3; /* b */
      for (i = 0; i < n; ++i) {
        p->bl[i] = clamp_inf(p->bl[i]);
        p->bu[i] = clamp_inf(p->bu[i]);
      }
      for (i = 0; i < mm; ++i) {
        if (i >= m) p->bu[n + i] = DAQP_INF;
        p->bu[n + i] = clamp_inf(p->bu[n + i]);
        p->bl[n + i] = -DAQP_INF;
      }
    }
  }
  fclose(fp);
  *count_out = (int)count;
  return 0;
}

int main(int argc, char** argv) {
  const char* input = NULL;
  const char* solutions = NULL;
  int passes = 31, block = 10, count = 0, n_max = 0, m_max = 0, i, k, pass;
  double block_us = 0.0, min_seconds = 0.0;
  Problem* probs = NULL;
  for (i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "--passes") && i + 1 < argc) passes = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--block") && i + 1 < argc) block = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--block-us") && i + 1 < argc) block_us = atof(argv[++i]);
    else if (!strcmp(argv[i], "--min-seconds") && i + 1 < argc) min_seconds = atof(argv[++i]);
    else if (!strcmp(argv[i], "--solutions") && i + 1 < argc) solutions = argv[++i];
    else if (input == NULL && argv[i][0] != '-') input = argv[i];
    else {
      fprintf(stderr, "usage: daqp_replay PROBLEMS.bin [--passes P] [--block B | --block-us U] "
                      "[--min-seconds S] [--solutions OUT]\n");
      return 2;
    }
  }
  if (input == NULL || passes < 1 || block < 1 || !(block_us >= 0.0) || !(min_seconds >= 0.0)) {
    fprintf(stderr, "usage: daqp_replay PROBLEMS.bin [--passes P] [--block B | --block-us U] "
                      "[--min-seconds S] [--solutions OUT]\n");
    return 2;
  }
  if (read_file(input, &probs, &count, &n_max, &m_max) != 0) {
    fprintf(stderr, "daqp_replay: cannot read %s\n", input);
    return 2;
  }
  for (k = 0; k < count; ++k) {
    if (probs[k].n != n_max) {
      fprintf(stderr, "daqp_replay: problem %d has n = %d, expected %d for every problem\n", k,
              probs[k].n, n_max);
      return 2;
    }
  }
  const int n = n_max, m_total = n_max + m_max;
  for (k = 0; k < count; ++k) {
    int mask = DAQP_UPDATE_v | DAQP_UPDATE_d;
    if (k == 0 || memcmp(probs[k].H, probs[k - 1].H, sizeof(double) * n * n) != 0)
      mask |= DAQP_UPDATE_Rinv | DAQP_UPDATE_M;
    if (k == 0 || memcmp(probs[k].A, probs[k - 1].A, sizeof(double) * n * (m_max > 0 ? m_max : 1)) != 0)
      mask |= DAQP_UPDATE_M;
    probs[k].mask = mask;
  }

  /* One DAQPProblem whose pointers are moved to each problem's data. */
  DAQPProblem qp = {0};
  qp.n = n;
  qp.m = m_total;
  qp.ms = n;
  qp.sense = calloc(m_total, sizeof(int));
  DAQPSettings settings;
  daqp_default_settings(&settings);
  /* DAQP's default settings (primal_tol 1e-6). A tighter primal_tol (1e-9) makes DAQP 0.11.0
   * report degenerate vertices of the articulated cones (X = Y = 0, three rows active in 2-D) as
   * infeasible; its objective agreement is printed beside its time. */
  double* x = calloc(n, sizeof(double));
  double* lam = calloc(m_total, sizeof(double));
  DAQPResult res = {0};
  res.x = x;
  res.lam = lam;

  int not_optimal = 0, total_iter = 0, max_iter = 0;
  int blocks = count / block;
  double* times = NULL; /* allocated after the warm-up pass, which sizes blocks and passes */
  double sink = 0.0;
  /* Round -2: correctness (fresh workspace, solutions written); -1: warm-up; 0..passes-1 timed. */
  for (pass = -2; pass < passes; ++pass) {
    DAQPWorkspace work = {0};
    FILE* out = NULL;
    if (pass == -2 && solutions != NULL) out = fopen(solutions, "w");
    qp.H = probs[0].H;
    qp.f = probs[0].f;
    qp.A = probs[0].A;
    qp.bupper = probs[0].bu;
    qp.blower = probs[0].bl;
    memset(qp.sense, 0, sizeof(int) * m_total);
    work.settings = &settings;
    if (setup_daqp(&qp, &work, NULL) < 0) {
      fprintf(stderr, "daqp_replay: setup failed\n");
      return 1;
    }
    if (pass == -2) {
      for (k = 0; k < count; ++k) {
        qp.H = probs[k].H;
        qp.f = probs[k].f;
        qp.A = probs[k].A;
        qp.bupper = probs[k].bu;
        qp.blower = probs[k].bl;
        if (k > 0) daqp_update_ldp(probs[k].mask, &work, &qp);
        daqp_solve(&res, &work);
        if (res.exitflag != DAQP_EXIT_OPTIMAL) ++not_optimal;
        total_iter += res.iter;
        if (res.iter > max_iter) max_iter = res.iter;
        if (out != NULL) {
          fprintf(out, "%d %d", res.exitflag, res.iter);
          for (i = 0; i < n; ++i) fprintf(out, " %.17g", x[i]);
          fprintf(out, "\n");
        }
      }
      if (out != NULL) fclose(out);
    } else {
      /* Warm-up (pass -1: the whole sequence as one block, its mean solve time sizes blocks and
       * passes by time) and timed passes share this structure; the workspace is set up once per
       * pass, outside the timed blocks, and kept across the whole sequence. */
      /* The warm-up in chunks of 20 solves, the per-solve figure their median (as bench_qp_replay:
       * a preemption during the short warm-up must not size the blocks). */
      const int chunk = 20;
      const int pass_blocks = pass < 0 ? count / chunk : blocks, pass_block = pass < 0 ? chunk : block;
      double* warm = pass < 0 ? calloc(pass_blocks > 0 ? pass_blocks : 1, sizeof(double)) : NULL;
      for (int b = 0; b < pass_blocks; ++b) {
        const int first = b * pass_block;
        const double t0 = now_ns();
        for (int j = 0; j < pass_block; ++j) {
          const Problem* p = &probs[first + j];
          qp.H = p->H;
          qp.f = p->f;
          qp.A = p->A;
          qp.bupper = p->bu;
          qp.blower = p->bl;
          if (first + j > 0) daqp_update_ldp(p->mask, &work, &qp);
          daqp_solve(&res, &work);
        }
        const double t1 = now_ns();
        sink += x[0];
        if (pass >= 0) {
          times[(size_t)pass * blocks + b] = t1 - t0;
        } else if (warm != NULL) {
          warm[b] = (t1 - t0) / 1000.0 / chunk;
        }
      }
      if (pass < 0) {
        if (pass_blocks > 0) qsort(warm, pass_blocks, sizeof(double), cmp_double);
        const double mean_us = pass_blocks > 0 ? warm[pass_blocks / 2] : 0.0;
        free(warm);
        {
          if (block_us > 0.0 && mean_us > 0.0) {
            const int cap = count / 20 > 1 ? count / 20 : 1;
            block = (int)lround(block_us / mean_us);
            block = block < 1 ? 1 : (block > cap ? cap : block);
          }
          if (min_seconds > 0.0 && mean_us > 0.0) {
            const int need = (int)ceil(min_seconds * 1e6 / (mean_us * count));
            if (need > passes) passes = need;
          }
          blocks = count / block;
          times = calloc((size_t)passes * (blocks > 0 ? blocks : 1), sizeof(double));
        }
      }
    }
    work.settings = NULL; /* ours, not the workspace's */
    free_daqp_workspace(&work);
    free_daqp_ldp(&work);
  }

  /* Statistics as bench/replay_io.hpp's block_stats. */
  double* per_block = calloc(blocks > 0 ? blocks : 1, sizeof(double));
  double* tmp = calloc(passes, sizeof(double));
  double sum = 0.0;
  for (int b = 0; b < blocks; ++b) {
    for (pass = 0; pass < passes; ++pass) tmp[pass] = times[(size_t)pass * blocks + b];
    qsort(tmp, passes, sizeof(double), cmp_double);
    per_block[b] = tmp[passes / 2] / block / 1000.0;
    sum += per_block[b];
  }
  qsort(per_block, blocks, sizeof(double), cmp_double);
  double med = 0, p99 = 0, mx = 0, mean = 0;
  if (blocks > 0) {
    int i99 = (int)(0.99 * (blocks - 1) + 0.5);
    med = per_block[blocks / 2];
    p99 = per_block[i99];
    mx = per_block[blocks - 1];
    mean = sum / blocks;
  }
  printf("DAQP (C, warm, workspace kept), %d problems (n = %d, m <= %d), blocks of %d, %d passes\n",
         count, n, m_max, block, passes);
  printf("  per solve: median %.3f us  p99 %.3f us  max %.3f us  mean %.3f us\n", med, p99, mx, mean);
  printf("  not optimal %d, iterations mean %.2f max %d\n", not_optimal,
         count ? (double)total_iter / count : 0.0, max_iter);
  printf("json: {\"solver\": \"daqp\", \"problems\": %d, \"block\": %d, \"passes\": %d, "
         "\"median_us\": %.6f, \"p99_us\": %.6f, "
         "\"max_us\": %.6f, \"mean_us\": %.6f, \"not_optimal\": %d, \"mean_iterations\": %.4f, "
         "\"max_iterations\": %d}\n",
         count, block, passes, med, p99, mx, mean, not_optimal, count ? (double)total_iter / count : 0.0,
         max_iter);
  return isfinite(sink) ? 0 : 1;
}
