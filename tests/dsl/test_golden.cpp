// SPDX-License-Identifier: GPL-3.0-or-later
// Golden diagnostics: each tests/dsl/data/errors/NAME.fll is read and its diagnostics, printed
// as `fuzzynav validate` prints them, must equal NAME.expect byte for byte. Each file shows one
// defect (or one warning) of the list; a few show that errors do not cascade.
// To regenerate after an intended change of wording: FUZZYNAV_UPDATE_GOLDEN=1 test_dsl
// "[golden]", then review the diff.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "dsl/rulebase.hpp"
#include "model_compare.hpp"

namespace {
using namespace fuzzynav;
const std::string kData = std::string(FUZZYNAV_SOURCE_DIR) + "/tests/dsl/data/errors/";

// Returns the formatted diagnostics and whether a model came out.
std::pair<std::string, bool> diagnose(const std::string& file) {
  const std::string text = test::read_file(kData + file);
  const dsl::LoadResult result = dsl::parse_rulebase(text, *dsl::format_from_extension(file), file);
  return {dsl::format(result.diagnostics), result.model.has_value()};
}

void check_golden(const std::string& name, const std::string& extension, bool expect_model) {
  const std::string file = name + extension;
  const auto [text, has_model] = diagnose(file);
  const std::string expect_path = kData + name + ".expect";
  if (std::getenv("FUZZYNAV_UPDATE_GOLDEN")) {
    std::ofstream(expect_path, std::ios::binary) << text;
  }
  REQUIRE(std::filesystem::exists(expect_path));
  INFO("diagnostics of " << file << ":\n" << text);
  CHECK(text == test::read_file(expect_path));
  // No partial model next to an error; a model (with warnings) when there are only warnings.
  CHECK(has_model == expect_model);
}
}  // namespace

#define GOLDEN_ERROR(name, what) \
  TEST_CASE("diagnostic: " what, "[golden]") { check_golden(name, ".fll", false); }
#define GOLDEN_WARNING(name, what) \
  TEST_CASE("warning: " what, "[golden]") { check_golden(name, ".fll", true); }

// The defects of the list.
GOLDEN_ERROR("unknown_keyword", "unknown keyword, with a suggestion")
GOLDEN_ERROR("unknown_section", "unknown section (and the section is still read as meant)")
GOLDEN_ERROR("unknown_term_type", "unknown term type, and a formula naming an unknown variable")
GOLDEN_ERROR("formula_errors",
             "Function formulas: names, unary minus, exponents, calls, parentheses, late variables")
