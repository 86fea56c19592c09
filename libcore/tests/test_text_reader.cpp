#include <catch2/catch.hpp>
#include <filesystem>

#include "hdi/core/error.hpp"
#include "hdi/core/text_reader.hpp"
#include "temp_folder.hpp"

using hdi::InputError;
using hdi::core::TextReader;

TEST_CASE("a record continues onto the next lines and discards the rest of its last line", "[core][reader]") {
  TextReader r("t.dat", "1 2\n\n3 4 5\n6\n");
  auto v = r.read_reals({"a", "b", "c"});
  REQUIRE(v == std::vector<double>{1, 2, 3});
  CHECK(r.line_number() == 3);
  CHECK(r.read_real("d") == 6);  // 4 and 5 were discarded with the rest of line 3
  CHECK(r.at_end());
  // and the reader says so (Fortran drops them without a word)
  REQUIRE(r.warnings().size() == 1);
  CHECK(r.warnings()[0] == "t.dat:3: 2 value(s) after field 'c' ignored ('4 5'): the record holds 3");
  TextReader exact("u.dat", "1 2 3\n4 5 /\n");
  (void)exact.read_reals({"a", "b", "c"});
  (void)exact.read_reals({"d", "e"});  // a Fortran '/' after a complete record loses nothing: no warning
  CHECK(exact.warnings().empty());
}

TEST_CASE("Fortran real forms are accepted", "[core][reader]") {
  double v = 0;
  CHECK((TextReader::parse_real("1.5D-3", v) && v == 1.5e-3));
  CHECK((TextReader::parse_real("1.", v) && v == 1.0));
  CHECK((TextReader::parse_real(".5", v) && v == 0.5));
  CHECK((TextReader::parse_real("+2.0E+000", v) && v == 2.0));
  CHECK((TextReader::parse_real("-3.2900E-005", v) && v == -3.29e-5));
  CHECK_FALSE(TextReader::parse_real("nan", v));
  CHECK_FALSE(TextReader::parse_real("1e999", v));
  CHECK_FALSE(TextReader::parse_real("3.29OOE-005", v));
  CHECK_FALSE(TextReader::parse_real("", v));
  long i = 0;
  CHECK((TextReader::parse_int("+12", i) && i == 12));
  CHECK_FALSE(TextReader::parse_int("1.0", i));
}

TEST_CASE("errors name the file the line and the field", "[core][reader]") {
  TextReader r("run.dat", "header \xB5NM\n1.0 x2\n");
  r.read_line("header");  // Latin-1 bytes in a text line are fine
  try {
    r.read_reals({"p0", "al"});
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    CHECK(e.file() == "run.dat");
    CHECK(e.line() == 2);
    CHECK(e.field() == "al");
    CHECK(std::string(e.what()) == "run.dat:2: field 'al': expected a finite real number, found 'x2'");
  }
}

TEST_CASE("end of file in a record is an error naming the missing field", "[core][reader]") {
  TextReader r("rail.dat", "1 2\n");
  try {
    r.read_ints({"n", "m", "k"});
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    CHECK(e.field() == "k");
    CHECK(std::string(e.what()).find("unexpected end of file") != std::string::npos);
  }
}

TEST_CASE("a missing file is an InputError naming it", "[core][reader]") {
  CHECK_THROWS_AS(TextReader::from_file("/nonexistent/rail.dat"), InputError);
}

TEST_CASE("CRLF line ends and commas separate values", "[core][reader]") {
  TextReader r("w.dat", "1,2\r\n3\r\n");
  CHECK(r.read_reals({"a", "b"}) == std::vector<double>{1, 2});
  CHECK(r.read_real("c") == 3);
}

TEST_CASE("a Fortran repeat count r*c stands for r copies of c; null values and overflowing counts are refused",
          "[core][reader]") {
  TextReader r("run.dat", "3*0.5 2\n2*7 1\n");
  CHECK(r.read_reals({"a", "b", "c", "d"}) == std::vector<double>{0.5, 0.5, 0.5, 2});
  CHECK(r.read_ints({"i", "j", "k"}) == std::vector<long>{7, 7, 1});
  TextReader line("t.dat", "2*1.5 3 1*4\n");
  CHECK(line.read_real_line("v") == std::vector<double>{1.5, 1.5, 3, 4});
  auto message = [](const std::string& text, int n) {
    TextReader t("run.dat", text);
    try {
      t.read_reals(n, [](int i) { return "x" + std::to_string(i + 1); });
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(message("1 4*0.0\n", 3) == "run.dat:1: field 'x2': repeat count '4*0.0' gives 4 values where 2 remain in the "
                                   "record");
  CHECK(message("3*\n", 3) ==
        "run.dat:1: field 'x1': '3*' leaves 3 value(s) unset (null values): expected a finite real number");
  CHECK(message("0*2 1\n", 2) == "run.dat:1: field 'x1': expected a finite real number, found '0*2'");
  CHECK(message("2*x\n", 2) == "run.dat:1: field 'x1': expected a finite real number, found '2*x'");
}

TEST_CASE("a folder where a file is expected is an InputError naming it, not a stream failure", "[core][reader]") {
  const auto dir = hdi::test::temp_folder("folder_as_file");
  try {
    (void)hdi::core::read_text_file(dir.string(), "rail file");
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    CHECK(e.file() == dir.string());
    CHECK(std::string(e.what()).find("is a folder, not the rail file") != std::string::npos);
  }
  CHECK_THROWS_AS(TextReader::from_file(dir.string()), InputError);
  CHECK_THROWS_AS(hdi::core::read_text_file((dir / "none.dat").string()), InputError);
}
