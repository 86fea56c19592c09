#include <catch2/catch.hpp>

#include "hdi/core/fortran_format.hpp"

using namespace hdi::core;

// The expected strings are copied from the reference solver's own files for tfc3
// (shared/cases/tfc3/reference-output/single: x01.dat, CShearY01.dat, PShearX01.dat, result.dat,
// FHSpacingGrid01.dat), written by gfortran; the values are what those strings hold.

TEST_CASE("E23.15 writes the reference's grid and matrix numbers character for character", "[core][format]") {
  CHECK(fortran_e(0.176470588235294e-2, 23, 15) == "  0.176470588235294E-02");
  CHECK(fortran_e(0.1e1, 23, 15) == "  0.100000000000000E+01");
  CHECK(fortran_e(0.0, 23, 15) == "  0.000000000000000E+00");
  CHECK(fortran_e(-0.293278930068333e-3, 23, 15) == " -0.293278930068333E-03");
  CHECK(fortran_e(-0.0, 23, 15) == " -0.000000000000000E+00");  // PShearX01.dat's first value
  CHECK(fortran_e(0.159228223119362e4, 23, 15) == "  0.159228223119362E+04");
}

TEST_CASE("E15.6 and G12.6 write result.dat's stiffness and force lines as the reference does", "[core][format]") {
  CHECK(fortran_e(0.403746, 15, 6) == "   0.403746E+00");
  CHECK(fortran_e(-0.243717e-2, 15, 6) == "  -0.243717E-02");
  CHECK(fortran_g(3.13684, 12, 6) == " 3.13684    ");
  CHECK(fortran_g(-2.33684, 12, 6) == "-2.33684    ");
  CHECK(fortran_g(0.0, 12, 6) == " 0.00000    ");
  CHECK(fortran_g(0.729307e-1, 12, 6) == "0.729307E-01");
  CHECK(fortran_g(-0.691945e-2, 12, 6) == "-.691945E-02");  // no room for the leading 0
  CHECK(fortran_g(0.496305, 12, 6) == "0.496305    ");
  CHECK(fortran_g(33.9925, 12, 6) == " 33.9925    ");
}

TEST_CASE("G16.8 writes result.dat's attitude line as the reference does", "[core][format]") {
  CHECK(fortran_g(0.12591978e-4, 16, 8) == "  0.12591978E-04");
  CHECK(fortran_g(6.8717950, 16, 8) == "   6.8717950    ");
  CHECK(fortran_g(117.28074, 16, 8) == "   117.28074    ");
  CHECK(fortran_g(-2.1747707, 16, 8) == "  -2.1747707    ");
}

TEST_CASE("G18.12 writes FHSpacingGrid's fields as the reference does", "[core][format]") {
  CHECK(fortran_g(0.0, 18, 12) == " 0.00000000000    ");
  CHECK(fortran_g(0.176470588235e-2, 18, 12) == "0.176470588235E-02");
  CHECK(fortran_g(1511.84919311, 18, 12) == " 1511.84919311    ");
  CHECK(fortran_g(0.995297701992, 18, 12) == "0.995297701992    ");
  CHECK(fortran_g(1.0, 18, 12) == " 1.00000000000    ");
  CHECK(fortran_g(0.7e-3, 18, 12) == "0.700000000000E-03");
}

TEST_CASE("F edit descriptors write result.dat's header fields as the reference does", "[core][format]") {
  CHECK(fortran_f(27.0, 8, 4) == " 27.0000");
  CHECK(fortran_f(5.5, 8, 3) == "   5.500");
  CHECK(fortran_f(10000.0, 9, 2) == " 10000.00");
  CHECK(fortran_f(0.84, 6, 3) == " 0.840");
  CHECK(fortran_f(0.0, 4, 1) == " 0.0");
}

TEST_CASE("a number that rounds up to the next decade moves to the next exponent or format", "[core][format]") {
  // 0.99999999 to 6 digits is 1.00000: G12.6 then has one digit before the point (gfortran rounds first)
  CHECK(fortran_g(0.99999999, 12, 6) == " 1.00000    ");
  CHECK(fortran_e(0.99999999, 15, 6) == "   0.100000E+01");
  CHECK(fortran_e(9.9999999e-6, 15, 6) == "   0.100000E-04");
  CHECK(fortran_e(1.5e-120, 15, 6) == "   0.150000-119");  // three exponent digits: Fortran drops the E
  CHECK(fortran_e(1.0, 5, 6) == "*****");  // nothing fits
}
