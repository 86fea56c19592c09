#pragma once
/// \file A 2-D field of doubles on a tensor grid, stored with x index fastest.
#include <cassert>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace hdi::core {

/// nx by ny values; element (i, j) belongs to node x[i], y[j]. Storage index i + nx * j.
class Field2D {
 public:
  Field2D() = default;
  /// Throws std::length_error if nx * ny overflows (rather than allocating the wrapped product).
  Field2D(std::size_t nx, std::size_t ny, double value = 0.0) : nx_(nx), ny_(ny), data_(checked_size(nx, ny), value) {}
  std::size_t nx() const noexcept { return nx_; }
  std::size_t ny() const noexcept { return ny_; }
  std::size_t size() const noexcept { return data_.size(); }
  double& operator()(std::size_t i, std::size_t j) {
    assert(i < nx_ && j < ny_);
    return data_[i + nx_ * j];
  }
  double operator()(std::size_t i, std::size_t j) const {
    assert(i < nx_ && j < ny_);
    return data_[i + nx_ * j];
  }
  double* data() noexcept { return data_.data(); }
  const double* data() const noexcept { return data_.data(); }
  std::vector<double>& values() noexcept { return data_; }
  const std::vector<double>& values() const noexcept { return data_; }
  void fill(double v) { data_.assign(data_.size(), v); }

 private:
  static std::size_t checked_size(std::size_t nx, std::size_t ny) {
    if (nx != 0 && ny > std::numeric_limits<std::size_t>::max() / sizeof(double) / nx)
      throw std::length_error("Field2D: " + std::to_string(nx) + " x " + std::to_string(ny) +
                              " values do not fit in memory's address range");
    return nx * ny;
  }
  std::size_t nx_ = 0, ny_ = 0;
  std::vector<double> data_;
};

}  // namespace hdi::core
