#pragma once
/// \file Numbers in Fortran edit descriptors, as the CML tools write them (gfortran): Ew.d and Gw.d. The legacy
/// output files (x.dat, pressNN.dat, result.dat, ...) use them so that a script written for the reference's files
/// reads ours unchanged.
#include <string>

namespace hdi::core {

/// Ew.d: "0.ddddE+ee" (d significant digits, the mantissa in [0.1, 1)), right-justified in w; "-.ddd" when the
/// leading zero does not fit, a three-digit exponent as "+eee" without the E; w asterisks when nothing fits.
/// -0 prints as "-0.000...", as gfortran does.
std::string fortran_e(double value, int width, int digits);

/// Gw.d (gfortran): values of magnitude in [0.1, 10^d) (after rounding to d significant digits) as F(w-4).(d-k)
/// followed by 4 blanks, k the digits before the point; zero as F(w-4).(d-1) and 4 blanks; all others as Ew.d.
std::string fortran_g(double value, int width, int digits);

/// Fw.d: fixed point with d decimals, right-justified in w ("-.5" style when the leading zero does not fit).
std::string fortran_f(double value, int width, int decimals);

}  // namespace hdi::core
