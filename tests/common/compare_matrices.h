#pragma once

#include <sstream>

#include <Eigen/Core>
#include <gtest/gtest.h>

namespace nbv::test {

/// Element-wise |a - b| <= tolerance, printing both sides and the difference on failure.
template <typename DerivedA, typename DerivedB>
::testing::AssertionResult CompareMatrices(const Eigen::MatrixBase<DerivedA>& a,
                                           const Eigen::MatrixBase<DerivedB>& b,
                                           double tolerance) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << "size mismatch: " << a.rows() << "x" << a.cols()
                                         << " vs " << b.rows() << "x" << b.cols();
  }
  const double max_error = (a - b).cwiseAbs().maxCoeff();
  if (max_error <= tolerance) return ::testing::AssertionSuccess();
  std::ostringstream os;
  os << "max |a - b| = " << max_error << " > tolerance " << tolerance << "\na =\n"
     << a << "\nb =\n" << b << "\na - b =\n" << (a - b);
  return ::testing::AssertionFailure() << os.str();
}

}  // namespace nbv::test
