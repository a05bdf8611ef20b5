// SPDX-License-Identifier: GPL-3.0-or-later
// common::parse_csv / read_csv_file: the CSV dialect of eval --csv and tuning data.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/csv.hpp"

namespace fs = std::filesystem;
using fuzzynav::common::parse_csv;
using fuzzynav::common::read_csv_file;

TEST_CASE("csv: cells, quotes, blanks, CRLF and a byte order mark", "[common][csv]") {
  const auto csv = parse_csv(
      "\xEF\xBB\xBF"
      "a, \"b, c\" ,\"say \"\"hi\"\"\"\r\n\n  \t\n1,2,3\n4,,",
      "t.csv");
  REQUIRE(csv.ok());
  REQUIRE(csv.rows.size() == 3);
  const auto& header = csv.rows[0];
  CHECK(header.line == 1);
  REQUIRE(header.cells.size() == 3);
  CHECK(header.cells[0].text == "a");  // the BOM is not part of the first name
  CHECK(header.cells[0].column == 1);  // columns as an editor shows them, after the BOM
  CHECK(header.cells[1].text == "b, c");
  CHECK(header.cells[1].column == 4);
  CHECK(header.cells[2].text == "say \"hi\"");
  CHECK(csv.line_text(header) == "a, \"b, c\" ,\"say \"\"hi\"\"\"");
  CHECK(csv.rows[1].line == 4);  // blank lines skipped, numbering kept
  REQUIRE(csv.rows[2].cells.size() == 3);
  CHECK(csv.rows[2].cells[1].text.empty());
  CHECK(csv.rows[2].cells[2].text.empty());
  CHECK(csv.rows[2].cells[2].column == 4);
}

TEST_CASE("csv: a quote left open or text after a closing quote is an error at its position",
          "[common][csv]") {
  const auto open = parse_csv("x,y\n1,\"2\n", "o.csv");
  REQUIRE_FALSE(open.ok());
  CHECK(open.rows.empty());
  CHECK(open.error->line == 2);
  CHECK(open.error->column == 3);
  CHECK(open.error->source_line == "1,\"2");
  const auto after = parse_csv("\"a\"b,c\n", "a.csv");
  REQUIRE_FALSE(after.ok());
  CHECK(after.error->column == 4);
}

TEST_CASE("csv: files go through the bounded reader", "[common][csv]") {
  const fs::path dir = fs::temp_directory_path() / ("fuzzynav_test_csv_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "big.csv";
  std::ofstream(file) << "a,b\n1,2\n";
  CHECK(read_csv_file(file).ok());
  const auto over = read_csv_file(file, 5);
  REQUIRE_FALSE(over.ok());
  CHECK(over.error->message.find("more than the limit of 5") != std::string::npos);
  const auto zero = read_csv_file("/dev/zero");
  REQUIRE_FALSE(zero.ok());
  CHECK(zero.error->message.find("NUL byte") != std::string::npos);
  fs::remove_all(dir);
}