GOLDEN_ERROR("unknown_variable", "unknown variable in an antecedent and in a consequent")
GOLDEN_ERROR("unknown_term", "unknown term of an input and of an output variable")
GOLDEN_ERROR("unknown_hedge", "unknown hedge")
GOLDEN_ERROR("unknown_norm", "unknown T-norm and S-norm, and a norm of the wrong kind")
GOLDEN_ERROR("unknown_defuzzifier", "unknown defuzzifier")
GOLDEN_ERROR("unknown_activation", "unknown activation method")
GOLDEN_ERROR("duplicate_variable", "duplicate variable name")
GOLDEN_WARNING("duplicate_term", "duplicate term name (rules refer to the first, as in fuzzylite)")
GOLDEN_ERROR("wrong_parameter_count", "wrong parameter count for a term type")
GOLDEN_ERROR("non_numeric_parameter", "non-numeric term parameters")
GOLDEN_ERROR("nan_parameter", "NaN term parameter")
GOLDEN_ERROR("infinite_parameter", "infinite range and term parameter")
GOLDEN_ERROR("range_min_not_less", "range with min > max (an error) and min == max (a warning)")
GOLDEN_ERROR("missing_range", "missing range (fuzzylite would use -inf..inf)")
GOLDEN_ERROR("missing_then", "missing 'then'")
GOLDEN_ERROR("unbalanced_parentheses", "unbalanced parentheses, both ways")
GOLDEN_ERROR("non_numeric_weight", "a weight that is not a (finite) number")
GOLDEN_ERROR("input_in_consequent", "an input variable in a consequent")
GOLDEN_ERROR("empty", "an empty file")
GOLDEN_ERROR("blank", "a file of blank lines")
GOLDEN_ERROR("binary", "a binary file")
GOLDEN_ERROR("non_utf8", "a non-UTF-8 file")
GOLDEN_ERROR("control_character", "a control character")
// More defects: syntax, structure and settings.
GOLDEN_ERROR("many_errors", "every error of a file is reported, each at its place")
GOLDEN_WARNING("output_in_antecedent", "an output variable in an antecedent (chained inference) is read")
GOLDEN_ERROR("keyword_case", "keywords in the wrong case")
GOLDEN_ERROR("missing_if_and_empty_rule", "a rule without 'if', and an empty rule")
GOLDEN_ERROR("misspelt_rule_keywords", "a misspelt and, or, then between propositions is named")
GOLDEN_ERROR("misplaced_key", "a key in the wrong section")
GOLDEN_ERROR("outside_section", "a key before any section")
GOLDEN_ERROR("duplicate_property", "a key twice in a section")
GOLDEN_ERROR("bad_boolean", "booleans other than true and false")
GOLDEN_ERROR("missing_colon", "a line without ':' (and the header still read as meant)")
GOLDEN_ERROR("incomplete_values", "keys with missing values, without cascading errors")
GOLDEN_ERROR("missing_operators", "operators the rules need but the file lacks")
GOLDEN_ERROR("no_variables", "a file without variables")
GOLDEN_ERROR("declared_after_use", "a rule before the variables it names")
GOLDEN_ERROR("bad_activation_parameters", "activation parameters fuzzylite rejects or misreads")
GOLDEN_ERROR("bad_defuzzifier_parameters", "defuzzifier resolution and type")
GOLDEN_ERROR("bad_names", "names that are invalid or reserved")
GOLDEN_ERROR("discrete_errors", "Discrete terms with bad points")
GOLDEN_ERROR("linear_errors", "Linear and Constant terms with bad coefficients")
GOLDEN_ERROR("bad_default", "default values other than a number or nan")
GOLDEN_ERROR("engine_not_first", "an Engine section after the variables")
GOLDEN_ERROR("any_in_consequent", "'any' without a term in a consequent")
GOLDEN_ERROR("hedge_without_term", "a hedge without a term, and two terms")
GOLDEN_ERROR("unknown_directive", "an unknown directive and invalid properties")
// What fuzzylite accepts but is suspect: warnings (with a model).
GOLDEN_WARNING("weight_outside_range", "a weight outside [0, 1]")
GOLDEN_WARNING("term_outside_range", "a term entirely outside its variable's range")
GOLDEN_WARNING("unused_term", "an unused term")
GOLDEN_WARNING("degenerate_scale", "a Gaussian or bell with a zero or negative width")
GOLDEN_WARNING("consequent_hedge", "a hedge in a consequent")
GOLDEN_WARNING("legacy_keys", "fuzzylite 5 keys")
GOLDEN_WARNING("no_rules", "a rulebase without rules")
GOLDEN_WARNING("byte_order_mark", "a UTF-8 byte order mark")

// JSON rulebases: errors name the JSON path, and the line and column of the value.
#define GOLDEN_JSON(name, what) \
  TEST_CASE("diagnostic (JSON): " what, "[golden]") { check_golden(name, ".json", false); }
GOLDEN_JSON("json_syntax", "invalid JSON, at its line and column")
GOLDEN_JSON("json_wrong_types", "values of the wrong JSON type")
GOLDEN_JSON("json_unknown_keys", "unknown keys, with suggestions")
GOLDEN_JSON("json_missing_keys", "missing keys")
GOLDEN_JSON("json_duplicate_key", "a duplicate key")
GOLDEN_JSON("json_rule_errors", "errors inside rule strings, at the right column despite escapes")
GOLDEN_JSON("json_semantic_errors", "the checks FLL gets, at JSON paths")
GOLDEN_JSON("json_not_a_rulebase", "a JSON file that is not a rulebase")

// .fis files: syntax, structure and rule lines.
#define GOLDEN_FIS(name, what) \
  TEST_CASE("diagnostic (.fis): " what, "[golden]") { check_golden(name, ".fis", false); }
GOLDEN_FIS("fis_syntax", "syntax errors, each at its line")
GOLDEN_FIS("fis_structure", "counts, types, methods and keys that do not fit")
GOLDEN_FIS("fis_rules", "rule lines with bad indices, hedges, connectives, weights, and renamed names")
TEST_CASE("diagnostic (FCL): statements, blocks, terms, methods and rules that do not fit", "[golden]") {
  check_golden("fcl_errors", ".fcl", false);
}
TEST_CASE("warning (.fis): padded parameters, counts, fuzzylite's keys, Octave's hedges are read",
          "[golden]") {
  check_golden("fis_real_world", ".fis", true);
}
