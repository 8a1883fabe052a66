// Prints, for each FILE, one line: "valid", "invalid <message>" or "unrepresentable <message>"
// under the named schema, as pipegrasp's loader judges it. crosscheck.py compares these
// verdicts with an independent JSON Schema validator.
#include <fstream>
#include <iostream>
#include <sstream>

#include "core/document.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: schema_check SCHEMA FILE...\n";
    return 2;
  }
  for (int i = 2; i < argc; ++i) {
    std::ifstream in(argv[i], std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    try {
      const auto doc = pipegrasp::Document::parse_unchecked(text.str(), argv[i]);
      try {
        pipegrasp::check_against_schema(pipegrasp::root_field(doc), argv[1]);
        std::cout << "valid\n";
      } catch (const pipegrasp::InputError& e) {
        std::cout << "invalid " << e.what() << '\n';
      }
    } catch (const pipegrasp::InputError& e) {
      std::cout << "unrepresentable " << e.what() << '\n';
    }
  }
  return 0;
}
