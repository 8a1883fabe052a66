#include "core/document.hpp"

#include <gtest/gtest.h>

#include <string>

namespace pipegrasp {
namespace {

// Expects `text` (an order) to be refused with `expected` in the message, and returns it.
std::string order_error(const std::string& text) {
  try {
    Document::parse(text, "order.yaml", "order");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return {};
}

const char* kMinimalOrder = R"(id: demo
robot: r.yaml
cell: c.yaml
pipe:
  materials: [{name: cu, density_kg_m3: 8960, youngs_modulus_gpa: 110, shear_modulus_gpa: 40}]
  nodes: [{id: A, xyz_mm: [0, 0, 0]}, {id: B, xyz_mm: [100, 0, 0]}]
  sections: [{id: S1, from: A, to: B, od_mm: 12, id_mm: 10, material: cu}]
trajectory:
  - {position_mm: [0, 0, 0], rpy_deg: [0, 0, 0]}
  - {position_mm: [0, 0, 100], quaternion_wxyz: [1, 0, 0, 0]}
)";

TEST(ScalarKind, FollowsTheYaml12CoreSchema) {
  auto kind = [](const char* text) { return scalar_kind(YAML::Load(text)); };
  EXPECT_EQ(kind("12"), ScalarKind::integer);
  EXPECT_EQ(kind("-0x1F"), ScalarKind::string);
  EXPECT_EQ(kind("0x1F"), ScalarKind::integer);
  EXPECT_EQ(kind("1.5e3"), ScalarKind::number);
  EXPECT_EQ(kind(".inf"), ScalarKind::number);
  EXPECT_EQ(kind("true"), ScalarKind::boolean);
  EXPECT_EQ(kind("yes"), ScalarKind::string);  // a YAML 1.1 boolean, a string in 1.2
  EXPECT_EQ(kind("'12'"), ScalarKind::string);
  EXPECT_EQ(kind("~"), ScalarKind::null);
  EXPECT_EQ(kind("S4"), ScalarKind::string);
}

TEST(Document, AcceptsAMinimalOrderAndFillsDefaults) {
  const Document doc = Document::parse(kMinimalOrder, "order.yaml", "order");
  const Field root = root_field(doc);
  EXPECT_EQ(root["grid"]["len_step_mm"].as_double(), 1.0);
  EXPECT_EQ(root["collision"]["safety_distance_mm"].as_double(), 10.0);
  EXPECT_EQ(root["optimiser"]["bees"]["ns"].as_int(), 34);
  EXPECT_EQ(root["optimiser"]["strategy"].as_string(), "str3");
  EXPECT_EQ(root["objective"]["ahp"][1][0].as_string(), "1/6");
  EXPECT_EQ(root["export"].size(), 0u);
}

TEST(Document, MessagesNameFileLineColumnAndField) {
  std::string text = kMinimalOrder;
  text.replace(text.find("od_mm: 12"), 9, "od_mm: -3");
  EXPECT_EQ(order_error(text),
            "order.yaml:7:46: pipe.sections[0].od_mm: expected a value > 0, got -3");
}

TEST(Document, UnknownFieldGetsADidYouMeanHint) {
  std::string text = kMinimalOrder;
  text += "colision: {safety_distance_mm: 5}\n";
  EXPECT_EQ(order_error(text), "order.yaml:11:1: colision: unknown field 'colision' (did you mean 'collision'?)");
}

TEST(Document, MissingRequiredField) {
  std::string text = kMinimalOrder;
  text.erase(text.find("cell: c.yaml\n"), 13);
  EXPECT_EQ(order_error(text), "order.yaml:1:1: (file): missing required field 'cell'");
}

TEST(Document, WrongType) {
  std::string text = kMinimalOrder;
  text.replace(text.find("[100, 0, 0]"), 11, "[100, zero, 0]");
  EXPECT_EQ(order_error(text),
            "order.yaml:6:61: pipe.nodes[1].xyz_mm[1]: expected a number, got a string 'zero'");
}

TEST(Document, NonFiniteNumbersAreRefused) {
  for (const char* bad : {".nan", ".inf", "-.inf"}) {
    std::string text = kMinimalOrder;
    text.replace(text.find("density_kg_m3: 8960"), 19, std::string("density_kg_m3: ") + bad);
    EXPECT_NE(order_error(text).find("expected a finite number"), std::string::npos) << bad;
  }
}

TEST(Document, BothOrientationsAtOnceAreRefused) {
  std::string text = kMinimalOrder;
  text.replace(text.find("rpy_deg: [0, 0, 0]}"), 19, "rpy_deg: [0, 0, 0], quaternion_wxyz: [1, 0, 0, 0]}");
  EXPECT_NE(order_error(text).find("trajectory[0]: expected exactly one of rpy_deg or quaternion_wxyz"),
            std::string::npos);
}

TEST(Document, TheFailingAlternativeIsReportedWhereOnlyOneFits) {
  std::string text = kMinimalOrder;
  text += "objective: {ahp: [[1, six, 2], [1/6, 1, 0.25], [0.5, 4, 1]]}\n";
  EXPECT_NE(order_error(text).find("objective.ahp[0][1]: expected a positive number or a fraction"),
            std::string::npos);
}

std::string error_of(const std::string& text, const std::string& schema = "order") {
  try {
    Document::parse(text, "f.yaml", schema);
  } catch (const InputError& e) {
    return std::string(e.what());
  }
  return std::string("accepted");
}

TEST(Document, FileLevelProblemsAreReportedAtTheFile) {
  EXPECT_EQ(error_of(""), "f.yaml:1:1: (file): empty file: expected a YAML mapping");
  EXPECT_EQ(error_of("# only a comment\n\n"), "f.yaml:1:1: (file): only comments: expected a YAML mapping");
  EXPECT_EQ(error_of(std::string("id: a\0b", 7)), "f.yaml:1:1: (file): not a UTF-8 text file (binary data at byte 5)");
  EXPECT_EQ(error_of("id: \xff\xfe"), "f.yaml:1:1: (file): not a UTF-8 text file (binary data at byte 4)");
  EXPECT_EQ(error_of("- 1\n- 2\n"), "f.yaml:1:1: (file): expected a YAML mapping, got a list");
  EXPECT_EQ(error_of("# a comment first\njust text\n"),
            "f.yaml:1:1: (file): expected a YAML mapping, got a string 'just text'");
  EXPECT_EQ(error_of("---\n...\n"), "f.yaml:1:1: (file): empty document: expected a YAML mapping");
  EXPECT_EQ(error_of("id: a\n---\nid: b\n---\nid: c\n"),
            "f.yaml:1:1: (file): expected one YAML document, found 3 (the second starts at line 2)");
}

TEST(Document, SyntaxErrorsNameTheNearestField) {
  // The field the parser was in: the list's next entry, the mapping, the last key read.
  EXPECT_EQ(error_of("id: [1, 2\n"), "f.yaml:2:1: id[2]: YAML syntax error: end of sequence flow not found");
  EXPECT_EQ(error_of("id: x\ngrid: {len_step_mm: 1, phi_step_deg: 1\n"),
            "f.yaml:3:1: grid: YAML syntax error: end of map flow not found");
  EXPECT_EQ(error_of("id: x\ncollision:\n  safety_distance_mm: 10\n\tmax_joint_step_deg: 1\n"),
            "f.yaml:4:1: collision.safety_distance_mm: YAML syntax error: illegal tab when looking for indentation");
  EXPECT_EQ(error_of("id: x\n]\n"), "f.yaml:2:1: (file): YAML syntax error: illegal flow end");
}

// yaml-cpp 0.7.0's LoadAll never returns on these (each call reports another empty document
// without consuming the token); each must be refused at once, at the token.
TEST(Document, ATokenNoValueCanStartWithIsASyntaxErrorNotAHang) {
  EXPECT_EQ(error_of(","), "f.yaml:1:1: (file): YAML syntax error: unexpected ',' where a value was expected");
  EXPECT_EQ(error_of("]"), "f.yaml:1:1: (file): YAML syntax error: illegal flow end");
  EXPECT_EQ(error_of("}"), "f.yaml:1:1: (file): YAML syntax error: illegal flow end");
  EXPECT_EQ(error_of("- a\n,\n"), "f.yaml:2:1: (file): YAML syntax error: unexpected ',' where a value was expected");
  EXPECT_EQ(error_of("--- ,"), "f.yaml:1:5: (file): YAML syntax error: unexpected ',' where a value was expected");
  EXPECT_EQ(error_of("id: x\n---\n,\n"),
            "f.yaml:3:1: (file): YAML syntax error: unexpected ',' where a value was expected");
  EXPECT_NE(error_of(",\n" + std::string(kMinimalOrder)).find("unexpected ','"), std::string::npos);
  try {
    Document::parse_unchecked(",", "f.yaml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.scope(), InputError::Scope::syntax);
  }
}

TEST(Document, ADuplicateKeyIsRefusedAtItsSecondOccurrence) {
  EXPECT_EQ(error_of(std::string(kMinimalOrder) + "id: other\n"),
            "f.yaml:11:1: id: duplicate key 'id': it is already given at line 1, column 1; a key may "
            "appear only once in a mapping");
  EXPECT_EQ(error_of(std::string(kMinimalOrder) + "collision: {safety_distance_mm: 10, safety_distance_mm: 0}\n"),
            "f.yaml:11:37: collision.safety_distance_mm: duplicate key 'safety_distance_mm': it is already "
            "given at line 11, column 13; a key may appear only once in a mapping");
  // Quoting does not make another key, nor does an alias.
  EXPECT_NE(error_of("id: a\n\"id\": b\n").find("f.yaml:2:1: id: duplicate key 'id'"), std::string::npos);
  EXPECT_NE(error_of("k: &k id\nid: a\n*k : b\n").find("f.yaml:3:1: id: duplicate key 'id'"), std::string::npos);
  // The same key in two mappings is no duplicate.
  EXPECT_EQ(error_of("a: {x: 1}\nb: {x: 1}\n").find("duplicate"), std::string::npos);
}

TEST(Document, ControlCharactersInStringsAreRefused) {
  std::string text = kMinimalOrder;
  text.replace(text.find("robot: r.yaml"), 13, "robot: \"r.yaml\\0junk\"");
  EXPECT_EQ(order_error(text),
            "order.yaml:2:8: robot: expected text without control characters, got U+0000 after 'r.yaml'");
  EXPECT_EQ(error_of("id: \"a\\rb\"\n"), "f.yaml:1:5: id: expected text without control characters, got U+000D after 'a'");
  EXPECT_EQ(error_of("id: \"\\x85x\"\n"), "f.yaml:1:5: id: expected text without control characters, got U+0085 at the start");
  EXPECT_EQ(error_of("id: \"\\x7f\"\n"), "f.yaml:1:5: id: expected text without control characters, got U+007F at the start");
  // Tabs and line breaks are text.
  const Document doc = Document::parse_unchecked("a: \"x\\ty\"\nb: |\n  one\n  two\n", "f.yaml");
  EXPECT_EQ(root_field(doc)["b"].as_string(), "one\ntwo\n");
}

TEST(InputError, MessagesAreOneLineWithEveryControlCharacterEscaped) {
  using namespace std::string_literals;
  const InputError e({"dir\nname.yaml", 3, 4}, "id", "expected a safe file name, got 'a\nb\0c\x7f\xc2\x85\xff'"s);
  EXPECT_EQ(std::string(e.what()),
            "dir\\nname.yaml:3:4: id: expected a safe file name, got 'a\\nb\\0c\\x7f\\u{85}\\xff'");
  // A raw newline in an id (a quoted "\n") is echoed escaped: the message stays one line.
  const std::string message = error_of(std::string(kMinimalOrder).replace(0, 8, "id: \"de\\nmo\""));
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_NE(message.find("de\\nmo"), std::string::npos) << message;
  EXPECT_EQ(printable("plain text, ünïcode ✓"), "plain text, ünïcode ✓");
  EXPECT_EQ(std::string(InputError({"", 0, 0}, "", "x").what()), "<input>:1:1: (file): x");
}

TEST(Document, DeepNestingIsRefusedWithoutCrashing) {
  std::string deep = "id: " + std::string(200, '[') + std::string(200, ']') + "\n";
  const std::string message = [&] {
    try {
      Document::parse(deep, "f.yaml", "order");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  }();
  EXPECT_NE(message.find("nested deeper than 64 levels"), std::string::npos) << message;
  // Much deeper still: yaml-cpp refuses it itself; either way a clean InputError.
  std::string deeper = "id: " + std::string(100000, '[') + std::string(100000, ']') + "\n";
  EXPECT_THROW(Document::parse(deeper, "f.yaml", "order"), InputError);
}

TEST(Document, AliasExpansionIsBounded) {
  // Nine levels of ten-fold aliases: 10^9 values if expanded.
  std::string text = "a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int i = 1; i <= 9; ++i) {
    const std::string prev = "*a" + std::to_string(i - 1);
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", " : "") + prev;
    text += "]\n";
  }
  try {
    Document::parse(text, "bomb.yaml", "order");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("document too large"), std::string::npos) << e.what();
  }
}

TEST(Document, SizeLimit) {
  ReadLimits limits;
  limits.max_bytes = 100;
  try {
    Document::parse(std::string(200, ' ') + "id: x", "f.yaml", "order", limits);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "f.yaml:1:1: (file): input too large: 205 bytes, the limit is 100");
    EXPECT_EQ(e.scope(), InputError::Scope::file);
  }
}

TEST(Document, ValuesAndNestingAreBoundedWhileParsing) {
  ReadLimits limits;
  limits.max_nodes = 1000;
  std::string text = "id: [";
  for (int i = 0; i < 5000; ++i) text += "0, ";
  text += "0]\n";
  try {
    Document::parse_unchecked(text, "f.yaml", limits);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("f.yaml:1:2997: id[997]: document too large: more than 1000 values"), std::string::npos)
        << e.what();
  }
}

TEST(Field, TypedAccessNamesThePath) {
  const Document doc = Document::parse(kMinimalOrder, "order.yaml", "order");
  const Field node = root_field(doc)["pipe"]["nodes"][1];
  EXPECT_EQ(node.path(), "pipe.nodes[1]");
  EXPECT_EQ(node["xyz_mm"][0].as_double(), 100.0);
  try {
    node["id"].as_double();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "order.yaml:6:44: pipe.nodes[1].id: expected a number, got a string 'B'");
  }
}

}  // namespace
}  // namespace pipegrasp
