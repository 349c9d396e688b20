#pragma once
// Readers of the benchmark input files written by bench/qp_problems.py (formats documented there),
// and the block-timing statistics shared by the replay benches (bench/daqp/daqp_replay.c does the same
// in C). Benchmark support only: allocates freely.
#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace bench {

struct Problem {
  Eigen::MatrixXd H, A;  // column-major copies
  Eigen::VectorXd f, lb, ub, b;
};

inline std::vector<char> read_all(const std::string& path) {
  std::FILE* fp = std::fopen(path.c_str(), "rb");
  if (fp == nullptr) throw std::runtime_error(path + ": cannot open");
  std::vector<char> data;
  char buf[65536];
  std::size_t got = 0;
  while ((got = std::fread(buf, 1, sizeof buf, fp)) > 0) data.insert(data.end(), buf, buf + got);
  std::fclose(fp);
  return data;
}

class Cursor {
 public:
  Cursor(const std::vector<char>& d, const std::string& path) : d_(d), path_(path) {}
  void bytes(void* out, std::size_t k) {
    if (pos_ + k > d_.size()) throw std::runtime_error(path_ + ": truncated");
    std::memcpy(out, d_.data() + pos_, k);
    pos_ += k;
  }
  template <typename T>
  T get() {
    T v;
    bytes(&v, sizeof v);
    return v;
  }
  void doubles(double* out, std::size_t k) { bytes(out, k * sizeof(double)); }

 private:
  const std::vector<char>& d_;
  std::string path_;
  std::size_t pos_ = 0;
};

inline std::vector<Problem> read_problems(const std::string& path) {
  const std::vector<char> data = read_all(path);
  Cursor c(data, path);
  char magic[8];
  c.bytes(magic, 8);
  if (std::memcmp(magic, "MVPQP01\0", 8) != 0) throw std::runtime_error(path + ": bad magic");
  const auto count = c.get<std::uint32_t>();
  std::vector<Problem> out(count);
  std::vector<double> row_major;
  for (Problem& p : out) {
    const int n = c.get<std::int32_t>();
    const int m = c.get<std::int32_t>();
    if (n < 1 || m < 0) throw std::runtime_error(path + ": bad sizes");
    p.H.resize(n, n);
    c.doubles(p.H.data(), static_cast<std::size_t>(n) * n);  // symmetric: layout irrelevant
    p.f.resize(n);
    p.lb.resize(n);
    p.ub.resize(n);
    c.doubles(p.f.data(), n);
    c.doubles(p.lb.data(), n);
    c.doubles(p.ub.data(), n);
    row_major.resize(static_cast<std::size_t>(m) * n);
    c.doubles(row_major.data(), row_major.size());
    p.A.resize(m, n);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) p.A(i, j) = row_major[static_cast<std::size_t>(i) * n + j];
    p.b.resize(m);
    c.doubles(p.b.data(), m);
  }
  return out;
}

struct TauSequence {
  std::uint32_t dof_mask = 0;
  double dt = 0.05;
  double rpy[3] = {0, 0, 0};
  std::vector<double> tau;  // count × 12
  std::size_t count() const { return tau.size() / 12; }
};

inline TauSequence read_tau(const std::string& path) {
  const std::vector<char> data = read_all(path);
  Cursor c(data, path);
  char magic[8];
  c.bytes(magic, 8);
  if (std::memcmp(magic, "MVPTAU1\0", 8) != 0) throw std::runtime_error(path + ": bad magic");
  TauSequence s;
  const auto count = c.get<std::uint32_t>();
  s.dof_mask = c.get<std::uint32_t>();
  s.dt = c.get<double>();
  c.doubles(s.rpy, 3);
  s.tau.resize(static_cast<std::size_t>(count) * 12);
  c.doubles(s.tau.data(), s.tau.size());
  return s;
}

// times[pass][block] in ns for blocks of `block` solves: the per-solve time of a block is its
// median over the passes divided by `block`; median / p99 / max are then taken over the blocks.
struct BlockStats {
  double median_us = 0, p99_us = 0, max_us = 0, mean_us = 0;
};

inline BlockStats block_stats(const std::vector<std::vector<double>>& times, int block) {
  const std::size_t blocks = times.empty() ? 0 : times[0].size();
  std::vector<double> per_block(blocks);
  std::vector<double> tmp(times.size());
  double sum = 0;
  for (std::size_t k = 0; k < blocks; ++k) {
    for (std::size_t p = 0; p < times.size(); ++p) tmp[p] = times[p][k];
    std::sort(tmp.begin(), tmp.end());
    per_block[k] = tmp[tmp.size() / 2] / block / 1000.0;
    sum += per_block[k];
  }
  std::sort(per_block.begin(), per_block.end());
  BlockStats s;
  if (blocks == 0) return s;
  s.median_us = per_block[blocks / 2];
  s.p99_us = per_block[std::min(blocks - 1, static_cast<std::size_t>(0.99 * (blocks - 1) + 0.5))];
  s.max_us = per_block.back();
  s.mean_us = sum / blocks;
  return s;
}

}  // namespace bench
